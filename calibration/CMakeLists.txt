# calibration: DEM micro-parameters from bulk tests (angle of repose, wall friction) with Ceres
# on noise-aware surrogates. Runs the full model through evaluation::KeyEvaluator.
add_library(beltlab_calibration STATIC
  calibrated_material.cpp calibration_config.cpp calibration_report.cpp calibrator.cpp dem_simulator.cpp run_store.cpp
  simulator.cpp surrogate.cpp weighted_fit.cpp)
target_include_directories(beltlab_calibration PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(beltlab_calibration PUBLIC beltlab_fullmodel beltlab_batch beltlab_evaluation
  beltlab_sampling Ceres::ceres Eigen3::Eigen)
