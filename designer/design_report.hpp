#pragma once
// The report of `beltlab design`: the JSON table (docs/designer.md "The report" lists its keys:
// x, objective, breakdown, constraints, evaluations, rounds, wall_time_s, full_model_check,
// base_design, pareto, ...) and the readable summary the command prints.
#include <toml++/toml.h>

#include <optional>
#include <string>
#include <vector>

#include "designer/conveyor_designer.hpp"
#include "designer/design_file.hpp"
#include "designer/full_model_check.hpp"

namespace beltlab::designer {

struct DesignReport {
  const DesignFile* file = nullptr;
  const DesignSummary* summary = nullptr;
  std::string model_source;  // the --rom file, or "analytic baselines"
  // Where the optimum extrapolates the ROM (ReducedConveyorModel::extrapolated_properties).
  std::vector<std::string> extrapolated;
  // The full-model check: the check itself, or why there is none.
  std::optional<FullModelCheck> check;
  std::string check_skipped;
  std::string check_fidelity, check_template;
  std::string refitted_model;  // the refitted ROM's file, where one was written
  double check_time_s = 0, wall_time_s = 0;
  std::vector<std::string> plots;  // PNG files written
  std::vector<std::string> warnings;
  std::string command_line, code_version, created_utc;
};

/// The JSON report as a table.
toml::table design_report_table(const DesignReport& r);
/// The readable summary: the optimum against the base design, savings, constraints, check.
std::string design_summary_text(const DesignReport& r);

}  // namespace beltlab::designer
