#pragma once
// Runs a study (study_definition.hpp): every point is a batch job (batch/, spread over MPI ranks
// under mpirun), each point's results are stored as they come in, and at the end one HDF5 file,
// a JSON table and PNG plots are written.
//
// Layout of the output folder:
//   points/<label>.h5  each point's results file (as `beltlab run --out`), written when the point
//                      finishes: a killed study keeps them, and a rerun into the same folder
//                      reuses every stored point whose inputs are identical (and refuses one
//                      whose inputs differ, unless overwrite);
//   study.h5           every point's results under /points/<label>/ (copied from points/),
//                      the same whichever rank ran a point;
//   study.json         the table: per point its label, coordinates, case, the study's outputs,
//                      its run time and rank (or its error), and the study's total wall time;
//   plots/*.png        scripts/plot_study.py on study.json.
#include <filesystem>
#include <string>
#include <vector>

#include "study_definition.hpp"

namespace beltlab::studies {

struct StudyOptions {
  std::filesystem::path out_dir;
  std::vector<io::Override> overrides;  // applied to every point after the study's own
  int threads = 0;                      // OpenMP threads per run (0: default)
  unsigned long long seed = 1;          // base seed; point i runs with batch::job_seed(seed, i)
  bool overwrite = false;               // replace study.json/.h5 and stored points
  bool quiet = false;
  bool plots = true;                        // run the plot script at the end
  std::filesystem::path plot_script;        // scripts/plot_study.py
  std::string python = "/usr/bin/python3";  // with matplotlib (Debian python3-matplotlib)
  std::string command_line;
  std::string variant = "full";  // named in the outputs: "full" or "quick"
  /// Run only these points (labels; empty: all). A point that reads another point's file needs
  /// that point in the list too, or stored in the folder.
  std::vector<std::string> only;

  bool IsValid(std::string* why) const;
};

struct PointReport {
  std::string label;
  double wall_time_s = 0;
  int rank = 0;
  bool reused = false;  // read back from points/<label>.h5
  std::string error;    // empty when the point ran
};

struct StudySummary {
  enum class Termination { kAllPointsRan, kSomePointsFailed, kPlotsFailed };
  Termination termination = Termination::kAllPointsRan;
  double wall_time_s = 0;
  std::vector<PointReport> points;
  std::filesystem::path hdf5_file, json_file;
  std::string message;  // what failed, when something did
};

/// Throws InputError (bad options, a point whose scene does not load, a stored point with other
/// inputs) before any run starts, OutputError for files it may not replace.
StudySummary run_study(const StudyDefinition& study, const StudyOptions& options);

}  // namespace beltlab::studies
