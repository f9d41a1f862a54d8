add_executable(beltlab main.cpp calibrate_command.cpp estimate_command.cpp study_command.cpp
  check_command.cpp train_command.cpp rom_commands.cpp report_command.cpp design_command.cpp
  flag_checks.cpp run_outputs.cpp)
target_link_libraries(beltlab PRIVATE beltlab_fullmodel beltlab_calibration beltlab_baselines
  beltlab_batch beltlab_studies beltlab_stability beltlab_conveyor beltlab_rom beltlab_designer
  CLI11::CLI11)
target_compile_definitions(beltlab PRIVATE BELTLAB_DATA_DIR="${CMAKE_SOURCE_DIR}/data"
  BELTLAB_PLOT_STUDY_SCRIPT="${CMAKE_SOURCE_DIR}/scripts/plot_study.py"
  BELTLAB_PLOT_ROM_SCRIPT="${CMAKE_SOURCE_DIR}/scripts/plot_rom_report.py"
  BELTLAB_PLOT_DESIGN_SCRIPT="${CMAKE_SOURCE_DIR}/scripts/plot_design.py")
set_target_properties(beltlab PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
