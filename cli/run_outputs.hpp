#pragma once
// The output files of `beltlab run`: checked and locked before the run starts (no existing file
// replaced without --overwrite, the folders writable, one writer per file: io::OutputLock),
// written after it. A file that cannot be written (a full disk) does not keep the others from
// being written: the message says which were written and which not, and where the run can be
// written again from (its restart file).
#include <string>
#include <vector>

#include "fullmodel/io/output_files.hpp"
#include "fullmodel/io/output_lock.hpp"
#include "fullmodel/io/run_record.hpp"

namespace beltlab::cli {

struct RunOutputPaths {
  std::string out, json, checkpoint, vtk_dir;  // empty: not written
  bool overwrite = false;
};

class RunOutputs {
 public:
  /// Checks and locks every output; OutputError (exit 3) naming the first that fails.
  explicit RunOutputs(RunOutputPaths paths);
  /// Writes the JSON summary, then the HDF5 file, each on its own. Returns 0, or 3 after saying
  /// on standard error which files were written, which not and why.
  int write(const io::RunRecord& record, const io::RunMeta& meta) const;

 private:
  RunOutputPaths paths_;
  std::vector<io::OutputLock> locks_;
};

}  // namespace beltlab::cli
