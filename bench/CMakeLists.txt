# Benchmarks are scripts (bench/*.sh, *.py) driving the beltlab binary; small C++ drivers live here.
add_subdirectory(fem)
add_subdirectory(rom)
