#include "designer/design_report.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "conveyor/design_keys.hpp"
#include "fullmodel/io/toml_arrays.hpp"

namespace beltlab::designer {

namespace {

// (base - optimum) / base in %, 0 where the base is 0.
double saved_percent(double base, double optimum) {
  return base != 0 ? 100 * (base - optimum) / base : 0.0;
}

toml::table parts_table(const MainResistanceParts& p) {
  return toml::table{{"bulk_flexure_N_per_m", p.bulk_flexure_N_per_m},
                     {"belt_flexure_N_per_m", p.belt_flexure_N_per_m},
                     {"indentation_N_per_m", p.indentation_N_per_m},
                     {"idler_rotating_N_per_m", p.idler_rotating_N_per_m},
                     {"total_N_per_m", p.total_N_per_m()}};
}

toml::table breakdown_table(const DesignPoint& p) {
  toml::table t = parts_table(p.parts);
  const double total = p.parts.total_N_per_m();
  t.insert("shares", toml::table{{"bulk_flexure", p.parts.bulk_flexure_N_per_m / total},
                                 {"belt_flexure", p.parts.belt_flexure_N_per_m / total},
                                 {"indentation", p.parts.indentation_N_per_m / total},
                                 {"idler_rotating", p.parts.idler_rotating_N_per_m / total}});
  t.insert("din22101_carrying_side_N_per_m", p.din22101_N_per_m);
  t.insert("per_station",
           toml::table{{"indentation_middle_roll_N", p.middle_indentation.resistance_N},
                       {"indentation_side_roll_N", p.side_indentation.resistance_N},
                       {"indentation_factor_middle_roll", p.middle_indentation.resistance_factor},
                       {"rotating_middle_roll_N", p.middle_rotating.resistance_N},
                       {"rotating_side_roll_N", p.side_rotating.resistance_N}});
  t.insert("cost", toml::table{{"capital_per_m_year", p.cost.capital_per_m_year},
                               {"energy_per_m_year", p.cost.energy_per_m_year},
                               {"total_per_m_year", p.cost.total_per_m_year()},
                               {"drive_power_W_per_m", p.cost.power_W_per_m}});
  return t;
}

std::string binding_sag(const DesignPoint& p, bool own_sag) {
  if (!own_sag) return "din22101";
  return p.model_sag_ratio_upper95 > p.din_sag_ratio ? "full_model" : "din22101";
}

toml::table sag_table(const DesignPoint& p, double limit, bool own_sag) {
  toml::table t{
      {"din22101_ratio", p.din_sag_ratio}, {"limit", limit}, {"larger", binding_sag(p, own_sag)}};
  if (own_sag) {
    t.insert("full_model_ratio", p.model_sag_ratio);
    t.insert("full_model_ratio_upper95", p.model_sag_ratio_upper95);
    t.insert("full_model_over_din22101", p.model_sag_ratio / p.din_sag_ratio);
  }
  return t;
}

toml::table roll_table(const DesignPoint& p) {
  const auto& y = p.outputs;
  return toml::table{{"middle_N", toml::table{{"mean", y.mean[kMiddleRollLoad]},
                                              {"lower95", y.lower95[kMiddleRollLoad]},
                                              {"upper95", y.upper95[kMiddleRollLoad]}}},
                     {"side_N", toml::table{{"mean", y.mean[kSideRollLoad]},
                                            {"lower95", y.lower95[kSideRollLoad]},
                                            {"upper95", y.upper95[kSideRollLoad]}}},
                     {"roll_rating_N", p.roll_load_rating_N}};
}

// The constraints of a design point (values, limits) with the optimiser's verdicts where given.
toml::array constraints_array(const DesignProblem& problem, const DesignPoint& p,
                              const OptimizerSummary* s) {
  toml::array a;
  for (std::size_t i = 0; i < problem.constraints().size(); ++i) {
    const auto& c = problem.constraints()[i];
    toml::table t{{"name", c.name},
                  {"unit", c.unit},
                  {"value", p.constraint_values[i]},
                  {"limit", c.limit},
                  {"holds", (p.constraint_values[i] - c.limit) / c.scale <= 1e-8}};
    if (s && i < s->constraints.size()) {
      t.insert("active", s->constraints[i].active);
      t.insert("multiplier", s->constraints[i].multiplier);
      t.insert("sensitivity", s->constraints[i].sensitivity);
      t.insert("sensitivity_note", "d objective* / d limit, objective units per " + c.unit);
    }
    a.push_back(std::move(t));
  }
  return a;
}

toml::table x_table(const DesignSettings& settings, const DesignPoint& p, const OptimizerSummary* s,
                    const BeltOption& belt) {
  toml::table t;
  for (std::size_t j = 0; j < settings.variables.size(); ++j) {
    const auto& v = settings.variables[j];
    toml::table e{{"key", v.key},
                  {"unit", v.unit},
                  {"value", conveyor::design_value(p.design, v.key)},
                  {"fixed", v.fixed.has_value()}};
    if (!v.fixed) {
      e.insert("min", v.lower);
      e.insert("max", v.upper);
    }
    if (s && j < s->variables.size()) {
      e.insert("at_lower", s->variables[j].at_lower);
      e.insert("at_upper", s->variables[j].at_upper);
      if (v.fixed || s->variables[j].at_lower || s->variables[j].at_upper) {
        e.insert("sensitivity", s->variables[j].sensitivity);
        e.insert("sensitivity_note", v.fixed ? "d objective* / d value" : "d objective* / d bound");
      }
    }
    t.insert(v.name, std::move(e));
  }
  t.insert("belt", toml::table{{"value", belt.name},
                               {"from_catalogue", belt.from_catalogue},
                               {"thickness_m", p.design.belt.thickness_m},
                               {"Ex_Pa", p.design.belt.Ex_Pa},
                               {"Dy_N_m", p.design.belt.Dy_N_m},
                               {"Gxy_Pa", p.design.belt.Gxy_Pa},
                               {"mass_per_area_kg_m2", p.design.belt.mass_per_area_kg_m2()},
                               {"rated_tension_N_per_m", p.design.belt.rated_tension_N_per_m}});
  t.insert("stations_per_100m", p.stations_per_100m);
  return t;
}

toml::table point_table(const DesignSettings& settings, const DesignProblem& problem,
                        const DesignPoint& p, const OptimizerSummary* s, bool own_sag) {
  return toml::table{{"x", x_table(settings, p, s, problem.belt())},
                     {"objective", toml::table{{"kind", objective_kind_name(settings.objective)},
                                               {"name", problem.objective_name()},
                                               {"unit", problem.objective_unit()},
                                               {"value", p.objective}}},
                     {"breakdown", breakdown_table(p)},
                     {"constraints", constraints_array(problem, p, s)},
                     {"sag", sag_table(p, settings.sag_ratio_limit, own_sag)},
                     {"roll_loads", roll_table(p)},
                     {"model_outputs", [&] {
                        toml::table o;
                        for (std::size_t i = 0; i < conveyor_output_names().size(); ++i)
                          o.insert(conveyor_output_names()[i],
                                   toml::table{{"mean", p.outputs.mean[i]},
                                               {"lower95", p.outputs.lower95[i]},
                                               {"upper95", p.outputs.upper95[i]},
                                               {"unit", conveyor_output_units()[i]}});
                        return o;
                      }()}};
}

toml::table check_table(const DesignReport& r, const DesignProblem& problem, bool own_sag) {
  if (!r.check) return toml::table{{"ran", false}, {"why", r.check_skipped}};
  const FullModelCheck& c = *r.check;
  toml::table outputs;
  for (const auto& o : c.outputs)
    outputs.insert(o.name, toml::table{{"rom", o.predicted},
                                       {"rom_lower95", o.lower95},
                                       {"rom_upper95", o.upper95},
                                       {"full_model", o.full_model},
                                       {"std_error", o.std_error},
                                       {"inside_interval", o.inside},
                                       {"unit", o.unit},
                                       {"full_model_over_rom", o.full_model / o.predicted}});
  toml::table t{
      {"ran", true},
      {"mode", c.mode},
      {"fidelity", r.check_fidelity},
      {"template", r.check_template},
      {"outputs", std::move(outputs)},
      {"inside_interval", c.inside_interval},
      {"feasible_on_full_model", c.truth_feasible},
      {"violated_on_full_model", io::string_array(c.violated_on_truth)},
      {"x", io::number_array(c.x)},
      {"full_model_design",
       toml::table{{"x", x_table(problem.settings(), c.truth_point, nullptr, problem.belt())},
                   {"objective", c.truth_point.objective},
                   {"breakdown", breakdown_table(c.truth_point)},
                   {"constraints", constraints_array(problem, c.truth_point, nullptr)},
                   {"sag", sag_table(c.truth_point, problem.settings().sag_ratio_limit, own_sag)}}},
      {"model_design_objective", c.model_point.objective},
      {"truth_runs", c.truth_runs},
      {"refits", c.refits},
      {"runs_added", c.runs_added},
      {"time_s", r.check_time_s},
      {"notes", io::string_array(c.notes)}};
  if (!c.trust_region_report.empty()) t.insert("trust_region", c.trust_region_report);
  if (!r.refitted_model.empty()) t.insert("refitted_model", r.refitted_model);
  if (!c.bias_factors.empty()) {
    toml::table b;
    for (std::size_t i = 0; i < c.bias_factors.size(); ++i)
      b.insert(
          conveyor_output_names()[i],
          toml::table{{"factor", c.bias_factors[i]}, {"log_std_error", c.bias_log_std_errors[i]}});
    t.insert("bias_correction", std::move(b));
  }
  return t;
}

toml::array rounds_array(const DesignReport& r) {
  toml::array a;
  if (!r.check) return a;
  const FullModelCheck& c = *r.check;
  if (c.mode == "verification") {
    std::vector<std::string> outside;
    for (const auto& o : c.outputs)
      if (!o.inside) outside.push_back(o.name);
    a.push_back(toml::table{{"round", 1},
                            {"kind", "verification"},
                            {"x", io::number_array(c.x)},
                            {"truth_evaluated", true},
                            {"truth_feasible", c.truth_feasible},
                            {"truth_inside_interval", c.inside_interval},
                            {"outputs_outside", io::string_array(outside)},
                            {"refitted", false}});
    return a;
  }
  for (const auto& rr : c.rounds)
    a.push_back(toml::table{{"round", rr.round},
                            {"kind", "trust region"},
                            {"radius", rr.radius},
                            {"centre", io::number_array(rr.centre)},
                            {"candidate", io::number_array(rr.candidate)},
                            {"predicted_centre", rr.predicted_centre},
                            {"predicted_candidate", rr.predicted_candidate},
                            {"truth_centre", rr.truth_centre},
                            {"truth_candidate", rr.truth_candidate},
                            {"ratio", std::isfinite(rr.ratio) ? rr.ratio : -1e300},
                            {"surrogate_optimizer", to_string(rr.surrogate_optimizer)},
                            {"truth_evaluated", rr.truth_evaluated},
                            {"truth_feasible", rr.truth_feasible},
                            {"truth_inside_interval", rr.truth_inside_interval},
                            {"outputs_outside", io::string_array(rr.outputs_outside)},
                            {"refitted", rr.refitted},
                            {"accepted", rr.accepted},
                            {"note", rr.note}});
  return a;
}

}  // namespace

toml::table design_report_table(const DesignReport& r) {
  const DesignFile& f = *r.file;
  const DesignSummary& s = *r.summary;
  const bool own = s.model_has_own_sag;
  const DesignProblem base_problem(f.settings, f.base_belt, own);
  toml::table base = point_table(f.settings, base_problem, s.base, nullptr, own);
  base.insert("outside_validity", io::string_array(s.base_outside_validity));

  toml::array belts;
  for (const auto& b : s.belts) {
    toml::table t{{"name", b.belt.name}, {"considered", b.considered}};
    if (!b.considered) {
      t.insert("excluded_because", io::string_array(b.excluded_because));
    } else {
      t.insert("feasible", b.summary.feasible);
      t.insert("termination", to_string(b.summary.termination));
      t.insert("objective", b.summary.objective);
      t.insert("x", io::number_array(b.summary.x));
      t.insert("evaluations", b.summary.evaluations);
      t.insert("violated_constraints", io::string_array(b.summary.violated_constraints));
    }
    belts.push_back(std::move(t));
  }

  toml::table pareto{{"note", s.pareto_note},
                     {"x_axis", "idler stations per 100 m"},
                     {"y_axis", "main resistance per metre, N/m"}};
  toml::array pts;
  for (const auto& p : s.pareto)
    pts.push_back(toml::table{{"epsilon_stations_per_100m", p.epsilon},
                              {"stations_per_100m", p.stations_per_100m},
                              {"idler_spacing_m", 100 / p.stations_per_100m},
                              {"main_resistance_N_per_m", p.main_resistance_N_per_m},
                              {"feasible", p.feasible},
                              {"pareto_optimal", p.pareto_optimal},
                              {"termination", p.termination},
                              {"x", io::number_array(p.x)},
                              {"parts", parts_table(p.parts)}});
  pareto.insert("points", std::move(pts));

  toml::table t{{"command", "design"},
                {"code_version", r.code_version},
                {"command_line", r.command_line},
                {"created_utc", r.created_utc},
                {"title", f.title},
                {"design_file", f.source.string()},
                {"model", s.model},
                {"model_source", r.model_source},
                {"feasible", s.feasible()},
                {"variables",
                 [&] {
                   toml::array a;
                   for (const auto& v : f.settings.variables) a.push_back(v.name);
                   return a;
                 }()},
                {"evaluations", s.evaluations},
                {"design_time_s", s.design_time_s},
                {"check_time_s", r.check_time_s},
                {"wall_time_s", r.wall_time_s},
                {"base_design", std::move(base)},
                {"belts", std::move(belts)},
                {"pareto", std::move(pareto)},
                {"rounds", rounds_array(r)},
                {"extrapolation", io::string_array(r.extrapolated)},
                {"plots", io::string_array(r.plots)},
                {"warnings", io::string_array(r.warnings)},
                {"inputs", f.resolved}};
  if (s.feasible()) {
    const BeltOptimum& o = s.optimum();
    const DesignProblem problem(f.settings, o.belt, own);
    toml::table opt = point_table(f.settings, problem, o.point, &o.summary, own);
    for (auto&& [k, v] : opt) t.insert(k, v);
    t.insert("optimizer",
             toml::table{{"termination", to_string(o.summary.termination)},
                         {"message", o.summary.message},
                         {"local_runs", o.summary.local_runs},
                         {"kkt_residual", o.summary.kkt_residual},
                         {"last_local_result", o.summary.last_local_result},
                         {"last_local_feasible", o.summary.last_local_feasible},
                         {"finite_difference_gradients", o.summary.finite_difference_gradients}});
    toml::table saved;
    const auto& b = s.base.parts;
    const auto& q = o.point.parts;
    saved.insert("total", saved_percent(b.total_N_per_m(), q.total_N_per_m()));
    saved.insert("bulk_flexure", saved_percent(b.bulk_flexure_N_per_m, q.bulk_flexure_N_per_m));
    saved.insert("belt_flexure", saved_percent(b.belt_flexure_N_per_m, q.belt_flexure_N_per_m));
    saved.insert("indentation", saved_percent(b.indentation_N_per_m, q.indentation_N_per_m));
    saved.insert("idler_rotating",
                 saved_percent(b.idler_rotating_N_per_m, q.idler_rotating_N_per_m));
    saved.insert("objective", saved_percent(s.base.objective, o.point.objective));
    saved.insert("cost",
                 saved_percent(s.base.cost.total_per_m_year(), o.point.cost.total_per_m_year()));
    t.insert("savings_percent", std::move(saved));
    t.insert("outside_validity", io::string_array(o.outside_validity));
    t.insert("full_model_check", check_table(r, problem, own));
  } else {
    toml::array why;
    for (const auto& b : s.belts)
      if (b.considered)
        why.push_back(toml::table{
            {"belt", b.belt.name},
            {"message", b.summary.message},
            {"violated_constraints", io::string_array(b.summary.violated_constraints)}});
    t.insert("infeasible", std::move(why));
    t.insert("full_model_check", toml::table{{"ran", false}, {"why", "no feasible design"}});
  }
  return t;
}

std::string design_summary_text(const DesignReport& r) {
  const DesignFile& f = *r.file;
  const DesignSummary& s = *r.summary;
  std::ostringstream os;
  char line[512];
  os << "beltlab design: " << f.title << "\n";
  os << "  model: " << s.model << "\n";
  if (!s.feasible()) {
    os << "  NO FEASIBLE DESIGN:\n";
    for (const auto& b : s.belts) {
      if (!b.considered) {
        os << "    " << b.belt.name << ": not considered: " << b.excluded_because.front() << "\n";
        continue;
      }
      os << "    " << b.belt.name << ": cannot hold:";
      for (const auto& c : b.summary.violated_constraints) os << " '" << c << "'";
      os << "\n";
    }
    return os.str();
  }
  const BeltOptimum& o = s.optimum();
  const DesignPoint& p = o.point;
  const DesignPoint& b = s.base;
  const DesignProblem problem(f.settings, o.belt, s.model_has_own_sag);
  std::snprintf(line, sizeof line, "  optimum (%s, %d model evaluations, %.1f s):\n",
                to_string(o.summary.termination), s.evaluations, s.design_time_s);
  os << line;
  std::snprintf(line, sizeof line,
                "    belt %s, idler spacing %.3f m (%.1f stations per 100 m), pretension %.2f kN\n",
                o.belt.name.c_str(), p.design.station.idler_spacing_m, p.stations_per_100m,
                p.design.operation.pretension_N / 1e3);
  os << line;
  for (std::size_t j = 0; j < f.settings.variables.size(); ++j) {
    const auto& v = f.settings.variables[j];
    if (v.key.rfind("belt.", 0) == 0 && !v.fixed) {
      std::snprintf(line, sizeof line, "    %s = %.4g %s\n", v.key.c_str(),
                    conveyor::design_value(p.design, v.key), v.unit.c_str());
      os << line;
    }
  }
  std::snprintf(line, sizeof line, "  %-34s %10s %10s %8s\n", "main resistance per metre", "base",
                "optimum", "saved");
  os << line;
  const auto row = [&](const char* name, double base, double opt) {
    std::snprintf(line, sizeof line, "  %-34s %8.3f N %8.3f N %7.1f %%\n", name, base, opt,
                  saved_percent(base, opt));
    os << line;
  };
  row("  bulk flexure (model)", b.parts.bulk_flexure_N_per_m, p.parts.bulk_flexure_N_per_m);
  row("  belt flexure (model)", b.parts.belt_flexure_N_per_m, p.parts.belt_flexure_N_per_m);
  row("  indentation (cover on the rolls)", b.parts.indentation_N_per_m,
      p.parts.indentation_N_per_m);
  row("  idler rotating", b.parts.idler_rotating_N_per_m, p.parts.idler_rotating_N_per_m);
  row("  total", b.parts.total_N_per_m(), p.parts.total_N_per_m());
  row("  DIN 22101 f = 0.02, carrying side", b.din22101_N_per_m, p.din22101_N_per_m);
  if (f.settings.objective == ObjectiveKind::kCost) {
    std::snprintf(line, sizeof line,
                  "  cost per metre and year: base %.2f, optimum %.2f (capital %.2f + energy "
                  "%.2f), saved %.1f %%\n",
                  b.cost.total_per_m_year(), p.cost.total_per_m_year(), p.cost.capital_per_m_year,
                  p.cost.energy_per_m_year,
                  saved_percent(b.cost.total_per_m_year(), p.cost.total_per_m_year()));
    os << line;
  }
  os << "  constraints at the optimum (value / limit):\n";
  for (std::size_t i = 0; i < problem.constraints().size(); ++i) {
    const auto& c = problem.constraints()[i];
    const auto& k = o.summary.constraints[i];
    std::snprintf(line, sizeof line, "    %-50s %10.4g / %-10.4g %s\n", c.name.c_str(),
                  p.constraint_values[i], c.limit,
                  k.active ? ("ACTIVE, multiplier " + std::to_string(k.multiplier)).c_str() : "");
    os << line;
  }
  for (std::size_t j = 0; j < o.summary.variables.size(); ++j) {
    const auto& v = o.summary.variables[j];
    if (v.at_lower || v.at_upper) {
      std::snprintf(line, sizeof line, "    %s at its %s bound, d objective / d bound = %.4g\n",
                    v.name.c_str(), v.at_lower ? "lower" : "upper", v.sensitivity);
      os << line;
    }
  }
  std::snprintf(
      line, sizeof line,
      "  sag ratio: DIN 22101 %.4f%s; base %.4f; roll loads middle %.0f N, side %.0f N "
      "(upper 95 %%: %.0f, %.0f; rating %.0f N)\n",
      p.din_sag_ratio,
      s.model_has_own_sag ? (", full model " + std::to_string(p.model_sag_ratio) + " (upper 95 % " +
                             std::to_string(p.model_sag_ratio_upper95) + ")")
                                .c_str()
                          : "",
      b.din_sag_ratio, p.outputs.mean[kMiddleRollLoad], p.outputs.mean[kSideRollLoad],
      p.outputs.upper95[kMiddleRollLoad], p.outputs.upper95[kSideRollLoad], p.roll_load_rating_N);
  os << line;
  if (s.belts.size() > 1) {
    os << "  belts:";
    for (const auto& k : s.belts) {
      if (!k.considered)
        os << " " << k.belt.name << " (outside the model)";
      else if (!k.summary.feasible)
        os << " " << k.belt.name << " (infeasible)";
      else {
        std::snprintf(line, sizeof line, " %s %.3f", k.belt.name.c_str(), k.summary.objective);
        os << line;
      }
      os << ";";
    }
    os << "\n";
  }
  if (!s.pareto.empty()) {
    os << "  least main resistance at so many idler stations per 100 m (* Pareto-optimal):\n";
    for (const auto& q : s.pareto) {
      std::snprintf(line, sizeof line, "    %6.1f stations/100 m  lT %.3f m  %8.3f N/m %s\n",
                    q.stations_per_100m, 100 / q.stations_per_100m, q.main_resistance_N_per_m,
                    !q.feasible        ? " (infeasible)"
                    : q.pareto_optimal ? "*"
                                       : "");
      os << line;
    }
  } else if (!s.pareto_note.empty()) {
    os << "  Pareto front: " << s.pareto_note << "\n";
  }
  if (!r.extrapolated.empty()) {
    os << "  the reduced model extrapolates in properties its training did not vary:";
    for (const auto& e : r.extrapolated) os << " " << e << ";";
    os << "\n";
  }
  if (r.check) {
    const FullModelCheck& c = *r.check;
    std::snprintf(line, sizeof line, "  full-model check (%s, %s; %d run(s), %.0f s):\n",
                  c.mode.c_str(), r.check_fidelity.c_str(), c.truth_runs, r.check_time_s);
    os << line;
    if (c.mode != "verification") {
      const conveyor::ConveyorDesign& d = c.truth_point.design;
      std::snprintf(line, sizeof line,
                    "    the design after the trust region: idler spacing %.3f m, pretension "
                    "%.2f kN; main resistance %.3f N/m on the model, %.3f N/m on the full model "
                    "(on the model %.1f %% below the base design)\n",
                    d.station.idler_spacing_m, d.operation.pretension_N / 1e3,
                    c.model_point.parts.total_N_per_m(), c.truth_point.parts.total_N_per_m(),
                    100 * (1 - c.model_point.parts.total_N_per_m() / b.parts.total_N_per_m()));
      os << line;
    }
    for (const auto& q : c.outputs) {
      std::snprintf(line, sizeof line,
                    "    %-28s model %10.4g [%10.4g, %10.4g]  full model %10.4g +- %.2g  %s\n",
                    q.name.c_str(), q.predicted, q.lower95, q.upper95, q.full_model, q.std_error,
                    q.inside ? "inside" : "OUTSIDE");
      os << line;
    }
    os << "    on the full model's values the design is "
       << (c.truth_feasible ? "feasible" : "INFEASIBLE");
    for (const auto& v : c.violated_on_truth) os << " ('" << v << "')";
    std::snprintf(line, sizeof line, "; main resistance %.3f N/m there\n",
                  c.truth_point.parts.total_N_per_m());
    os << line;
    if (!c.trust_region_report.empty()) os << "    " << c.trust_region_report << "\n";
    for (const auto& n : c.notes) os << "    note: " << n << "\n";
  } else {
    os << "  full-model check: " << r.check_skipped << "\n";
  }
  for (const auto& w : r.warnings) os << "  warning: " << w << "\n";
  for (const auto& pl : r.plots) os << "  plot: " << pl << "\n";
  return os.str();
}

}  // namespace beltlab::designer
