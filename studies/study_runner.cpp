#include "study_runner.hpp"

#include <hdf5.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <map>

#include "batch/batch.hpp"
#include "core/error.hpp"
#include "core/options_validity.hpp"
#include "core/stop_request.hpp"
#include "fullmodel/fullmodel.hpp"
#include "fullmodel/io/hdf5_datasets.hpp"
#include "fullmodel/io/material_file.hpp"
#include "fullmodel/io/output_files.hpp"
#include "fullmodel/io/output_lock.hpp"
#include "fullmodel/io/run_reader.hpp"

namespace beltlab::studies {

namespace fs = std::filesystem;

bool StudyOptions::IsValid(std::string* why) const {
  if (out_dir.empty()) return invalid(why, "--out: give the study's output folder");
  if (threads < 0) return invalid(why, "--threads must be >= 1");
  if (plots && plot_script.empty()) return invalid(why, "plots asked for but no plot script given");
  return true;
}

namespace {

std::string error_text(const std::exception_ptr& e) {
  try {
    std::rethrow_exception(e);
  } catch (const std::exception& x) {
    return x.what();
  } catch (...) {
    return "unknown error";
  }
}

/// Copies every object of the root group of `file` into group `dst` (HDF5 H5Ocopy: datasets,
/// groups and their attributes as they are).
void copy_root_into(const fs::path& file, hid_t dst) {
  const hid_t src = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (src < 0) throw OutputError("study.h5: cannot open the point file " + file.string());
  struct Ctx {
    hid_t src, dst;
    bool ok = true;
  } ctx{src, dst};
  H5Literate(
      src, H5_INDEX_NAME, H5_ITER_INC, nullptr,
      [](hid_t, const char* name, const H5L_info_t*, void* data) -> herr_t {
        auto* c = static_cast<Ctx*>(data);
        if (H5Ocopy(c->src, name, c->dst, name, H5P_DEFAULT, H5P_DEFAULT) < 0) c->ok = false;
        return 0;
      },
      &ctx);
  H5Fclose(src);
  if (!ctx.ok) throw OutputError("study.h5: copying " + file.string() + " failed");
}

void write_string_dataset(hid_t file, const char* name, const std::string& text) {
  const hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, text.size() + 1);
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t d = H5Dcreate2(file, name, type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  H5Dwrite(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, text.c_str());
  H5Dclose(d);
  H5Sclose(space);
  H5Tclose(type);
}

/// study.h5: /points/<label>/ from each stored point file, /table_json the study table. Built in
/// memory and written atomically (io::write_hdf5's reasons: a full disk leaves no half-written
/// file, and libhdf5 no file it cannot close).
void write_study_hdf5(const fs::path& file,
                      const std::vector<std::pair<std::string, fs::path>>& pts,
                      const std::string& table_json) {
  const std::string image = io::hdf5_image("study.h5", [&](H5::H5File& h5) {
    const hid_t f = h5.getId();
    const hid_t g = H5Gcreate2(f, "points", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    try {
      for (const auto& [label, path] : pts) {
        const hid_t pg = H5Gcreate2(g, label.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
        copy_root_into(path, pg);
        H5Gclose(pg);
      }
      write_string_dataset(f, "table_json", table_json);
    } catch (...) {
      H5Gclose(g);
      throw;
    }
    H5Gclose(g);
  });
  io::write_text_atomically(file, image);
}

}  // namespace

namespace {

/// The study restricted to the points named in `only` (all when empty); InputError for a name
/// that is not a point of the study.
StudyDefinition select_points(const StudyDefinition& study, const std::vector<std::string>& only) {
  if (only.empty()) return study;
  StudyDefinition s = study;
  s.points.clear();
  for (const auto& label : only) {
    auto it = std::find_if(study.points.begin(), study.points.end(),
                           [&](const StudyPoint& p) { return p.label == label; });
    if (it == study.points.end())
      throw InputError("--only " + label + ": not a point of study " + study.name +
                       " (its points: " + study.points.front().label + " ... " +
                       study.points.back().label + ")");
    s.points.push_back(*it);
  }
  return s;
}

}  // namespace

StudySummary run_study(const StudyDefinition& full_study, const StudyOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  const StudyDefinition study = select_points(full_study, opt.only);
  std::string why;
  if (!opt.IsValid(&why)) throw InputError(why);
  StudySummary sum;
  sum.json_file = opt.out_dir / "study.json";
  sum.hdf5_file = opt.out_dir / "study.h5";
  io::check_output_folder(opt.out_dir, "--out");
  std::error_code made;
  fs::create_directories(opt.out_dir / "points", made);
  if (made)
    throw OutputError("--out '" + opt.out_dir.string() + "': cannot create its folder points/ (" +
                      made.message() + ")");
  // One study per folder at a time: two would write the same points and tables.
  const io::OutputLock lock(opt.out_dir, "study folder (--out)");
  io::check_output_path(sum.json_file, opt.overwrite, "study.json");
  io::check_output_path(sum.hdf5_file, opt.overwrite, "study.h5");

  // Every point's scene, resolved and checked before anything runs.
  const size_t n = study.points.size();
  std::vector<std::shared_ptr<const io::SceneConfig>> scenes(n);
  std::vector<fs::path> files(n);
  for (size_t i = 0; i < n; ++i) {
    const StudyPoint& p = study.points[i];
    toml::table t = io::read_scene_file(p.scene_file);
    auto o = p.overrides;
    o.insert(o.end(), opt.overrides.begin(), opt.overrides.end());
    for (const auto& [key, from] : p.file_inputs) {
      auto it = std::find_if(full_study.points.begin(), full_study.points.end(),
                             [&](const StudyPoint& q) { return q.label == from; });
      if (it == full_study.points.end() || !it->file_inputs.empty())
        throw std::logic_error("study " + study.name + ", point " + p.label + ": '" + from +
                               "' is not a first-stage point of the study");
      o.push_back({key, "\"" + (opt.out_dir / "points" / (from + ".h5")).string() + "\""});
    }
    try {
      scenes[i] = fullmodel::make_scene(std::move(t), o, p.scene_file.string());
    } catch (const InputError& e) {
      throw InputError("study " + study.name + ", point " + p.label + ": " + e.what());
    }
    files[i] = opt.out_dir / "points" / (p.label + ".h5");
  }

  // Stored points with the same inputs and seed are reused; others are refused unless
  // overwrite.
  std::vector<io::RunRecord> records(n);
  std::vector<char> have(n, 0);
  sum.points.resize(n);
  std::vector<batch::Job> jobs;
  std::vector<size_t> job_point;
  for (size_t i = 0; i < n; ++i) {
    sum.points[i].label = study.points[i].label;
    const unsigned long long seed = batch::job_seed(opt.seed, i);
    if (fs::exists(files[i]) && !opt.overwrite) {
      io::RunRecord r = io::read_hdf5(files[i]);
      if (r.inputs.table != scenes[i]->table() || r.stats.seed != seed)
        throw InputError("study " + study.name + ": " + files[i].string() +
                         " holds a run with other inputs or seed than point " +
                         study.points[i].label +
                         "; give another --out, or --overwrite to run it again");
      records[i] = std::move(r);
      have[i] = 1;
      sum.points[i].reused = true;
      sum.points[i].wall_time_s = records[i].stats.wall_time_s;
      continue;
    }
    batch::Job j;
    j.scene = scenes[i]->table();
    j.source = study.points[i].scene_file.string();
    j.options.threads = opt.threads;
    j.options.seed = seed;
    j.options.quiet = true;
    jobs.push_back(std::move(j));
    job_point.push_back(i);
  }
  if (!opt.quiet)
    std::fprintf(stderr, "study %s: %zu points, %zu to run, %zu stored\n", study.name.c_str(), n,
                 jobs.size(), n - jobs.size());
  // Two stages: the points that read other points' files run after all the others.
  const size_t total = jobs.size();
  std::vector<batch::Job> stage_jobs[2];
  std::vector<size_t> stage_point[2];
  for (size_t j = 0; j < jobs.size(); ++j) {
    const int st = study.points[job_point[j]].file_inputs.empty() ? 0 : 1;
    stage_jobs[st].push_back(std::move(jobs[j]));
    stage_point[st].push_back(job_point[j]);
  }
  size_t done = 0;
  try {
    for (int st = 0; st < 2; ++st) {
      const std::vector<size_t>& point_of = stage_point[st];
      batch::run_batch(stage_jobs[st], [&](batch::Outcome&& o) {
        const size_t i = point_of[o.index];
        PointReport& pr = sum.points[i];
        pr.rank = o.rank;
        ++done;
        if (o.error) {
          pr.error = error_text(o.error);
          if (!opt.quiet)
            std::fprintf(stderr, "[%zu/%zu] %s failed: %s\n", done, total, pr.label.c_str(),
                         pr.error.c_str());
          return;
        }
        pr.wall_time_s = o.record.stats.wall_time_s;
        io::write_hdf5(o.record, {opt.command_line, io::utc_now_iso8601()}, files[i]);
        // The table is made from the record as its file holds it (integers and booleans as
        // reals, run_reader.hpp), which is what a record from another MPI rank and a reused point
        // are: so the table is the same whichever rank ran a point and whether it was stored.
        records[i] = io::read_hdf5(files[i]);
        have[i] = 1;
        if (!opt.quiet)
          std::fprintf(stderr, "[%zu/%zu] %s: %.1f s (rank %d)\n", done, total, pr.label.c_str(),
                       pr.wall_time_s, pr.rank);
      });
    }
  } catch (const RunStopped&) {
    // Every point file is written whole (atomically) as its run ends: those are kept and the
    // same command reuses them; the runs under way are dropped.
    const auto stored = static_cast<size_t>(std::count(have.begin(), have.end(), 1));
    throw RunStopped("study " + study.name + " stopped by " + stop_signal_name() + ": " +
                         std::to_string(stored) + " of " + std::to_string(n) +
                         " points are stored in " + (opt.out_dir / "points").string() +
                         " (the points under way are not); the same command continues from them",
                     true);
  }

  // The table.
  toml::table table;
  table.insert("study", study.name);
  table.insert("summary", study.summary);
  table.insert("variant", opt.variant);
  table.insert("command_line", opt.command_line);
  table.insert("created_utc", io::utc_now_iso8601());
  if (!study.axes.empty()) {
    // The swept keys in the study file's order (a TOML table would sort them by name).
    toml::array axes;
    for (const auto& a : study.axes)
      axes.push_back(toml::table{{"key", a.key}, {"short_name", a.short_name}, {"unit", a.unit}});
    table.insert("axes", std::move(axes));
  }
  toml::array points;
  std::vector<std::pair<std::string, fs::path>> stored;
  double run_time_sum = 0;
  for (size_t i = 0; i < n; ++i) {
    const StudyPoint& p = study.points[i];
    toml::table t;
    t.insert("label", p.label);
    t.insert("case", p.case_name);
    toml::table c;
    for (const auto& [k, v] : p.coordinates) c.insert(k, v);
    t.insert("coordinates", std::move(c));
    t.insert("wall_time_s", sum.points[i].wall_time_s);
    t.insert("rank", static_cast<int64_t>(sum.points[i].rank));
    t.insert("reused", sum.points[i].reused);
    run_time_sum += sum.points[i].wall_time_s;
    if (!have[i]) {
      t.insert("error", sum.points[i].error);
      sum.termination = StudySummary::Termination::kSomePointsFailed;
    } else {
      toml::table out;
      for (const auto& key : study.outputs)
        if (const toml::node* v = records[i].results.get(key)) out.insert(key, *v);
      if (study.outputs.empty())
        for (auto&& [key, v] : records[i].results)
          if (v.is_number() || v.is_boolean()) out.insert(key, v);
      if (study.derive) study.derive(records[i], out);
      t.insert("outputs", std::move(out));
      t.insert("warnings", [&] {
        toml::array w;
        for (const auto& s : records[i].warnings) w.push_back(s);
        return w;
      }());
      stored.emplace_back(p.label, files[i]);
    }
    points.push_back(std::move(t));
  }
  table.insert("points", std::move(points));
  sum.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  table.insert("wall_time_s", sum.wall_time_s);
  table.insert("point_run_time_sum_s", run_time_sum);
  const std::string json = io::to_json(table);
  io::write_text_atomically(sum.json_file, json);
  write_study_hdf5(sum.hdf5_file, stored, json);
  if (sum.termination == StudySummary::Termination::kSomePointsFailed)
    sum.message = "some points failed (their errors are in study.json)";
  // Plots of the points that ran (the script skips failed ones).
  if (opt.plots && !stored.empty()) {
    const std::string cmd = opt.python + " \"" + opt.plot_script.string() + "\" \"" +
                            sum.json_file.string() + "\" \"" + (opt.out_dir / "plots").string() +
                            "\"";
    if (std::system(cmd.c_str()) != 0) {
      if (sum.termination == StudySummary::Termination::kAllPointsRan)
        sum.termination = StudySummary::Termination::kPlotsFailed;
      sum.message += (sum.message.empty() ? "" : "; ") + std::string("the plot script failed: ") +
                     cmd + " (needs python3-matplotlib; the data are written)";
    }
  }
  return sum;
}

}  // namespace beltlab::studies
