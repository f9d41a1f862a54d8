#pragma once
// The calibration's JSON report (docs/calibration.md "The report") from its summary: one table
// per parameter, the covariance, what the DEM achieved per target, the rounds, the trade-off
// curve, the surrogates and every run, as scripts/plot_calibration.py reads them.
#include <toml++/toml.h>

#include "calibration_summary.hpp"

namespace beltlab::calibration {

toml::table calibration_report(const CalibrationSummary& summary);

}  // namespace beltlab::calibration
