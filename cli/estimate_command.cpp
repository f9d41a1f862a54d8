#include "estimate_command.hpp"

#include <cstdio>
#include <iostream>

#include "baselines/cema_idler_load.hpp"
#include "baselines/din_sag.hpp"
#include "baselines/hettler_flexure.hpp"
#include "baselines/krause_hettler.hpp"
#include "beltlab/version.hpp"
#include "conveyor/design_keys.hpp"
#include "core/error.hpp"
#include "core/input_context.hpp"
#include "designer/conveyor_model.hpp"
#include "fullmodel/io/output_files.hpp"
#include "fullmodel/io/scene_config.hpp"
#include "rom/reduced_model.hpp"

namespace beltlab::cli {

namespace {

using namespace beltlab::baselines;

// The rig file: the conveyor's design keys (conveyor/design_keys.hpp, the trough scene's own key
// paths, so that a scene file's rig and a rig file read alike) and the estimate's own sections.
// docs/baselines.md lists them.
const io::SceneSchema& rig_schema() {
  static const io::SceneSchema schema = [] {
    io::SceneSchema s;
    s.add(io::string_key("title", "", {}, "what the rig is"));
    conveyor::declare_design_keys(s);
    s.describe_section("krause_hettler", "Krause-Hettler idler loads");
    s.add(io::string_key("krause_hettler.stress_state", "passive",
                         {"active", "passive", "at_rest", "hydrostatic", "custom"},
                         "stress state of the bulk at the station (sets K)"));
    auto k = io::real_key("krause_hettler.lateral_stress_ratio", "-", std::nullopt, 0, 50,
                          "K = sigma_h / sigma_v, with stress_state = \"custom\" only", false);
    k.required = false;
    s.add(k);
    s.add(io::bool_key("krause_hettler.include_belt_weight", false,
                       "add the belt's weight to the roll loads (seed 001 compares bulk only)"));
    s.describe_section("estimate", "operating points of the sag and flexure estimates");
    auto pre = io::real_list_key("estimate.pretensions", "N", std::nullopt, 1e-9, 1e9,
                                 "belt pretensions Fpre of the grid (default: trough.pretension)");
    pre.required = false;
    s.add(pre);
    auto speeds = io::real_list_key("estimate.belt_speeds", "m/s", std::nullopt, 0, 20,
                                    "belt speeds v of the grid (default: belt.speed)");
    speeds.required = false;
    s.add(speeds);
    s.describe_section("cema", "CEMA idler load");
    s.add(io::real_key("cema.lump_factor", "-", 1.0, 1, 3, "lump adjustment factor K1"));
    s.add(io::real_key("cema.misalignment_height", "m", 0.0, 0, 0.1,
                       "height misalignment H of an idler (IML = 2 H T / lT, T = pretension)"));
    return s;
  }();
  return schema;
}

struct Rig {
  std::string title;
  conveyor::ConveyorDesign design;
  KrauseHettlerInput kh;
  std::vector<double> pretensions_n, speeds_m_s;
  double lump_factor = 1, misalignment_height_m = 0;
};

Rig read_rig(const io::SceneConfig& cfg) {
  const auto root = cfg.root();
  const auto kh = root.sub("krause_hettler"), est = root.sub("estimate"), cema = root.sub("cema");
  Rig r;
  r.title = root.string("title");
  r.design = conveyor::read_design(cfg);
  KrauseHettlerInput& in = r.kh;
  in = r.design.to_baseline_inputs().krause_hettler;
  in.stress_state = stress_state_from_name(kh.string("stress_state"));
  if (kh.has("lateral_stress_ratio")) {
    if (in.stress_state != StressState::Custom)
      throw InputError(
          "krause_hettler.lateral_stress_ratio is given, so "
          "krause_hettler.stress_state must be \"custom\" (it is \"" +
          kh.string("stress_state") + "\")");
    in.lateral_stress_ratio = kh.real("lateral_stress_ratio");
  }
  in.include_belt_weight = kh.boolean("include_belt_weight");
  // The grid, where given; else the design's own operating point.
  r.pretensions_n = est.has("pretensions") ? est.real_list("pretensions")
                                           : std::vector<double>{r.design.operation.pretension_N};
  r.speeds_m_s = est.has("belt_speeds") ? est.real_list("belt_speeds")
                                        : std::vector<double>{r.design.operation.belt_speed_m_s};
  if (r.pretensions_n.empty() || r.speeds_m_s.empty())
    throw InputError("estimate.pretensions and estimate.belt_speeds need at least one value each");
  r.lump_factor = cema.real("lump_factor");
  r.misalignment_height_m = cema.real("misalignment_height");
  return r;
}

struct OperatingPoint {
  double pretension_n;
  DinSag sag;
  double flexure_n;  // eq. (3)
  std::vector<double> flexure_at_speed_n, bulk_flexure_at_speed_n;
  double cema_idler_load_n;
};

toml::table kh_table(const KrauseHettlerLoads& k) {
  const auto& c = k.section;
  return toml::table{{"lateral_stress_ratio", k.lateral_stress_ratio},
                     {"bulk_area_m2", c.area_m2},
                     {"bulk_weight_per_length_n_m", k.bulk_weight_per_length_n_m},
                     {"bulk_weight_n", k.bulk_weight_n},
                     {"belt_weight_n", k.belt_weight_n},
                     {"loaded_side_length_m", c.loaded_side_length_m},
                     {"depth_at_centre_m", c.depth_at_centre_m},
                     {"middle_load_n_per_m", k.middle_load_n_per_m},
                     {"side_load_n_per_m", k.side_load_n_per_m},
                     {"middle_roll_normal_n", k.middle_roll_normal_n},
                     {"side_roll_normal_n", k.side_roll_normal_n},
                     {"side_roll_axial_n", k.side_roll_axial_n},
                     {"load_ratio", k.load_ratio},
                     {"side_inner_bearing_n", k.side_inner_bearing_n},
                     {"side_outer_bearing_n", k.side_outer_bearing_n},
                     {"wall_shear_ratio", k.wall_shear_ratio},
                     {"wall_friction_capped", k.wall_friction_capped}};
}

toml::array points_array(const std::vector<OperatingPoint>& points,
                         const std::vector<double>& speeds) {
  toml::array a;
  for (const auto& p : points)
    for (size_t j = 0; j < speeds.size(); ++j)
      a.push_back(toml::table{{"pretension_n", p.pretension_n},
                              {"belt_speed_m_s", speeds[j]},
                              {"max_sag_m", p.sag.max_sag_m},
                              {"sag_ratio", p.sag.sag_ratio},
                              {"sag_valid", p.sag.valid},
                              {"flexure_resistance_n", p.flexure_n},
                              {"flexure_resistance_at_speed_n", p.flexure_at_speed_n[j]},
                              {"bulk_flexure_resistance_n", p.bulk_flexure_at_speed_n[j]},
                              {"cema_idler_load_n", p.cema_idler_load_n}});
  return a;
}

void print_report(const Rig& rig, const KrauseHettlerLoads& k, double belt_n_per_m,
                  const std::vector<OperatingPoint>& points) {
  const auto& c = k.section;
  std::printf("%s\n", rig.title.c_str());
  std::printf("bulk cross section (DIN 22101): A = %.5f m2, q_bulk = %.1f N/m, q_belt = %.1f N/m\n",
              c.area_m2, k.bulk_weight_per_length_n_m, belt_n_per_m);
  std::printf("Krause-Hettler idler loads (%s, K = %.3f; %s), lT = %g m:\n",
              stress_state_name(rig.kh.stress_state), k.lateral_stress_ratio,
              rig.kh.include_belt_weight ? "bulk and belt" : "bulk-induced",
              rig.kh.idler_spacing_m);
  std::printf("  F_middle = %.1f N   F_side = %.1f N (each)   zeta = %.3f\n",
              k.middle_roll_normal_n, k.side_roll_normal_n, k.load_ratio);
  std::printf("  side roll bearings: inner %.1f N, outer %.1f N; axial %.1f N (+ towards centre)\n",
              k.side_inner_bearing_n, k.side_outer_bearing_n, k.side_roll_axial_n);
  std::printf("  wall shear ratio %.3f (%s)\n", k.wall_shear_ratio,
              k.wall_friction_capped ? "capped by the wall friction" : "below the wall friction");
  std::printf(
      "DIN 22101 sag, Hettler's flexure resistance U''_BL(v) per idler spacing "
      "(eqs. 3-4), CEMA idler load:\n");
  std::printf("  %9s %8s %7s %5s %9s", "Fpre [kN]", "z [mm]", "z/lT", "valid", "U'' [N]");
  for (double v : rig.speeds_m_s) std::printf("  v=%-4g[N]", v);
  std::printf(" %9s\n", "CIL [N]");
  for (const auto& p : points) {
    std::printf("  %9.2f %8.2f %7.4f %5s %9.2f", p.pretension_n / 1000, p.sag.max_sag_m * 1000,
                p.sag.sag_ratio, p.sag.valid ? "yes" : "no", p.flexure_n);
    for (double u : p.flexure_at_speed_n) std::printf(" %10.2f", u);
    std::printf(" %9.1f\n", p.cema_idler_load_n);
  }
  std::printf("  bulk-only part of U''_BL(v) (DIN 22101 split 18 : 5): %.4f of it\n",
              din_bulk_share_of_flexure());
}

// The reduced model at the rig's design point beside each output's baseline (the analytic
// estimate it corrects), and where the design lies against the training: the variables' ranges,
// and the trough-scene inputs the training did not vary but in which the rig differs from its
// base design (an extrapolation).
toml::table rom_estimate(const std::string& file, const conveyor::ConveyorDesign& design) {
  const rom::ReducedModel m = rom::ReducedModel::read(file);
  const std::vector<double> x = m.point_of(design);
  const std::vector<rom::OutputPrediction> p = m.predict_design(design);
  const std::vector<std::string> outside = m.outside_training_range(x);
  const std::vector<std::string> extrapolated =
      designer::differing_scene_keys(design, m.design_at(x), {});
  std::printf("reduced model %s (plan %s, fidelity %s) at the rig's design point:\n", file.c_str(),
              m.plan_name().c_str(), m.fidelity_description().c_str());
  std::printf("  %-28s %12s %12s %27s %10s\n", "output", "analytic", "ROM", "ROM 95 % interval",
              "ROM/analytic");
  toml::table outputs;
  const double lT = design.station.idler_spacing_m;
  for (size_t j = 0; j < p.size(); ++j) {
    const auto& o = m.outputs()[j].output;
    std::printf("  %-28s %12.5g %12.5g  [%11.5g, %11.5g] %10.3f %s\n", o.name.c_str(),
                p[j].baseline, p[j].value, p[j].lower_95, p[j].upper_95, p[j].value / p[j].baseline,
                o.unit.c_str());
    outputs.insert(o.name, toml::table{{"analytic", p[j].baseline},
                                       {"analytic_baseline", rom::baseline_name(o.baseline)},
                                       {"value", p[j].value},
                                       {"lower_95", p[j].lower_95},
                                       {"upper_95", p[j].upper_95},
                                       {"unit", o.unit}});
    if (o.name == "sag_max_m")
      outputs.insert("sag_ratio", toml::table{{"analytic", p[j].baseline / lT},
                                              {"value", p[j].value / lT},
                                              {"lower_95", p[j].lower_95 / lT},
                                              {"upper_95", p[j].upper_95 / lT},
                                              {"unit", "-"}});
  }
  if (outside.empty()) {
    std::printf("  the design lies within the training ranges of the %zu variables (", x.size());
    for (size_t i = 0; i < x.size(); ++i)
      std::printf("%s%s %g in [%g, %g]", i ? ", " : "", m.variables()[i].c_str(), x[i],
                  m.range_min(i), m.range_max(i));
    std::printf(")\n");
  } else {
    std::printf("  the design lies OUTSIDE the training ranges:");
    for (const auto& w : outside) std::printf(" %s;", w.c_str());
    std::printf("\n");
  }
  if (!extrapolated.empty()) {
    std::printf(
        "  it differs from the training's base design in inputs the training did not vary "
        "(an extrapolation):");
    for (const auto& e : extrapolated) std::printf(" %s;", e.c_str());
    std::printf("\n");
  }
  toml::array out_a, extra_a;
  for (const auto& w : outside) out_a.push_back(w);
  for (const auto& e : extrapolated) extra_a.push_back(e);
  toml::table xs;
  for (size_t i = 0; i < x.size(); ++i)
    xs.insert(m.variables()[i], toml::table{{"value", x[i]},
                                            {"min", m.range_min(i)},
                                            {"max", m.range_max(i)},
                                            {"unit", m.variable_units()[i]}});
  return toml::table{{"file", file},
                     {"plan", m.plan_name()},
                     {"fidelity", m.fidelity_description()},
                     {"x", std::move(xs)},
                     {"outputs", std::move(outputs)},
                     {"inside_training_range", outside.empty()},
                     {"outside_training_range", std::move(out_a)},
                     {"extrapolated_inputs", std::move(extra_a)}};
}

}  // namespace

void add_estimate_command(CLI::App& app, EstimateArgs& args) {
  args.command = app.add_subcommand(
      "estimate",
      "analytic baselines for a troughed rig: Krause-Hettler idler loads, DIN sag, "
      "Hettler's flexure resistance, CEMA idler load");
  args.command
      ->add_option("config", args.config, "rig file (TOML), e.g. data/rigs/hettler_rig.toml")
      ->required();
  args.command->add_option("--set", args.sets, "override a rig key: --set bulk.density=1600");
  args.command->add_option("--json", args.json, "JSON report file");
  args.command->add_option("--rom", args.rom,
                           "reduced model (beltlab fit --out): its prediction and interval beside "
                           "the baselines at the design point");
  args.command->add_flag("--overwrite", args.overwrite, "replace an existing JSON report");
}

int run_estimate(const EstimateArgs& args, const std::string& command_line) {
  if (!args.json.empty()) io::check_output_path(args.json, args.overwrite, "--json");
  toml::table table = io::read_toml_file(args.config);
  std::vector<io::Override> overrides;
  for (const auto& s : args.sets) overrides.push_back(io::parse_override(s));
  io::apply_overrides(table, overrides);
  const io::SceneConfig cfg(std::move(table), rig_schema(), args.config);
  // baselines/ names its parameters (free_belt_edge_m, ...); this adds the file they came from.
  const Rig rig = naming_input(cfg.source(), [&] { return read_rig(cfg); });
  const KrauseHettlerLoads k =
      naming_input(cfg.source(), [&] { return krause_hettler_loads(rig.kh); });
  // Sag and flexure at each operating point of the grid, from the design's baseline inputs.
  const conveyor::BaselineInputs base = rig.design.to_baseline_inputs();
  const double lT = base.idler_spacing_m;
  const double belt_n_per_m = base.belt_weight_N_per_m, bulk_n_per_m = base.bulk_weight_N_per_m;
  std::vector<OperatingPoint> points;
  for (double f : rig.pretensions_n) {
    conveyor::BaselineInputs at = base;
    at.pretension_N = f;
    OperatingPoint p{
        f,
        conveyor::din_sag(at),
        hettler_flexure_resistance_n(at.belt_weight_per_span_N(), at.bulk_weight_per_span_N(), f),
        {},
        {},
        cema_idler_load_n(belt_n_per_m, bulk_n_per_m, rig.lump_factor, lT,
                          cema_misalignment_load_n(rig.misalignment_height_m, f, lT))};
    for (double v : rig.speeds_m_s) {
      at.belt_speed_m_s = v;
      const conveyor::HettlerFlexure h = conveyor::hettler_flexure(at);
      p.flexure_at_speed_n.push_back(h.total_N);
      p.bulk_flexure_at_speed_n.push_back(h.bulk_N);
    }
    points.push_back(std::move(p));
  }
  print_report(rig, k, belt_n_per_m, points);
  const toml::table rom = args.rom.empty() ? toml::table{} : rom_estimate(args.rom, rig.design);

  if (!args.json.empty()) {
    toml::table input_units;
    for (const auto& e : cfg.flatten()) input_units.insert(e.key, e.unit);
    toml::table report{{"command", "estimate"},
                       {"code_version", std::string(kGitVersion)},
                       {"command_line", command_line},
                       {"created_utc", io::utc_now_iso8601()},
                       {"title", rig.title},
                       {"stress_state", stress_state_name(rig.kh.stress_state)},
                       {"belt_weight_per_length_n_m", belt_n_per_m},
                       {"krause_hettler", kh_table(k)},
                       {"din_bulk_share_of_flexure", din_bulk_share_of_flexure()},
                       {"operating_points", points_array(points, rig.speeds_m_s)},
                       {"inputs", cfg.table()},
                       {"input_units", std::move(input_units)}};
    if (!args.rom.empty()) report.insert("rom", rom);
    io::write_text_atomically(args.json, io::to_json(report));
  }
  return 0;
}

}  // namespace beltlab::cli
