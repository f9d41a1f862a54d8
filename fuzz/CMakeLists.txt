# libFuzzer targets (clang only): configure a separate build with
#   cmake -S . -B build-fuzz -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang -DBELTLAB_FUZZ=ON
# bench/fuzz.sh does this and runs each target for a fixed time.

# The scene reader needs the scene registry, hence the whole library.
add_executable(fuzz_scene_reader fuzz_scene_reader.cpp)
target_link_libraries(fuzz_scene_reader PRIVATE beltlab_fullmodel)
# The run reader (beltlab results HDF5 files) is in the library too.
add_executable(fuzz_run_reader fuzz_run_reader.cpp)
target_link_libraries(fuzz_run_reader PRIVATE beltlab_fullmodel)
# The calibration's runs file reader: one source file over the library's HDF5 helpers (without
# Ceres and the rest of calibration/).
add_executable(fuzz_runs_file fuzz_runs_file.cpp ${CMAKE_SOURCE_DIR}/calibration/run_store.cpp)
target_include_directories(fuzz_runs_file PRIVATE ${CMAKE_SOURCE_DIR})
target_link_libraries(fuzz_runs_file PRIVATE beltlab_fullmodel)

# The results reader is one source file and the HDF5 dataset helpers: built from them alone, the
# target does not wait for the whole library to be compiled with the sanitizers.
add_executable(fuzz_results_reader fuzz_results_reader.cpp
  ${CMAKE_SOURCE_DIR}/fullmodel/scenes/repose_fit.cpp
  ${CMAKE_SOURCE_DIR}/fullmodel/io/hdf5_datasets.cpp
  ${CMAKE_SOURCE_DIR}/fullmodel/io/isolated_reader.cpp)
target_include_directories(fuzz_results_reader PRIVATE ${CMAKE_SOURCE_DIR})
target_link_libraries(fuzz_results_reader PRIVATE Eigen3::Eigen beltlab_hdf5)

foreach(target scene_reader run_reader results_reader runs_file)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
endforeach()
