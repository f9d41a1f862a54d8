#pragma once
// What the tests that run the beltlab binary share: running it with its output captured or in
// the background (to signal it), the shipped scene files, scratch folders.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace beltlab_test {

inline std::string text_of(const std::filesystem::path& file) {
  std::ifstream is(file, std::ios::binary);
  std::stringstream ss;
  ss << is.rdbuf();
  return ss.str();
}

struct CliResult {
  int code;
  std::string output;  // standard output and error
};

/// Runs `PREFIX beltlab ARGS` and waits for it; prefix: a command that runs beltlab (e.g.
/// setpriv as another user), or empty. The output goes through a log file named after this
/// process, so that tests running in parallel under ctest never share one; it is written by this
/// process's shell and removed after.
inline CliResult run_beltlab_as(const std::string& prefix, const std::string& args) {
  const auto log = std::filesystem::temp_directory_path() /
                   ("beltlab_cli_test_" + std::to_string(::getpid()) + ".log");
  const std::string cmd =
      prefix + " " + std::string(BELTLAB_BINARY) + " " + args + " > " + log.string() + " 2>&1";
  const int status = std::system(cmd.c_str());
  CliResult r{WEXITSTATUS(status), text_of(log)};
  std::filesystem::remove(log);
  return r;
}

/// Runs `beltlab ARGS` and waits for it (run_beltlab_as without a prefix).
inline CliResult run_beltlab(const std::string& args) {
  return run_beltlab_as("", args);
}

/// Starts `beltlab ARGS` without a shell (ARGS split at spaces, no quoting needed for values like
/// [0.04]), its output into `log` (standard output and error), and returns its process id; -1
/// if it could not be started.
inline pid_t start_beltlab(const std::string& args, const std::filesystem::path& log) {
  std::vector<std::string> words{BELTLAB_BINARY};
  std::istringstream ws(args);
  for (std::string w; ws >> w;) words.push_back(w);
  std::vector<char*> argv;
  for (auto& w : words) argv.push_back(w.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t io;
  posix_spawn_file_actions_init(&io);
  posix_spawn_file_actions_addopen(&io, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&io, 1, 2);
  pid_t pid = -1;
  if (posix_spawn(&pid, BELTLAB_BINARY, &io, nullptr, argv.data(), environ) != 0) pid = -1;
  posix_spawn_file_actions_destroy(&io);
  return pid;
}

/// Waits for a process started by start_beltlab: its exit code, or 128 + the signal that ended
/// it (as a shell reports it).
inline int wait_exit_code(pid_t pid) {
  int status = 0;
  if (waitpid(pid, &status, 0) != pid) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

/// Waits up to `timeout_s` for `done()`; true if it became true.
template <class Done>
bool wait_for(const Done& done, double timeout_s = 120) {
  const auto t0 = std::chrono::steady_clock::now();
  while (!done()) {
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > timeout_s)
      return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return true;
}

/// data/scenes/ of the source tree, with the trailing slash.
inline const std::string scenes = std::string(BELTLAB_SOURCE_DIR) + "/data/scenes/";

/// Writes a study file (docs/studies.md) of `points` small packings (300 beads settling
/// `settle_time_s`, about that long each on one thread), swept over the bead friction.
inline void write_small_packing_study(const std::filesystem::path& file, const std::string& name,
                                      double settle_time_s, int points) {
  std::ofstream f(file);
  f << "name = \"" << name << "\"\nscene = \"packing\"\noutputs = [\"packing_fraction\"]\n"
    << "[fixed]\n\"packing.box_size\" = [0.04, 0.04, 0.1]\n\"packing.fill_top\" = 0.08\n"
    << "\"packing.particles\" = 300\n\"packing.settle_time\" = " << settle_time_s << "\n"
    << "\"packing.measure_time\" = 0.0\n[[sweep]]\nkey = \"pairs.0.friction\"\nname = \"mu\"\n"
    << "values = [";
  for (int i = 0; i < points; ++i) f << (i ? ", " : "") << 0.2 + 0.1 * i;
  f << "]\n";
}

/// Starts `beltlab ARGS` (output into `log`), waits until `ready()`, sends `signal` and returns
/// the exit code (128 + signal if the signal ended it; -1 if `ready()` never came).
template <class Ready>
int signal_when(const std::string& args, const std::filesystem::path& log, const Ready& ready,
                int signal) {
  const pid_t pid = start_beltlab(args, log);
  if (pid <= 0) return -1;
  const bool came = wait_for(ready);
  ::kill(pid, signal);
  const int code = wait_exit_code(pid);
  return came ? code : -1;
}

/// An empty folder of this name in the temporary directory.
inline std::filesystem::path fresh_dir(const std::string& name) {
  const auto d = std::filesystem::temp_directory_path() / name;
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

/// An empty folder of this name (made unique by the process id) in the temporary directory,
/// removed with everything in it when the object goes out of scope: a test leaves no file.
struct ScratchDir {
  std::filesystem::path path;
  explicit ScratchDir(const std::string& name)
      : path(fresh_dir(name + "_" + std::to_string(::getpid()))) {}
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  std::filesystem::path operator/(const std::string& name) const { return path / name; }
  /// The names of the files in the folder (temporary files included), sorted.
  std::vector<std::string> files() const {
    std::vector<std::string> out;
    for (const auto& e : std::filesystem::directory_iterator(path))
      out.push_back(e.path().filename().string());
    std::sort(out.begin(), out.end());
    return out;
  }
};

}  // namespace beltlab_test
