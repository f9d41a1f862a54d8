add_executable(beltlab main.cpp estimate_command.cpp check_command.cpp)
target_link_libraries(beltlab PRIVATE beltlab_fullmodel beltlab_calibration beltlab_baselines
  beltlab_batch CLI11::CLI11)
set_target_properties(beltlab PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
