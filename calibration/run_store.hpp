#pragma once
// The calibration's runs file: every DEM run of a calibration (HDF5, docs/calibration.md
// "Restart"), rewritten atomically after each run, so that a killed calibration restarts without
// redoing them. A runs file handed back to `beltlab calibrate` is untrusted input: it is read in
// a forked child (io::run_isolated, as a slice's belt file), checked dataset by dataset, and
// sent back as an image beltlab wrote.
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace beltlab::calibration {

struct StoredRun {
  std::string target, key, phase;
  unsigned long long seed = 0;
  int round = 0;
  std::vector<double> params;  // physical, every parameter
  double value = 0, std_error = 0, wall_time_s = 0;
  /// The run's place in the calibration's sequence of runs (reused ones included), which does
  /// not depend on when it finished: the store keeps its runs in this order.
  long long sequence = 0;
};

/// What a runs file holds.
struct RunsFileContent {
  std::vector<std::string> parameter_names;
  std::vector<StoredRun> runs;
};

/// The bytes of a runs file holding `content` (the layout of docs/calibration.md "Restart").
std::string runs_file_image(const RunsFileContent& content);

/// Reads the bytes of a runs file in this process, checking that every dataset holds one entry
/// per run (params: runs x parameters) and that the parameters are finite; `what` names it in
/// the InputError. For bytes beltlab wrote (the isolated reader's answer) and the fuzz target.
RunsFileContent read_runs_file_image(const std::string& image, const std::string& what);

/// The HDF5 file of all DEM runs of a calibration, rewritten atomically after every run. Runs
/// are kept in sequence order, so that a batch whose runs finish in any order (MPI) leaves the
/// same file as runs made one after the other.
class RunStore {
 public:
  /// Opens (or creates on first add) `file`; fresh: ignore what it holds. An unreadable file or
  /// one over other parameters is an InputError naming it.
  RunStore(std::filesystem::path file, std::vector<std::string> parameter_names, bool fresh);
  const StoredRun* find(const std::string& key) const;
  void add(const StoredRun& run);
  const std::vector<StoredRun>& runs() const { return runs_; }
  const std::filesystem::path& file() const { return file_; }

 private:
  void write() const;
  std::filesystem::path file_;
  std::vector<std::string> names_;
  std::vector<StoredRun> runs_;
  std::map<std::string, size_t> index_;
};

}  // namespace beltlab::calibration
