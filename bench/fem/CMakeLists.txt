# The FEM benchmarks' driver (bench/fem/trough_newton.sh, calculix_span.py); built with the
# project, not a test.
add_executable(fem_bench fem_bench.cpp)
target_link_libraries(fem_bench PRIVATE beltlab_fem)
target_include_directories(fem_bench PRIVATE ${CMAKE_SOURCE_DIR})
