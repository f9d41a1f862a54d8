#pragma once
// Output files of a run: HDF5 results, JSON summary. Both are written atomically (a temporary
// file in the same folder, then rename), and neither replaces an existing file unless asked to.
#include <toml++/toml.h>
#include <filesystem>
#include <string>

#include "run_record.hpp"

namespace beltlab::io {

struct RunMeta {
  std::string command_line;
  std::string created_utc;  // ISO 8601
};

/// Throws OutputError if `file` exists and overwrite is false, or if its folder cannot be written.
void check_output_path(const std::filesystem::path& file, bool overwrite, const std::string& what);
/// Throws OutputError unless files can be written into the output folder `dir`: the folder if
/// it exists, else the folder above it in which it will be created.
void check_output_folder(const std::filesystem::path& dir, const std::string& what);

/// Writes `record` as HDF5 (layout in docs/results_format.md), atomically as
/// write_text_atomically.
void write_hdf5(const RunRecord& record, const RunMeta& meta, const std::filesystem::path& file);
/// The same HDF5 file as bytes, built in memory (no file is written): how a run record travels
/// between MPI ranks (batch/); read_hdf5_image (run_reader.hpp) reads it back.
std::string hdf5_image(const RunRecord& record, const RunMeta& meta);

/// The JSON summary's content: scene, run statistics, results at top level, inputs, units.
toml::table summary_table(const RunRecord& record, const RunMeta& meta);
std::string to_json(const toml::table& table);
/// Writes text to a file atomically (core/atomic_file.hpp: a failed write leaves the old file
/// and no temporary one, and throws OutputError with the reason).
void write_text_atomically(const std::filesystem::path& file, const std::string& text);

std::string utc_now_iso8601();

}  // namespace beltlab::io
