#include "designer/design_file.hpp"

#include <cmath>
#include <sstream>

#include "conveyor/design_keys.hpp"
#include "core/error.hpp"
#include "core/input_context.hpp"
#include "core/known_names.hpp"
#include "core/number_text.hpp"
#include "rom/training_plan.hpp"

namespace beltlab::designer {

namespace fs = std::filesystem;

namespace {

io::KeySpec optional(io::KeySpec k) {
  k.required = false;
  return k;
}

void declare_variable(io::SceneSchema& s, const VariableName& v) {
  const conveyor::DesignKey& dk = conveyor::design_key(v.key);
  const std::string p = std::string("variables.") + v.name;
  s.describe_section(p, std::string(dk.spec.doc) + " (" + v.key + ")" +
                            (v.belt ? "; a continuous belt only" : ""));
  s.add(optional(io::real_key(p + ".min", dk.spec.unit, std::nullopt, dk.spec.min, dk.spec.max,
                              "lower bound (free variable)", false)));
  s.add(optional(io::real_key(p + ".max", dk.spec.unit, std::nullopt, dk.spec.min, dk.spec.max,
                              "upper bound (free variable)", false)));
  s.add(optional(io::bool_key(
      p + ".fixed", false, std::string("true: held at the base design's value (") + v.key + ")")));
}

io::SceneSchema make_schema() {
  io::SceneSchema s;
  s.add(io::string_key("title", "", {}, "what the design is"));
  conveyor::declare_design_keys(s);
  s.describe_section("variables",
                     "the design variables: [variables.NAME] with min and max, or fixed = true; "
                     "an absent one is held at the base design's value");
  for (const auto& v : design_variable_names()) declare_variable(s, v);

  s.describe_section("belt_choice", "the belt: continuous stiffnesses, or catalogue entries");
  s.add(io::string_key("belt_choice.kind", "continuous", {"continuous", "catalogue"},
                       "continuous: the file's [belt] with variables.belt_*; catalogue: each "
                       "entry optimised, the best kept"));
  s.add(io::string_key("belt_choice.catalogue", std::nullopt, {},
                       "belt catalogue file (relative to the design file), e.g. "
                       "../belts/fabric_ep.toml"));
  s.add(optional(io::string_list_key("belt_choice.entries", std::nullopt,
                                     "catalogue entries to choose from (default: every entry of "
                                     "the design's belt.width)")));

  s.describe_section("resistance", "the resistance models' inputs");
  s.add(io::string_key("resistance.cover_rubber", std::nullopt, {},
                       "the catalogue entry whose bottom-cover law the file's [belt] has"));
  s.add(optional(io::real_key("resistance.cover_temperature", "K", std::nullopt, 150, 500,
                              "bottom cover temperature (default: the rubber's reference)")));

  s.describe_section("idler", "the idler class of the stations");
  s.add(io::string_key("idler.catalogue", std::nullopt, {},
                       "idler catalogue file (relative to the design file)"));
  s.add(io::string_key("idler.class", std::nullopt, {}, "the class's name in the catalogue"));

  s.describe_section("objective", "what is minimised");
  s.add(
      io::string_key("objective.kind", "main_resistance", {"main_resistance", "cost"},
                     "main_resistance: N/m; cost: idlers' annualised capital per metre + energy"));
  const CostInputs c;
  s.add(io::real_key("objective.interest_rate", "1/year", c.interest_rate_per_year, 0, 1,
                     "cost: interest rate of the annuity"));
  s.add(io::real_key("objective.life", "year", c.life_years, 0, 200, "cost: idlers' life", false));
  s.add(io::real_key("objective.operating_hours", "h/year", c.operating_hours_per_year, 0, 8784,
                     "cost: operating hours per year"));
  s.add(io::real_key("objective.energy_price", "currency/kWh", c.energy_price_per_kWh, 0, 100,
                     "cost: energy price"));
  s.add(io::real_key("objective.drive_efficiency", "-", c.drive_efficiency, 0, 1,
                     "cost: drive efficiency (motor, gearbox, couplings)", false));

  s.describe_section("constraints", "the constraints' limits");
  s.add(io::real_key("constraints.sag_ratio_max", "-", 0.01, 0, 0.1,
                     "largest sag ratio, both sags (DIN 22101 steady running 0.01; CEMA 0.02)",
                     false));
  s.add(io::real_key("constraints.belt_safety_factor", "-", 8.0, 1, 20,
                     "steady-running safety factor of the file's belt (DIN 22101 S_0, fabric: 8; "
                     "catalogue belts carry their own)"));

  s.describe_section("din22101", "DIN 22101's main resistance, for comparison");
  s.add(io::real_key("din22101.friction_coefficient", "-", kDin22101FrictionCoefficient, 0, 0.1,
                     "the fictitious friction coefficient f (0.020: normal conditions)", false));
  s.add(io::real_key("din22101.roll_rotating_mass", "kg", std::nullopt, 0, 1000,
                     "rotating mass of one roll (m'_R = 3 m / lT on the carrying side)"));

  s.describe_section("optimizer", "the NLopt stages (designer/optimizer.hpp)");
  s.add(io::string_key("optimizer.global", "multistart", {"multistart", "mlsl", "isres", "none"},
                       "global stage: Halton multistart, MLSL-LDS on AUGLAG, ISRES, or none"));
  s.add(io::string_key("optimizer.local", "cobyla", {"cobyla", "slsqp", "mma"},
                       "local stage (slsqp, mma: central-difference gradients)"));
  s.add(io::int_key("optimizer.multistart_points", 32, 1, 100000, "Halton points (multistart)"));
  s.add(io::int_key("optimizer.local_runs", 4, 1, 1000, "local runs from the best points"));
  s.add(io::int_key("optimizer.max_evaluations", 2000, 10, 10000000, "per local run"));
  s.add(io::int_key("optimizer.global_max_evaluations", 6000, 10, 10000000, "mlsl, isres"));
  s.add(io::int_key("optimizer.seed", 1, 0, 1ll << 31, "the global stage's random shift"));

  s.describe_section("pareto", "main resistance against idler stations per 100 m");
  s.add(io::int_key("pareto.points", 6, 0, 100, "epsilon-constraint points (0: none)"));

  s.describe_section("check", "the full-model check of the optimum");
  s.add(io::bool_key("check.enabled", true, "run the full model at the optimum"));
  s.add(io::string_key("check.template", "../scenes/trough.toml", {},
                       "trough scene template (relative to the design file)"));
  s.add(io::int_key("check.threads", 2, 1, 1024, "OpenMP threads of a full-model run"));
  s.add(io::int_key("check.seed", 1, 0, 1ll << 31, "seed of the runs"));
  s.add(io::int_key("check.max_rounds", 3, 1, 20,
                    "trust-region rounds when the check falls outside the model's interval"));
  s.describe_section("check.quick", "the quick check's fidelity (--quick)");
  s.add(io::real_list_key("check.quick.bulk_diameters", "m", std::vector<double>{0.04}, 1e-3, 0.2,
                          "particle classes"));
  s.add(io::real_list_key("check.quick.bulk_mass_fractions", "-", std::vector<double>{1.0}, 0, 1,
                          "their mass fractions"));
  s.add(io::real_key("check.quick.element_width", "m", 0.1, 0, 1, "belt elements across", false));
  s.add(io::real_key("check.quick.settle_time", "s", 0.4, 0, 100, "loading phase", false));
  s.add(io::real_key("check.quick.transport_time", "s", 0.3, 0, 100, "transport phase", false));
  s.add(io::real_key("check.quick.measure_time", "s", 0.2, 0, 100, "window (in the transport)",
                     false));
  return s;
}

fs::path relative_to(const fs::path& file, const std::string& path) {
  const fs::path p(path);
  return p.is_absolute() ? p : file.parent_path() / p;
}

GlobalStage global_stage(const std::string& s) {
  if (s == "mlsl") return GlobalStage::kMlslLds;
  if (s == "isres") return GlobalStage::kIsres;
  if (s == "none") return GlobalStage::kNone;
  return GlobalStage::kMultistartHalton;
}

LocalStage local_stage(const std::string& s) {
  if (s == "slsqp") return LocalStage::kSlsqp;
  if (s == "mma") return LocalStage::kMma;
  return LocalStage::kCobyla;
}

}  // namespace

const io::SceneSchema& design_file_schema() {
  static const io::SceneSchema schema = make_schema();
  return schema;
}

DesignFile read_design_file(const fs::path& file, const std::vector<io::Override>& overrides) {
  toml::table raw = io::read_toml_file(file);
  io::apply_overrides(raw, overrides);
  const io::SceneConfig cfg(raw, design_file_schema(), file.string());
  const auto root = cfg.root();
  DesignFile f;
  f.source = file;
  f.resolved = cfg.table();
  f.title = root.string("title");
  // InputError messages of the catalogues and the designer name their own fields; this adds the
  // design file.
  return naming_input(file.string(), [&] {
    DesignSettings& s = f.settings;
    s.base = conveyor::read_design(cfg);

    // The belts.
    const auto bc = root.sub("belt_choice");
    f.continuous_belt = bc.string("kind") == "continuous";
    f.belt_catalogue = relative_to(file, bc.string("catalogue"));
    const std::vector<BeltEntry> catalogue = read_belt_catalogue(f.belt_catalogue.string());
    const BeltEntry& rubber_of =
        find_belt(catalogue, root.sub("resistance").string("cover_rubber"), s.base.belt.width_m);
    f.base_belt.name = "design file belt";
    f.base_belt.belt = s.base.belt;
    f.base_belt.bottom_cover = rubber_of.bottom_cover;
    f.base_belt.safety_factor = root.sub("constraints").real("belt_safety_factor");
    if (f.continuous_belt) {
      if (bc.has("entries"))
        throw InputError("belt_choice.entries: only with belt_choice.kind = \"catalogue\"");
      f.belts = {f.base_belt};
    } else {
      std::vector<std::string> names;
      if (bc.has("entries")) {
        names = bc.string_list("entries");
        if (names.empty()) throw InputError("belt_choice.entries: give at least one entry");
      } else {
        for (const auto& e : catalogue)
          if (std::abs(e.width_m - s.base.belt.width_m) <= 5e-4) names.push_back(e.name);
        if (names.empty())
          throw InputError("belt_choice.catalogue " + f.belt_catalogue.string() +
                           " has no belt of belt.width = " + number_text(s.base.belt.width_m) +
                           " m");
      }
      for (const auto& n : names)
        f.belts.push_back(belt_option_of(find_belt(catalogue, n, s.base.belt.width_m),
                                         s.base.belt.width_m, s.base.belt.kelvin_voigt_time_s));
    }

    // The variables, in design_variable_names() order; spacing and pretension always (held at
    // the base design's value when absent), a belt's only with a continuous belt.
    const auto vars = root.sub("variables");
    const toml::table* raw_vars = raw["variables"].as_table();
    for (const auto& vn : design_variable_names()) {
      const bool given = raw_vars && raw_vars->contains(vn.name);
      if (vn.belt && !f.continuous_belt) {
        if (given)
          throw InputError(std::string("variables.") + vn.name +
                           ": a belt variable needs belt_choice.kind = \"continuous\" (a "
                           "catalogue belt's stiffness is the entry's)");
        continue;
      }
      if (vn.belt && !given) continue;
      DesignVariableSpec v;
      v.name = vn.name;
      v.key = vn.key;
      v.unit = conveyor::design_key(vn.key).spec.unit;
      const auto t = vars.sub(vn.name);
      const bool fixed = !given || (t.has("fixed") && t.boolean("fixed"));
      if (fixed) {
        if (given && (t.has("min") || t.has("max")))
          throw InputError(std::string("variables.") + vn.name +
                           ": fixed = true holds it at the base design's value; give no min, max");
        v.fixed = conveyor::design_value(s.base, vn.key);
      } else {
        for (const char* b : {"min", "max"})
          if (!t.has(b))
            throw InputError(std::string("variables.") + vn.name + "." + b + " is required (" +
                             v.unit + ") for a free variable, or fixed = true");
        v.lower = t.real("min");
        v.upper = t.real("max");
      }
      s.variables.push_back(v);
    }

    // Idlers, resistance, objective, constraints.
    const auto idler = root.sub("idler");
    f.idler_catalogue = relative_to(file, idler.string("catalogue"));
    s.idler = find_idler(read_idler_catalogue(f.idler_catalogue.string()), idler.string("class"));
    if (root.sub("resistance").has("cover_temperature"))
      s.cover_temperature_K = root.sub("resistance").real("cover_temperature");
    const auto obj = root.sub("objective");
    s.objective =
        obj.string("kind") == "cost" ? ObjectiveKind::kCost : ObjectiveKind::kMainResistance;
    s.cost.interest_rate_per_year = obj.real("interest_rate");
    s.cost.life_years = obj.real("life");
    s.cost.operating_hours_per_year = obj.real("operating_hours");
    s.cost.energy_price_per_kWh = obj.real("energy_price");
    s.cost.drive_efficiency = obj.real("drive_efficiency");
    s.sag_ratio_limit = root.sub("constraints").real("sag_ratio_max");
    s.din_friction_coefficient = root.sub("din22101").real("friction_coefficient");
    s.roll_rotating_mass_kg = root.sub("din22101").real("roll_rotating_mass");
    s.validate();

    // The optimiser and the front.
    const auto o = root.sub("optimizer");
    OptimizerOptions& oo = f.options.optimizer;
    oo.global = global_stage(o.string("global"));
    oo.local = local_stage(o.string("local"));
    oo.multistart_points = static_cast<int>(o.integer("multistart_points"));
    oo.multistart_local_runs = static_cast<int>(o.integer("local_runs"));
    oo.local_max_evaluations = static_cast<int>(o.integer("max_evaluations"));
    oo.global_max_evaluations = static_cast<int>(o.integer("global_max_evaluations"));
    oo.seed = static_cast<unsigned>(o.integer("seed"));
    f.options.pareto_points = static_cast<int>(root.sub("pareto").integer("points"));
    if (std::string why; !f.options.IsValid(&why)) throw InputError(why);

    // The check.
    const auto c = root.sub("check");
    CheckSettings& k = f.check;
    k.enabled = c.boolean("enabled");
    k.template_file = relative_to(file, c.string("template"));
    k.threads = static_cast<int>(c.integer("threads"));
    k.seed = static_cast<unsigned long long>(c.integer("seed"));
    k.max_rounds = static_cast<int>(c.integer("max_rounds"));
    const auto q = c.sub("quick");
    k.quick_bulk_diameters_m = q.real_list("bulk_diameters");
    k.quick_bulk_mass_fractions = q.real_list("bulk_mass_fractions");
    if (k.quick_bulk_diameters_m.size() != k.quick_bulk_mass_fractions.size() ||
        k.quick_bulk_diameters_m.empty())
      throw InputError(
          "check.quick.bulk_diameters and check.quick.bulk_mass_fractions must be "
          "lists of one length (at least one class)");
    k.quick_element_width_m = q.real("element_width");
    k.quick_settle_time_s = q.real("settle_time");
    k.quick_transport_time_s = q.real("transport_time");
    k.quick_measure_time_s = q.real("measure_time");
    if (k.quick_measure_time_s > k.quick_transport_time_s)
      throw InputError("check.quick.measure_time = " + number_text(k.quick_measure_time_s) +
                       " s: allowed at most check.quick.transport_time = " +
                       number_text(k.quick_transport_time_s) +
                       " s (the window is part of the transport)");
    return std::move(f);
  });
}

void check_against_rom(const DesignFile& f, const ReducedConveyorModel& rom) {
  const rom::ReducedModel& m = rom.reduced_model();
  const auto where = f.source.string() + ": ";
  const auto rom_index = [&](const std::string& key) -> int {
    for (std::size_t i = 0; i < m.variables().size(); ++i)
      if (m.variables()[i] == key) return static_cast<int>(i);
    return -1;
  };
  // Free variables: varied by the ROM, bounds within its training range.
  for (const auto& v : f.settings.variables) {
    const int i = rom_index(v.key);
    if (v.fixed) continue;
    if (i < 0)
      throw InputError(where + "variables." + v.name + ": the reduced model was not trained over " +
                       v.key + " (its variables: " + known_names(m.variables()) + "); fix it");
    const double lo = m.range_min(static_cast<std::size_t>(i)),
                 hi = m.range_max(static_cast<std::size_t>(i));
    if (v.lower < lo || v.upper > hi)
      throw InputError(where + "variables." + v.name + ": [" + number_text(v.lower) + ", " +
                       number_text(v.upper) + "] " + v.unit +
                       " leaves the reduced model's training range [" + number_text(lo) + ", " +
                       number_text(hi) + "] " + v.unit);
  }
  // Held ROM variables of the file's own design (a catalogue belt's are checked per belt).
  const std::vector<std::string> free = free_keys(f.settings);
  std::vector<std::string> ignore = free;
  if (!f.continuous_belt)
    for (const char* k : {"belt.thickness", "belt.density", "belt.Ex", "belt.Ey", "belt.Gxy",
                          "belt.vxy", "belt.Dx", "belt.Dy", "belt.Dxy"})
      ignore.push_back(k);
  for (std::size_t i = 0; i < m.variables().size(); ++i) {
    bool skip = false;
    for (const auto& k : ignore) skip = skip || k == m.variables()[i];
    if (skip) continue;
    const double v = conveyor::design_value(f.settings.base, m.variables()[i]);
    if (v < m.range_min(i) || v > m.range_max(i))
      throw InputError(where + m.variables()[i] + " = " + number_text(v) + " " +
                       m.variable_units()[i] +
                       " (held) is outside the reduced model's training range [" +
                       number_text(m.range_min(i)) + ", " + number_text(m.range_max(i)) + "]");
  }
  // Every other trough-scene input: the ROM's base design.
  for (const auto& k : m.variables()) ignore.push_back(k);
  const std::vector<std::string> diff =
      differing_scene_keys(f.settings.base, rom.base_design(), ignore);
  if (!diff.empty()) {
    std::string list;
    for (const auto& d : diff) list += (list.empty() ? "" : "; ") + d;
    throw InputError(where + "the reduced model (plan " + m.plan_name() +
                     ") was trained on another conveyor: the design differs from its base design "
                     "in " +
                     list +
                     " (the training's value in brackets); the design file must describe the "
                     "conveyor of the reduced model's plan");
  }
}

CheckScene check_scene(const DesignFile& f, const ReducedConveyorModel* rom, bool quick) {
  CheckScene c;
  c.source = f.check.template_file.string();
  if (rom) {
    // The check runs at the level the model predicts at: its training plan's fidelity, or
    // that of the plan it was corrected to (whose runs cannot join its training set).
    const rom::ReducedModel& m = rom->reduced_model();
    const rom::FidelityCorrection& fc = m.fidelity_correction();
    const bool corrected = !fc.empty();
    const std::string name = corrected ? fc.plan_name : m.plan_name();
    const rom::TrainingPlan plan = rom::read_training_plan_text(
        corrected ? fc.plan_text : m.plan_text(),
        (corrected ? "the reduced model's corrected-to plan " : "the reduced model's plan ") + name,
        f.check.template_file);
    c.scene = plan.scene;
    c.training_plan = !corrected && plan.fingerprint() == m.plan_fingerprint();
    const std::string level =
        corrected ? "the plan " + name + "'s [fidelity] (the model's correction) on "
                  : std::string("the training plan's [fidelity] on ");
    c.fidelity = plan.fingerprint() == (corrected ? fc.plan_fingerprint : m.plan_fingerprint())
                     ? level + "its template"
                     : level + c.source + ", which is not the template the plan was made with";
  } else {
    c.scene = io::read_toml_file(f.check.template_file);
    c.fidelity = "the template's own";
  }
  if (quick) {
    const auto& k = f.check;
    toml::array d, m;
    for (double v : k.quick_bulk_diameters_m) d.push_back(v);
    for (double v : k.quick_bulk_mass_fractions) m.push_back(v);
    toml::table* bulk = c.scene["bulk"].as_table();
    if (!bulk) {
      c.scene.insert("bulk", toml::table{});
      bulk = c.scene["bulk"].as_table();
    }
    bulk->insert_or_assign("diameters", d);
    bulk->insert_or_assign("mass_fractions", m);
    conveyor::set_value(c.scene, "mesh.element_width", k.quick_element_width_m);
    conveyor::set_value(c.scene, "run.settle_time", k.quick_settle_time_s);
    conveyor::set_value(c.scene, "run.transport_time", k.quick_transport_time_s);
    conveyor::set_value(c.scene, "run.measure_time", k.quick_measure_time_s);
    conveyor::set_value(c.scene, "run.measure_time_max", 0.0);
    std::ostringstream os;
    os << "quick: " << k.quick_bulk_diameters_m.size() << " particle class(es) from "
       << k.quick_bulk_diameters_m.front() * 1e3 << " mm, elements "
       << k.quick_element_width_m * 1e3 << " mm across, " << k.quick_settle_time_s << " s loading, "
       << k.quick_transport_time_s << " s transport with a " << k.quick_measure_time_s
       << " s window (not the training's fidelity)";
    c.fidelity = os.str();
    c.training_plan = false;
  }
  return c;
}

}  // namespace beltlab::designer
