# The GP prediction benchmark (bench/rom/gp_predict.sh); built with the project, not a test.
add_executable(gp_predict_bench gp_predict_bench.cpp)
target_link_libraries(gp_predict_bench PRIVATE beltlab_rom)
# The reduced model's whole-design prediction benchmark (bench/rom/rom_predict.sh).
add_executable(rom_predict_bench rom_predict_bench.cpp)
target_link_libraries(rom_predict_bench PRIVATE beltlab_rom)
