#include "check_command.hpp"

#include <omp.h>

#include <cstdio>
#include <filesystem>
#include <iostream>

#include "beltlab/version.hpp"
#include "cli/flag_checks.hpp"
#include "core/error.hpp"
#include "fullmodel/io/output_files.hpp"
#include "fullmodel/io/toml_arrays.hpp"
#include "stability/stability.hpp"

namespace beltlab::cli {

namespace st = beltlab::stability;

void add_check_command(CLI::App& app, CheckArgs& a) {
  a.command = app.add_subcommand("check", "verification suites of the full model");
  a.command->require_subcommand(1);
  a.stability = a.command->add_subcommand(
      "stability",
      "numerical stability suite (docs/stability.md): each case runs with bounded "
      "energy and sensible outputs, or stops with its named diagnosis");
  auto* s = a.stability;
  s->add_flag("--quick", a.quick, "only the quick subset (the cases tests/stability runs)");
  s->add_option("--case", a.cases, "run only this case (repeatable)");
  s->add_option("--json", a.json, "JSON report file");
  s->add_option("--threads", a.threads, "OpenMP threads per run")
      ->check(whole_number(1, kMaxThreads));
  s->add_option("--scenes", a.scenes_dir, "folder of the scene files (default data/scenes)");
  s->add_option("--state-dir", a.state_dir,
                "folder for the states saved by stopping cases (default stability_state)");
  s->add_flag("--overwrite", a.overwrite, "replace an existing JSON report");
}

int run_check(const CheckArgs& a, const std::string& command_line) {
  if (!std::filesystem::is_directory(a.scenes_dir))
    throw InputError("--scenes " + a.scenes_dir +
                     ": not a folder; give the data/scenes folder of the source tree");
  if (!a.json.empty()) io::check_output_path(a.json, a.overwrite, "--json");
  std::vector<const st::Case*> list;
  if (!a.cases.empty()) {
    for (const auto& n : a.cases) list.push_back(&st::find_case(n));
  } else {
    for (const auto& c : st::cases())
      if (!a.quick || c.quick) list.push_back(&c);
  }
  const st::SuiteOptions opt{a.scenes_dir, a.state_dir, a.threads};
  std::printf("%-28s %-6s %-6s %-5s %8s  %s\n", "case", "expect", "got", "ok", "wall_s",
              "diagnosis / key figures");
  toml::array rows;
  int deviations = 0;
  double total = 0;
  for (const st::Case* c : list) {
    const st::CaseResult r = st::run_case(*c, opt);
    total += r.wall_s;
    if (!r.passed) ++deviations;
    std::string detail;
    if (r.outcome == "stops") {
      detail = r.diagnosis.empty() ? "(no named diagnosis)" : r.diagnosis;
    } else {
      char buf[64];
      for (const auto& [k, v] : r.figures) {
        std::snprintf(buf, sizeof buf, "%.4g", v);
        detail += (detail.empty() ? "" : ", ") + k + " " + buf;
      }
      for (const auto& t : r.text_figures) detail += (detail.empty() ? "" : ", ") + t;
    }
    std::printf("%-28s %-6s %-6s %-5s %8.1f  %s\n", c->name.c_str(),
                c->expect_stop ? "stops" : "runs", r.outcome.c_str(), r.passed ? "yes" : "NO",
                r.wall_s, detail.c_str());
    for (const auto& f : r.failures) std::printf("    deviation: %s\n", f.c_str());
    std::fflush(stdout);

    toml::table row;
    row.insert("case", c->name);
    row.insert("scene_file", c->scene_file);
    row.insert("overrides", io::string_array(c->overrides));
    row.insert("expected", c->expect_stop ? "stops" : "runs");
    if (c->expect_stop) row.insert("expected_diagnosis", c->diagnosis);
    row.insert("outcome", r.outcome);
    row.insert("passed", r.passed);
    row.insert("wall_time_s", r.wall_s);
    if (r.outcome == "stops") {
      row.insert("diagnosis", r.diagnosis);
      row.insert("message", r.message);
      row.insert("saved_state", r.saved_state);
    }
    row.insert("figures", io::key_value_table(r.figures));
    row.insert("deviations", io::string_array(r.failures));
    rows.push_back(std::move(row));
  }
  std::printf("%zu cases, %d deviating, %.1f s\n", list.size(), deviations, total);
  if (!a.json.empty()) {
    toml::table t;
    t.insert("suite", "stability");
    t.insert("code_version", std::string(kGitVersion));
    t.insert("command_line", command_line);
    t.insert("date_utc", io::utc_now_iso8601());
    t.insert("threads", a.threads > 0 ? a.threads : omp_get_max_threads());
    t.insert("quick", a.quick);
    t.insert("cases", static_cast<int64_t>(list.size()));
    t.insert("deviations", deviations);
    t.insert("wall_time_s", total);
    t.insert("results", std::move(rows));
    io::write_text_atomically(a.json, io::to_json(t));
  }
  return deviations == 0 ? 0 : 1;
}

}  // namespace beltlab::cli
