# libFuzzer targets (clang only): configure a separate build with
#   cmake -S . -B build-fuzz -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang -DBELTLAB_FUZZ=ON
# bench/fuzz.sh does this and runs each target for a fixed time.
foreach(target scene_reader results_reader)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_link_libraries(fuzz_${target} PRIVATE beltlab_fullmodel)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
endforeach()
