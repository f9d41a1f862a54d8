#pragma once
// Whole-number flags checked as the scene keys are (io::int_key): a value that is not a whole
// number, out of range or of the wrong sign is refused with the allowed range, before anything
// runs, and main() exits with 2 for it (as for a bad scene key). CLI11's own conversion would
// wrap "--seed -5" into 2^64 - 5 and "--seed 99999999999999999999" into 2^64 - 1.
#include <CLI/CLI.hpp>
#include <cstdint>
#include <limits>

namespace beltlab::cli {

/// Seeds are recorded as 64-bit signed integers (HDF5 attribute, JSON): 0 to 2^63 - 1.
constexpr long long kMaxSeed = std::numeric_limits<std::int64_t>::max();
/// The thread counts allowed by every command.
constexpr long long kMaxThreads = 1024;

/// Accepts a decimal whole number from lo to hi; the message otherwise reads
/// "FLAG: '-5' is not allowed: a whole number from 0 to 9223372036854775807".
CLI::Validator whole_number(long long lo, long long hi);

}  // namespace beltlab::cli
