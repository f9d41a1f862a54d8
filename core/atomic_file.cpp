#include "atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "error.hpp"

namespace beltlab {

namespace fs = std::filesystem;

fs::path atomic_temp_name(const fs::path& file) {
  return file.parent_path() /
         ("." + file.filename().string() + ".tmp-" + std::to_string(static_cast<long>(getpid())));
}

void write_file_atomically(const fs::path& file, const std::string& bytes) {
  const fs::path tmp = atomic_temp_name(file);
  const auto failed = [&](const std::string& step, int err) {
    ::unlink(tmp.c_str());
    throw OutputError(
        "writing '" + file.string() + "' failed (" + step + ": " + std::strerror(err) +
        "); nothing of it is written (an earlier file of that name is left as it was) and no "
        "temporary file remains");
  };
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd < 0) {
    const int err = errno;
    throw OutputError("writing '" + file.string() + "' failed (cannot create '" + tmp.string() +
                      "': " + std::strerror(err) + ")");
  }
  for (size_t done = 0; done < bytes.size();) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int err = n < 0 ? errno : EIO;
      ::close(fd);
      failed("write", err);
    }
    done += static_cast<size_t>(n);
  }
  if (::fsync(fd) != 0) {
    const int err = errno;
    ::close(fd);
    failed("fsync", err);
  }
  if (::close(fd) != 0) failed("close", errno);
  if (std::rename(tmp.c_str(), file.c_str()) != 0) failed("rename", errno);
}

}  // namespace beltlab
