#pragma once
// What the [mpi] tests share: running a shell command, reading a file, the mpirun launcher line,
// a beltlab command run in a folder, whether MPI tests can run here at all, and
// scripts/compare_results.py on two outputs (it says exactly what it compares and what it skips;
// docs/cluster.md).
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace beltlab::test {

/// Exit status of a shell command (-1 when it did not exit normally).
inline int sh(const std::string& command) {
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

inline std::string read_text(const std::filesystem::path& file) {
  std::ifstream is(file);
  std::stringstream ss;
  ss << is.rdbuf();
  return ss.str();
}

/// Two ranks on however many cores; root (CI containers) must be allowed explicitly. Ranks are
/// not bound to cores (a shared machine), and shared-memory messages avoid the single-copy
/// mechanism, which containers without ptrace rights refuse. Ends with a space.
inline std::string mpirun() {
  std::string s = "mpirun -np 2 --oversubscribe --bind-to none";
  if (getuid() == 0) s += " --allow-run-as-root";
  return s + " --mca btl_vader_single_copy_mechanism none ";
}

/// `beltlab ARGS` run in `dir` (relative output names, so that a serial and an MPI run record
/// the same files and command line), started by `launcher` ("" or mpirun()); its output goes to
/// dir/log.
inline std::string beltlab_in(const std::filesystem::path& dir, const std::string& launcher,
                              const std::string& args) {
  return "cd " + dir.string() + " && " + launcher + BELTLAB_BINARY + " " + args + " > log 2>&1";
}

/// Why the [mpi] tests cannot run here (beltlab built without MPI, no mpirun), or "" when they
/// can. A test that gets a reason WARNs it and returns (skipped, not failed).
inline std::string mpi_unavailable() {
#ifndef BELTLAB_HAVE_MPI
  return "beltlab built without MPI";
#else
  if (sh("command -v mpirun > /dev/null") != 0) return "mpirun not installed";
  return "";
#endif
}

/// scripts/compare_results.py A B (files or folders); its report goes to `log`.
inline bool same_results(const std::filesystem::path& a, const std::filesystem::path& b,
                         const std::filesystem::path& log) {
  const std::string compare =
      "/usr/bin/python3 " + std::string(BELTLAB_SOURCE_DIR) + "/scripts/compare_results.py ";
  return sh(compare + a.string() + " " + b.string() + " > " + log.string() + " 2>&1") == 0;
}

}  // namespace beltlab::test
