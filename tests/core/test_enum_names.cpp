// The table of an enumeration's names read both ways, and the names the converted lookups give,
// written out here by hand (the names reports, files and messages have always carried).
#include <catch2/catch.hpp>

#include <string>

#include "baselines/lateral_stress_ratio.hpp"
#include "calibration/calibration_summary.hpp"
#include "calibration/surrogate.hpp"
#include "core/enum_names.hpp"
#include "core/error.hpp"
#include "designer/model_management.hpp"
#include "designer/optimizer.hpp"
#include "fullmodel/io/scene_schema.hpp"

using namespace beltlab;

namespace {

// Return stands past the end of the list of names.
enum class Roll { Centre, Wing, Return = 7 };

constexpr const char* kRolls[] = {"centre", "wing"};

}  // namespace

TEST_CASE("enum names: a value's name, a name's value, neither for what the table lacks",
          "[core]") {
  CHECK(std::string(name_of(Roll::Centre, kRolls, "?")) == "centre");
  CHECK(std::string(name_of(Roll::Wing, kRolls, "?")) == "wing");
  CHECK(std::string(name_of(Roll::Return, kRolls, "?")) == "?");
  CHECK(value_named<Roll>("wing", kRolls) == Roll::Wing);
  CHECK(value_named<Roll>("centre", kRolls) == Roll::Centre);
  CHECK_FALSE(value_named<Roll>("Wing", kRolls).has_value());
  CHECK_FALSE(value_named<Roll>("", kRolls).has_value());
  static_assert(value_named<Roll>("wing", kRolls) == Roll::Wing, "usable in constant expressions");
}

TEST_CASE("enum names: the names the reports, files and messages carry", "[core]") {
  using baselines::StressState;
  for (const auto& [state, name] : {std::pair{StressState::Active, "active"},
                                    {StressState::Passive, "passive"},
                                    {StressState::AtRest, "at_rest"},
                                    {StressState::Hydrostatic, "hydrostatic"},
                                    {StressState::Custom, "custom"}}) {
    CHECK(std::string(baselines::stress_state_name(state)) == name);
    CHECK(baselines::stress_state_from_name(name) == state);
  }
  try {
    baselines::stress_state_from_name("loose");
    FAIL("no InputError for an unknown stress state");
  } catch (const InputError& e) {
    CHECK(std::string(e.what()) ==
          "stress_state = \"loose\" is not one of: active, passive, at_rest, hydrostatic, custom");
  }
  using calibration::CalibrationTermination;
  CHECK(std::string(calibration::termination_name(CalibrationTermination::kBudgetSpent)) ==
        "budget_spent");
  CHECK(std::string(calibration::termination_name(CalibrationTermination::kNotReachable)) ==
        "not_reachable");
  CHECK(std::string(calibration::basis_name(calibration::Basis::Squares)) == "linear+squares");
  CHECK(std::string(calibration::basis_name(calibration::Basis::Quadratic)) == "quadratic");
  CHECK(std::string(designer::to_string(designer::TrustRegionTermination::kRadiusTooSmall)) ==
        "trust region too small");
  CHECK(std::string(designer::to_string(designer::TrustRegionTermination::kInfeasible)) ==
        "infeasible");
  CHECK(std::string(designer::to_string(designer::OptimizerTermination::kMaxEvaluations)) ==
        "maximum evaluations");
  CHECK(std::string(designer::to_string(designer::OptimizerTermination::kFailure)) == "failure");
  CHECK(std::string(io::key_type_name(io::KeyType::Vec3)) == "[x, y, z]");
  CHECK(std::string(io::key_type_name(io::KeyType::StringList)) == "list of strings");
}
