// beltlab: the command-line front end of every step of the chain.
#include <CLI/CLI.hpp>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <iostream>

#include "batch/session.hpp"
#include "beltlab/version.hpp"
#include "cli/calibrate_command.hpp"
#include "cli/check_command.hpp"
#include "cli/design_command.hpp"
#include "cli/estimate_command.hpp"
#include "cli/flag_checks.hpp"
#include "cli/report_command.hpp"
#include "cli/rom_commands.hpp"
#include "cli/run_outputs.hpp"
#include "cli/study_command.hpp"
#include "cli/train_command.hpp"
#include "core/error.hpp"
#include "core/stop_request.hpp"
#include "fullmodel/fullmodel.hpp"
#include "fullmodel/io/output_files.hpp"

namespace {

std::string command_line(int argc, char** argv) {
  std::string s;
  for (int i = 0; i < argc; ++i) s += (i ? " " : "") + std::string(argv[i]);
  return s;
}

// Under mpirun rank 0 runs `command` (a calibration, a study, a training set) and the other ranks
// run the DEM and full-model runs it hands out (docs/cluster.md); alone, the command runs. MPI
// may take its own arguments out of argc, argv before the command reads them.
template <class Command>
int on_root_rank(int& argc, char**& argv, const Command& command) {
  beltlab::batch::Session session(argc, argv);
  if (!session.is_root()) return session.serve();
  return command();
}

void print_summary(const beltlab::io::RunRecord& r) {
  std::printf("scene %s: %lld particles, %lld steps, dt %.3g s, wall %.2f s", r.scene.c_str(),
              r.stats.particles, r.stats.steps, r.stats.dt_s, r.stats.wall_time_s);
  if (r.stats.particle_steps_per_s > 0)
    std::printf(", %.3g particle-steps/s", r.stats.particle_steps_per_s);
  std::printf("\n");
  for (auto&& [k, v] : r.results) {
    if (!(v.is_floating_point() || v.is_integer() || v.is_string())) continue;
    std::cout << "  " << k.str() << " = " << beltlab::io::node_text(v);
    auto it = r.result_units.find(std::string(k.str()));
    if (it != r.result_units.end() && it->second != "-") std::cout << " " << it->second;
    std::cout << "\n";
  }
  for (const auto& w : r.warnings) std::cout << "  warning: " << w << "\n";
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"beltlab: belt conveyor design with coupled FEM/DEM"};
  app.set_version_flag(
      "--version", std::string("beltlab ") + beltlab::kVersion + " (" + beltlab::kGitVersion + ")");
  app.require_subcommand(1);

  // beltlab run SCENE.toml
  auto* run = app.add_subcommand("run", "run a scene file");
  std::string scene_file, out_file, json_file, vtk_dir;
  std::vector<std::string> sets;
  beltlab::fullmodel::RunOptions opt;
  bool overwrite = false, quiet = false;
  std::string resume_file;
  run->add_option("scene", scene_file, "scene file (TOML); not with --resume");
  run->add_option("--set", sets, "override a scene key: --set dem.dt=1e-5 (repeatable)");
  run->add_option("--out", out_file, "HDF5 results file");
  run->add_option("--json", json_file, "JSON summary file");
  run->add_option("--vtk", vtk_dir, "folder for ParaView output (.vtp frames + .pvd)");
  using beltlab::cli::whole_number;
  constexpr long long kMaxSteps = beltlab::cli::kMaxSeed;
  run->add_option("--vtk-every", opt.vtk_every, "steps between VTK frames (default: the scene's)")
      ->check(whole_number(1, kMaxSteps));
  run->add_option("--threads", opt.threads, "OpenMP threads")
      ->check(whole_number(1, beltlab::cli::kMaxThreads));
  run->add_option("--seed", opt.seed, "random seed")
      ->check(whole_number(0, beltlab::cli::kMaxSeed));
  run->add_flag("--overwrite", overwrite, "replace existing output files");
  run->add_flag("--quiet", quiet, "no progress line");
  run->add_option("--checkpoint-every", opt.checkpoint_every,
                  "solver steps between restart files (docs/restart.md)")
      ->check(whole_number(1, kMaxSteps));
  run->add_option("--checkpoint", opt.checkpoint_file,
                  "restart file, replaced atomically at every checkpoint");
  run->add_option("--resume", resume_file,
                  "continue the run of this restart file (scene, seed, outputs from the file)");

  // beltlab train PLAN.toml --out runs.h5 (cli/train_command.hpp)
  beltlab::cli::TrainArgs train_args;
  beltlab::cli::add_train_command(app, train_args);

  // beltlab fit RUNS.h5 --out ROM.h5, beltlab predict ROM.h5 (cli/rom_commands.hpp)
  beltlab::cli::FitArgs fit_args;
  beltlab::cli::add_fit_command(app, fit_args);
  beltlab::cli::PredictArgs predict_args;
  beltlab::cli::add_predict_command(app, predict_args);

  // beltlab report KIND (cli/report_command.hpp)
  beltlab::cli::ReportArgs report_args;
  beltlab::cli::add_report_command(app, report_args);

  // beltlab keys
  auto* keys = app.add_subcommand("keys", "print the scene key reference (Markdown)");
  std::string keys_out;
  keys->add_option("--out", keys_out, "write to this file instead of standard output");

  // beltlab fit-repose FILE
  auto* fit = app.add_subcommand(
      "fit-repose", "fit the angle of repose to a heap (beltlab HDF5 results or LIGGGHTS dump)");
  std::string fit_file;
  beltlab::fullmodel::ReposeFitOptions fit_opt;
  double fit_max_z = INFINITY;
  fit->add_option("file", fit_file, "beltlab results (.h5) or LIGGGHTS dump (x y z radius)")
      ->required();
  fit->add_option("--centre-x", fit_opt.centre_x, "heap axis x, m");
  fit->add_option("--centre-y", fit_opt.centre_y, "heap axis y, m");
  fit->add_option("--floor-z", fit_opt.floor_z, "floor height, m");
  fit->add_option("--sectors", fit_opt.sectors, "azimuthal sectors")->check(CLI::Range(3, 360));
  fit->add_option("--lower", fit_opt.lower, "lower end of the flank, fraction of heap height")
      ->check(CLI::Range(0.0, 1.0));
  fit->add_option("--upper", fit_opt.upper, "upper end of the flank, fraction of heap height")
      ->check(CLI::Range(0.0, 1.0));
  fit->add_option("--max-z", fit_max_z, "ignore particles above this height, m");

  // beltlab scenes
  auto* scenes = app.add_subcommand("scenes", "list the scene builders");

  // beltlab calibrate CONFIG.toml (cli/calibrate_command.hpp)
  beltlab::cli::CalibrateArgs calibrate_args;
  beltlab::cli::add_calibrate_command(app, calibrate_args);

  // beltlab estimate RIG.toml (cli/estimate_command.hpp)
  beltlab::cli::EstimateArgs estimate_args;
  beltlab::cli::add_estimate_command(app, estimate_args);

  // beltlab design DESIGN.toml (cli/design_command.hpp)
  beltlab::cli::DesignArgs design_args;
  beltlab::cli::add_design_command(app, design_args);

  // beltlab study NAME (cli/study_command.hpp)
  beltlab::cli::StudyArgs study_args;
  beltlab::cli::add_study_command(app, study_args);

  // beltlab check stability (cli/check_command.hpp)
  beltlab::cli::CheckArgs check_args;
  beltlab::cli::add_check_command(app, check_args);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // A bad flag is bad input, as a bad scene key: exit code 2 (--help, --version: 0).
    return app.exit(e) == 0 ? 0 : 2;
  }
  // SIGTERM, SIGINT: stop at the next safe step (a restart file first where there is one).
  beltlab::install_stop_handlers();

  try {
    if (*keys) {
      const std::string md = beltlab::fullmodel::key_reference_markdown();
      if (keys_out.empty())
        std::cout << md;
      else
        beltlab::io::write_text_atomically(keys_out, md);
      return 0;
    }
    if (*fit) {
      std::vector<beltlab::Vec3> pos, kept;
      std::vector<double> rad, kept_r;
      beltlab::fullmodel::read_particles(fit_file, pos, rad);
      for (size_t i = 0; i < pos.size(); ++i)
        if (pos[i].z() < fit_max_z) kept.push_back(pos[i]), kept_r.push_back(rad[i]);
      const auto f = beltlab::fullmodel::fit_repose_angle(kept, kept_r, fit_opt);
      std::printf(
          "angle_of_repose_deg %.3f\nangle_of_repose_std_error_deg %.3f\n"
          "heap_height_m %.5f\nheap_radius_m %.5f\nsectors_used %d\nparticles %zu\n",
          f.angle_deg, f.angle_std_error_deg, f.heap_height_m, f.heap_radius_m, f.sectors_used,
          kept.size());
      return 0;
    }
    if (*calibrate_args.command)
      return on_root_rank(argc, argv, [&] {
        return beltlab::cli::run_calibrate_command(calibrate_args, command_line(argc, argv));
      });
    if (*study_args.command)
      return on_root_rank(argc, argv, [&] {
        return beltlab::cli::run_study_command(study_args, command_line(argc, argv));
      });
    if (*train_args.command)
      return on_root_rank(argc, argv, [&] { return beltlab::cli::run_train(train_args); });
    if (*report_args.command)
      return beltlab::cli::run_report(report_args, command_line(argc, argv));
    if (*fit_args.command) return beltlab::cli::run_fit(fit_args, command_line(argc, argv));
    if (*predict_args.command)
      return beltlab::cli::run_predict(predict_args, command_line(argc, argv));
    if (*design_args.command)
      return beltlab::cli::run_design(design_args, command_line(argc, argv));
    if (*estimate_args.command)
      return beltlab::cli::run_estimate(estimate_args, command_line(argc, argv));
    if (*check_args.command) return beltlab::cli::run_check(check_args, command_line(argc, argv));
    if (*scenes) {
      for (const auto& n : beltlab::fullmodel::scene_names())
        std::cout << n << ": " << beltlab::fullmodel::scene_builder(n).summary() << "\n";
      return 0;
    }
    std::string run_command = command_line(argc, argv);
    std::shared_ptr<const beltlab::io::SceneConfig> scene;
    if (!resume_file.empty()) {
      if (!scene_file.empty() || !sets.empty() || run->count("--seed") ||
          run->count("--checkpoint-every") || run->count("--checkpoint"))
        throw beltlab::InputError(
            "--resume takes the scene, --set overrides, seed and checkpoint settings from the "
            "restart file; give none of SCENE, --set, --seed, --checkpoint-every, --checkpoint");
      auto r = beltlab::fullmodel::load_restart(resume_file);
      if (run->count("--threads")) r.options.threads = opt.threads;
      opt = r.options;
      scene = r.scene;
      // The outputs the run was started with, unless given again.
      auto& notes = opt.checkpoint_notes;
      if (out_file.empty()) out_file = notes["out"];
      if (json_file.empty()) json_file = notes["json"];
      overwrite = overwrite || notes["overwrite"] == "1";
      run_command = notes["command_line"] + "  # resumed: " + run_command;
    } else {
      if (scene_file.empty()) throw beltlab::InputError("run: give a scene file or --resume FILE");
      std::vector<beltlab::io::Override> overrides;
      for (const auto& s : sets) overrides.push_back(beltlab::io::parse_override(s));
      scene = beltlab::fullmodel::load_scene(scene_file, overrides);
      if (opt.checkpoint_every > 0)
        beltlab::io::check_output_path(opt.checkpoint_file, overwrite, "--checkpoint");
      opt.checkpoint_notes = {{"out", out_file},
                              {"json", json_file},
                              {"overwrite", overwrite ? "1" : "0"},
                              {"command_line", run_command}};
    }
    // Refuse to overwrite, unwritable folders and outputs in use before spending any time on
    // the run.
    const beltlab::cli::RunOutputs outputs({out_file, json_file,
                                            opt.checkpoint_every > 0 ? opt.checkpoint_file : "",
                                            vtk_dir, overwrite});
    opt.quiet = quiet;
    opt.overwrite = overwrite;
    opt.vtk_dir = vtk_dir;
    const auto record = beltlab::fullmodel::run_scene(scene, opt);
    const int written = outputs.write(record, {run_command, beltlab::io::utc_now_iso8601()});
    if (!quiet) print_summary(record);
    return written;
  } catch (const beltlab::InputError& e) {
    std::cerr << "beltlab: input error: " << e.what() << "\n";
    return 2;
  } catch (const beltlab::OutputError& e) {
    std::cerr << "beltlab: output error: " << e.what() << "\n";
    return 3;
  } catch (const beltlab::InstabilityError& e) {
    std::cerr << "beltlab: run unstable: " << e.what() << "\n";
    return 4;
  } catch (const beltlab::RunStopped& e) {
    // 6: continue it (run --resume, or the same calibrate / study command); 7: nothing kept.
    std::cerr << "beltlab: " << e.what() << "\n";
    return e.resumable() ? 6 : 7;
  } catch (const std::exception& e) {
    // A defect of beltlab itself (a broken invariant), not of the input: say so instead of
    // std::terminate's abort.
    std::cerr << "beltlab: internal error (please report): " << e.what() << "\n";
    return 1;
  }
}
