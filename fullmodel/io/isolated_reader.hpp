#pragma once
// Reading an untrusted file in a child process. libhdf5 1.10.8 (Debian's) does not survive every
// damaged file: the fuzzers found it looping forever, asking for 240 TB, and reading freed memory
// (heap-use-after-free in H5O__attr_open_by_name) on inputs in bench/fuzz_findings/. beltlab's
// own checks cannot reach inside the library, so the files a user hands over (a slice's
// belt_file, a study's point files, fit-repose inputs, a calibration's runs file) are parsed by a
// forked child that sends back what it read as bytes; a crash, a hang past the time limit or any
// error in the child becomes an InputError naming the file in the parent, which never runs the
// library on the damaged bytes itself.
#include <functional>
#include <string>

namespace beltlab::io {

/// Time a child may take to read one file before it is killed, s. A beltlab results file of a
/// full trough run (27 k particles, every series) reads in under 2 s.
inline constexpr double kIsolatedReadTimeLimit_s = 120.0;

/// Runs `work` in a forked child and returns the bytes it returns. An InputError (or another
/// exception) thrown in the child is rethrown here as an InputError with its message; a child
/// killed by a signal, ending without an answer or running past `time_limit_s` (then it is
/// killed) gives an InputError that starts with `what`. `work` must not depend on threads
/// other than the caller's (the child has only the forking thread).
std::string run_isolated(const std::string& what, double time_limit_s,
                         const std::function<std::string()>& work);

}  // namespace beltlab::io
