#include "study_definition.hpp"

#include <cstdio>

#include "conveyor/design_keys.hpp"
#include "core/error.hpp"
#include "core/known_names.hpp"
#include "fullmodel/fullmodel.hpp"

namespace beltlab::studies {

std::vector<std::string> study_names() {
  return {"seed001", "seed000"};
}

namespace {

std::string fmt(const char* format, double a, double b = 0) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, a, b);
  return buf;
}

StudyDefinition seed001(const std::filesystem::path& data, const StudyVariant& variant) {
  StudyDefinition d;
  d.name = "seed001";
  d.summary =
      "Hettler's troughed rig with grit (seed 001): belt speed v in {1, 2, 4, 6} m/s and "
      "pretension Fpre in {5, 10, 15, 20} kN; load ratio, middle and side roll forces against "
      "Krause-Hettler, sag, bulk flexure resistance against Hettler's eq. (4)";
  d.outputs = {"load_ratio",
               "load_ratio_std",
               "krause_hettler_load_ratio",
               "krause_hettler_middle_normal_N",
               "krause_hettler_side_normal_N",
               "krause_hettler_side_inner_bearing_N",
               "middle_normal_over_krause_hettler",
               "side_inner_bearing_over_krause_hettler",
               "bulk_weight_on_belt_N",
               "krause_hettler_bulk_density_at_bed_load_kg_m3",
               "middle_normal_over_krause_hettler_at_bed_load",
               "side_inner_bearing_over_krause_hettler_at_bed_load",
               "sag_max_m",
               "sag_ratio",
               "sag_position_x_over_lT",
               "bulk_flexure_resistance_N",
               "bulk_flexure_resistance_energy_N",
               "roll_forces",
               "belt_weight_N",
               "bulk_load_N_per_m",
               "roll_reaction_error",
               "energy_balance_error",
               "force_balance_error",
               "particles_inserted",
               "subcycles",
               "dem_dt_s",
               "fem_dt_s",
               "time_share_fem",
               "time_share_dem",
               "wall_time_s"};
  // Hettler's eq. (4) at the point's design (conveyor/), bulk share by DIN 22101: the seed's
  // comparison of the bulk flexure resistance (figs. 9-10).
  d.derive = [](const io::RunRecord& r, toml::table& out) {
    if (r.scene != "trough") return;  // the slices report their own baseline
    const conveyor::HettlerFlexure h =
        conveyor::hettler_flexure(conveyor::read_design(*fullmodel::config_of(r)));
    out.insert_or_assign("hettler_flexure_eq4_N", h.total_N);
    out.insert_or_assign("hettler_bulk_flexure_N", h.bulk_N);
  };
  std::vector<io::Override> fidelity;
  if (variant.quick)
    // 30 ... 40 mm particles (about 1/8 of the count), half the transport and window.
    fidelity = {{"bulk.diameters", "[0.03, 0.035, 0.04]"},
                {"run.settle_time", "0.4"},
                {"run.transport_time", "0.3"},
                {"run.measure_time", "0.15"}};
  for (double v : {1.0, 2.0, 4.0, 6.0})
    for (double F : {5e3, 10e3, 15e3, 20e3}) {
      StudyPoint p;
      p.label = fmt("v%g_F%g", v, F / 1e3);
      p.coordinates = {{"belt_speed_m_s", v}, {"pretension_N", F}};
      p.case_name = fmt("Fpre %g kN", F / 1e3);
      p.scene_file = data / "scenes" / "trough.toml";
      p.overrides = fidelity;
      p.overrides.push_back({"belt.speed", fmt("%g", v)});
      p.overrides.push_back({"trough.pretension", fmt("%g", F)});
      d.points.push_back(std::move(p));
    }
  // The slices over each trough point's stationary belt (seed 001 section 2.2: the belt shape
  // "calculated before via coupled FEM-DEM simulation for the same belt speed and pretension").
  std::vector<io::Override> slice_fidelity;
  if (variant.quick)
    // 10 ... 20 mm (no 5 mm class: 70 % of the particles), a shorter settling.
    slice_fidelity = {{"bulk.diameters", "[0.01, 0.015, 0.02]"},
                      {"bulk.mass_fractions", "[0.3, 0.3, 0.4]"}};
  const size_t troughs = d.points.size();
  for (size_t i = 0; i < troughs; ++i) {
    StudyPoint p;
    p.label = "slice_" + d.points[i].label;
    p.coordinates = d.points[i].coordinates;
    p.case_name = "slice " + d.points[i].case_name;
    p.scene_file = data / "scenes" / "slice.toml";
    p.overrides = slice_fidelity;
    p.file_inputs = {{"slice.belt_file", d.points[i].label}};
    d.points.push_back(std::move(p));
  }
  for (const char* k :
       {"fx_peak_N", "fx_peak_t_norm", "fx_mean_N", "bulk_flexure_resistance_energy_N",
        "hettler_bulk_flexure_resistance_N", "bulk_weight_N_per_m"})
    d.outputs.push_back(k);
  return d;
}

StudyDefinition seed000(const std::filesystem::path& data, const StudyVariant& variant) {
  StudyDefinition d;
  d.name = "seed000";
  d.summary =
      "The pipe conveyor of seed 000 in cases ZG, VF0, VF40, VF80: the six roll forces of the "
      "middle panel against the pipe rotation angle (overlap position), 0 ... 330 deg";
  d.outputs = {"middle_panel_normal_N",
               "middle_panel_normal_sum_N",
               "roll_reaction_sum_z_N",
               "roll_reaction_error",
               "preload_roll_reaction_error",
               "equilibrium_error",
               "belt_weight_N",
               "bulk_weight_N",
               "fill_achieved",
               "particles_inserted",
               "static_bed_support_error",
               "static_bed_windows",
               "overlap_min_distance_m",
               "energy_balance_error",
               "force_balance_error",
               "overlap_m",
               "dofs",
               "wall_time_s"};
  std::vector<io::Override> fidelity;
  double step_deg = 30;
  if (variant.quick) {
    // One panel (the bulk over its pitch), 35 mm elements across, 30 mm particles, every 90 deg.
    // A 50 ms dynamic window after 50 ms of coupling from the static state.
    fidelity = {{"pipe.panels", "1"},         {"mesh.element_width", "0.035"},
                {"bulk.diameters", "[0.03]"}, {"bulk.mass_fractions", "[1.0]"},
                {"run.couple_time", "0.05"},  {"run.measure_time", "0.05"}};
    step_deg = 90;
  }
  for (const char* c : {"ZG", "VF0", "VF40", "VF80"})
    for (double a = 0; a < 359.5; a += step_deg) {
      StudyPoint p;
      p.label = std::string(c) + fmt("_a%03.0f", a);
      p.coordinates = {{"rotation_angle_deg", a}};
      p.case_name = c;
      p.scene_file = data / "scenes" / "pipe.toml";
      p.overrides = fidelity;
      p.overrides.push_back({"pipe.case", std::string("\"") + c + "\""});
      p.overrides.push_back({"pipe.rotation_angle", fmt("%g", a)});
      d.points.push_back(std::move(p));
    }
  return d;
}

}  // namespace

StudyDefinition study_definition(const std::string& name, const std::filesystem::path& data_dir,
                                 const StudyVariant& variant) {
  if (name == "seed001") return seed001(data_dir, variant);
  if (name == "seed000") return seed000(data_dir, variant);
  throw InputError("study '" + name +
                   "' is not a built-in study; known: " + known_names(study_names()));
}

}  // namespace beltlab::studies
