#pragma once
// Error types. Every error raised for bad input names the offending field and what is allowed;
// a run that goes unstable raises InstabilityError with a diagnosis.
#include <stdexcept>
#include <string>

namespace beltlab {

/// Bad user input: a scene file, a CLI flag, an HDF5 file. The message names the field.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A simulation that became unphysical (NaN, blow-up, lost particles); the message is a diagnosis.
class InstabilityError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A run stopped on request (SIGTERM, SIGINT: core/stop_request.hpp) at a safe point, before its
/// end. resumable: what it did so far is kept where a command continues it (a restart file for
/// `beltlab run --resume`, a calibration's runs file, a study's points: the same command again);
/// the message says which and how.
class RunStopped : public std::runtime_error {
 public:
  RunStopped(const std::string& what, bool resumable)
      : std::runtime_error(what), resumable_(resumable) {}
  bool resumable() const { return resumable_; }

 private:
  bool resumable_;
};

/// Refusal to overwrite existing results without --overwrite, unwritable output paths.
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace beltlab
