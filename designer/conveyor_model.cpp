#include "designer/conveyor_model.hpp"

#include <cmath>
#include <sstream>

#include "conveyor/design_keys.hpp"
#include "core/error.hpp"
#include "core/number_text.hpp"
#include "rom/output_baselines.hpp"

namespace beltlab::designer {

namespace {

// The ROM output and the baseline behind each designer output.
struct OutputSource {
  const char* name;
  const char* unit;
  rom::Baseline baseline;
};
constexpr OutputSource kSources[kConveyorOutputs] = {
    {"sag_max_m", "m", rom::Baseline::kDinSag},
    {"middle_normal_N", "N", rom::Baseline::kKrauseHettlerMiddle},
    {"side_normal_N", "N", rom::Baseline::kKrauseHettlerSide},
    {"bulk_flexure_resistance_energy_N", "N", rom::Baseline::kHettlerBulkFlexure},
    {"belt_flexure_resistance_N", "N", rom::Baseline::kHettlerBeltFlexure},
};

// One field of every output source, in their order.
std::vector<std::string> source_column(const char* OutputSource::*field) {
  std::vector<std::string> v;
  for (const auto& s : kSources) v.push_back(s.*field);
  return v;
}

}  // namespace

const std::vector<std::string>& conveyor_output_names() {
  static const std::vector<std::string> names = source_column(&OutputSource::name);
  return names;
}

const std::vector<std::string>& conveyor_output_units() {
  static const std::vector<std::string> units = source_column(&OutputSource::unit);
  return units;
}

std::vector<std::string> differing_scene_keys(const conveyor::ConveyorDesign& design,
                                              const conveyor::ConveyorDesign& reference,
                                              const std::vector<std::string>& ignore) {
  std::vector<std::string> out;
  const auto differs = [](double a, double b) {
    // Below 1e-5 relative: the same value (catalogues give six significant figures, rounding
    // by up to 5e-6).
    return std::abs(a - b) > 1e-5 * std::max(std::abs(a), std::abs(b));
  };
  for (const auto& k : conveyor::design_keys()) {
    if (!(k.scenes & conveyor::kTroughScene)) continue;
    bool skip = false;
    for (const auto& i : ignore) skip = skip || i == k.spec.path;
    if (skip) continue;
    const double a = conveyor::design_value(design, k.spec.path);
    const double b = conveyor::design_value(reference, k.spec.path);
    if (differs(a, b))
      out.push_back(k.spec.path + " = " + number_text(a) + " " + k.spec.unit + " (" +
                    number_text(b) + ")");
  }
  if (differs(design.operation.gravity_m_s2, reference.operation.gravity_m_s2))
    out.push_back("gravity = " + number_text(design.operation.gravity_m_s2) + " m/s2 (" +
                  number_text(reference.operation.gravity_m_s2) + ")");
  return out;
}

// ---------------------------------------------------------------- the analytic baselines

std::string BaselineConveyorModel::description() const {
  return "analytic baselines (DIN 22101 sag, Krause-Hettler roll loads at the design's load, "
         "Hettler eq. (4) with DIN 22101's 18 : 5 split); no uncertainty stated";
}

ModelOutputs BaselineConveyorModel::predict(const conveyor::ConveyorDesign& design) const {
  const std::vector<double> b = rom::baseline_values(design);
  ModelOutputs y;
  for (const auto& s : kSources) y.mean.push_back(b[static_cast<int>(s.baseline)]);
  y.lower95 = y.upper95 = y.mean;
  return y;
}

std::vector<std::string> BaselineConveyorModel::outside_validity(
    const conveyor::ConveyorDesign& design, const std::vector<std::string>& free_keys) const {
  for (const auto& k : free_keys)
    if (k == "trough.idler_spacing" || k == "trough.pretension") return {};
  const auto sag = conveyor::din_sag(design.to_baseline_inputs());
  if (sag.valid) return {};
  return {"DIN 22101 sag ratio " + number_text(sag.sag_ratio) +
          " above 0.02, where the parabola and Hettler's eq. (3) hold (seed 001)"};
}

// ---------------------------------------------------------------- the reduced model

ReducedConveyorModel::ReducedConveyorModel(rom::ReducedModel model, std::string source)
    : source_(std::move(source)) {
  replace(std::move(model));
}

void ReducedConveyorModel::replace(rom::ReducedModel model) {
  if (model_ && model.plan_fingerprint() != model_->plan_fingerprint())
    throw InputError(source_ + ": a refitted model of another plan (" + model.plan_name() +
                     ") cannot replace the model of plan " + model_->plan_name());
  std::vector<std::size_t> columns;
  for (const auto& s : kSources) {
    try {
      columns.push_back(model.output_index(s.name));
    } catch (const InputError& e) {
      throw InputError(source_ + ": the designer needs the output '" + s.name +
                       "' of a trough scene's reduced model: " + e.what());
    }
  }
  model_ = std::make_unique<rom::ReducedModel>(std::move(model));
  columns_ = std::move(columns);
}

std::string ReducedConveyorModel::description() const {
  const rom::FidelityCorrection& fc = model_->fidelity_correction();
  return "reduced model " + source_ + " (plan " + model_->plan_name() +
         (fc.empty() ? "" : ", corrected to plan " + fc.plan_name) +
         "): the baselines times the full model's correction, 95 % intervals";
}

conveyor::ConveyorDesign ReducedConveyorModel::base_design() const {
  return model_->design_at(model_->base_point());
}

conveyor::ConveyorDesign ReducedConveyorModel::rom_view(
    const conveyor::ConveyorDesign& design) const {
  const double t_base = base_design().belt.thickness_m;
  conveyor::ConveyorDesign v = design;
  const double r = design.belt.thickness_m / t_base;
  if (r == 1.0) return v;
  // The same membrane stiffness (E t) and mass (rho t) per width on the base thickness; the
  // bending stiffnesses are per width already. The covers are scaled with the thickness so that
  // the view stays a valid design (the ROM does not read them).
  v.belt.thickness_m = t_base;
  v.belt.density_kg_m3 = design.belt.density_kg_m3 * r;
  v.belt.Ex_Pa = design.belt.Ex_Pa * r;
  v.belt.Ey_Pa = design.belt.Ey_Pa * r;
  v.belt.Gxy_Pa = design.belt.Gxy_Pa * r;
  v.belt.top_cover_m = design.belt.top_cover_m / r;
  v.belt.bottom_cover_m = design.belt.bottom_cover_m / r;
  return v;
}

ModelOutputs ReducedConveyorModel::predict(const conveyor::ConveyorDesign& design) const {
  const std::vector<rom::OutputPrediction> p = model_->predict_design(rom_view(design));
  ModelOutputs y;
  for (std::size_t c : columns_) {
    y.mean.push_back(p[c].value);
    y.lower95.push_back(p[c].lower_95);
    y.upper95.push_back(p[c].upper_95);
  }
  return y;
}

std::vector<std::string> ReducedConveyorModel::outside_validity(
    const conveyor::ConveyorDesign& design, const std::vector<std::string>& free_keys) const {
  std::vector<double> x = model_->point_of(rom_view(design));
  for (std::size_t i = 0; i < x.size(); ++i) {
    // A free variable is put inside its range, so that only the others are reported.
    for (const auto& k : free_keys)
      if (k == model_->variables()[i]) x[i] = model_->range_min(i);
    // Within 1e-6 of the range's width beyond a bound counts as on it: the catalogues give six
    // significant figures (EP 1000/5 on the ROM's 10 mm: Ex = 7.69231e8 x 1.3 = 1.0000003e9 Pa
    // against the range's 1e9).
    const double lo = model_->range_min(i), hi = model_->range_max(i), w = 1e-6 * (hi - lo);
    if (x[i] < lo && x[i] >= lo - w) x[i] = lo;
    if (x[i] > hi && x[i] <= hi + w) x[i] = hi;
  }
  return model_->outside_training_range(x);
}

std::vector<std::string> ReducedConveyorModel::extrapolated_properties(
    const conveyor::ConveyorDesign& design) const {
  const conveyor::ConveyorDesign view = rom_view(design);
  return differing_scene_keys(view, model_->design_at(model_->point_of(view)), {});
}

bool ReducedConveyorModel::is_training_design(const conveyor::ConveyorDesign& design) const {
  return differing_scene_keys(design, model_->design_at(model_->point_of(design)), {}).empty();
}

}  // namespace beltlab::designer
