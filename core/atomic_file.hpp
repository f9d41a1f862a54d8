#pragma once
// Writing a file so that readers and crashes only ever see the old file or the complete new
// one: the bytes go to a temporary file in the same folder (".NAME.tmp-PID"), are flushed to
// the device (fsync: a network file system may report a full disk only there) and renamed over
// the file. Every failure (a full disk, a quota, an I/O error) removes the temporary file and
// throws OutputError naming the file and the system's reason; the old file, if any, is left
// as it was.
#include <filesystem>
#include <string>

namespace beltlab {

void write_file_atomically(const std::filesystem::path& file, const std::string& bytes);
/// The temporary file write_file_atomically uses for `file` in this process.
std::filesystem::path atomic_temp_name(const std::filesystem::path& file);

}  // namespace beltlab
