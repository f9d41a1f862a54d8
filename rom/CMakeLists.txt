# rom: the reduced belt-bulk model. Its statistical core (Gaussian processes: universal kriging,
# REML hyperparameters; cross-validation; co-kriging; adaptive design) depends on core, sampling,
# Eigen, NLopt and HDF5 only; the training runs (plans, the runs file, the trainer through the
# design evaluator) and the physics-structured model (baselines per output) use conveyor/,
# evaluation/ and the full model's public API.
add_library(beltlab_rom STATIC
  adaptive.cpp gaussian_process.cpp gaussian_process_hdf5.cpp hdf5_arrays.cpp kernel.cpp
  marginal_likelihood.cpp mean_basis.cpp multi_fidelity.cpp posterior_rows.cpp training_data.cpp
  unit_cube_scaling.cpp validation.cpp
  adaptive_training.cpp output_baselines.cpp reduced_model.cpp rom_reports.cpp trainer.cpp
  training_plan.cpp training_runs.cpp fidelity_correction.cpp)
target_include_directories(beltlab_rom PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(beltlab_rom PUBLIC beltlab_core beltlab_sampling beltlab_hdf5 Eigen3::Eigen
  NLopt::nlopt beltlab_conveyor beltlab_evaluation beltlab_fullmodel beltlab_batch)
