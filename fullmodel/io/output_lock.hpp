#pragma once
// One writer per output. Two commands started on the same runs file, study folder or training
// file would interleave their writes (each rewrites the file from what it holds); an advisory
// lock (flock(2)) on a lock file beside the output makes the second refuse to start:
//
//   io::OutputLock lock(runs_file, "--runs");   // OutputError if another process holds it
//
// The lock file is ".NAME.lock" in the output's folder; it holds the holder's process id and
// command line (for the message) and is removed when the lock is released. The lock is
// advisory: it keeps beltlab commands apart, not other programs. On file systems without
// flock support the lock cannot be taken, which is an OutputError too (naming the reason).
#include <filesystem>
#include <string>

namespace beltlab::io {

class OutputLock {
 public:
  /// Locks `output` (a file or a folder, which need not exist yet; its parent folder must);
  /// `what` names it in messages ("--out", "study folder"). Throws OutputError naming the
  /// output, the lock file and the holder's process id and command if another process holds it.
  OutputLock(const std::filesystem::path& output, const std::string& what);
  ~OutputLock();
  OutputLock(const OutputLock&) = delete;
  OutputLock& operator=(const OutputLock&) = delete;
  OutputLock(OutputLock&& other) noexcept;
  OutputLock& operator=(OutputLock&&) = delete;

  /// The lock file.
  const std::filesystem::path& file() const { return file_; }
  /// The lock file of `output` (".NAME.lock" beside it).
  static std::filesystem::path lock_file_of(const std::filesystem::path& output);

 private:
  std::filesystem::path file_;
  int fd_ = -1;
};

}  // namespace beltlab::io
