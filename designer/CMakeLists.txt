# designer: the main resistance's parts that are not the ROM (indentation rolling resistance,
# idler rotating resistance), the cost form, the belt and idler catalogues, the constrained
# optimiser (NLopt) and the trust-region model management; the design problem on a conveyor model
# (the analytic baselines or the reduced model), its design file, the full-model check of its
# optimum (through the design evaluator) and the report of `beltlab design`.
add_library(beltlab_designer STATIC
  indentation_resistance.cpp idler_rotating_resistance.cpp main_resistance.cpp catalogue.cpp
  optimizer.cpp model_management.cpp
  conveyor_model.cpp design_problem.cpp conveyor_designer.cpp design_file.cpp full_model_check.cpp
  bias_corrected_surrogate.cpp
  design_report.cpp)
target_include_directories(beltlab_designer PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(beltlab_designer PUBLIC beltlab_core beltlab_baselines beltlab_conveyor
  beltlab_rom beltlab_evaluation beltlab_batch beltlab_io tomlplusplus::tomlplusplus
  PRIVATE NLopt::nlopt)
