#include "output_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

#include "core/error.hpp"

namespace beltlab::io {

namespace fs = std::filesystem;

namespace {

// This process's command line (/proc/self/cmdline, arguments NUL-separated), for the holder's
// note in the lock file.
std::string own_command_line() {
  std::ifstream is("/proc/self/cmdline", std::ios::binary);
  std::string s((std::istreambuf_iterator<char>(is)), std::istreambuf_iterator<char>());
  while (!s.empty() && s.back() == '\0') s.pop_back();
  for (char& c : s)
    if (c == '\0' || c == '\n') c = ' ';
  return s;
}

std::string read_all(int fd) {
  std::string s;
  char buf[512];
  for (off_t at = 0;;) {
    const ssize_t n = ::pread(fd, buf, sizeof buf, at);
    if (n <= 0) break;
    s.append(buf, static_cast<size_t>(n));
    at += n;
    if (s.size() > 4096) break;
  }
  return s;
}

}  // namespace

fs::path OutputLock::lock_file_of(const fs::path& output) {
  fs::path p = fs::absolute(output).lexically_normal();
  if (p.filename().empty()) p = p.parent_path();  // "dir/" names the folder dir
  return p.parent_path() / ("." + p.filename().string() + ".lock");
}

OutputLock::OutputLock(const fs::path& output, const std::string& what)
    : file_(lock_file_of(output)) {
  const std::string named = what + " '" + output.string() + "'";
  for (;;) {
    const int fd = ::open(file_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
    if (fd < 0) {
      const int err = errno;
      throw OutputError(named + ": cannot create its lock file '" + file_.string() + "' (" +
                        std::strerror(err) + ")");
    }
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      const int err = errno;
      std::string holder = read_all(fd);
      ::close(fd);
      if (err != EWOULDBLOCK)
        throw OutputError(named + ": cannot lock '" + file_.string() + "' (" + std::strerror(err) +
                          ")");
      while (!holder.empty() && (holder.back() == '\n' || holder.back() == ' ')) holder.pop_back();
      throw OutputError(
          named + " is in use by another process (" +
          (holder.empty() ? std::string("its lock file '") + file_.string() + "'" : holder) +
          "); wait for it to end or choose another output (lock file '" + file_.string() + "')");
    }
    // A holder that released the lock between our open and our flock has removed the file we
    // opened, and a third process may have created and locked a new one: hold only the file
    // that is at the path.
    struct stat mine {
    }, there{};
    if (::fstat(fd, &mine) == 0 && ::stat(file_.c_str(), &there) == 0 &&
        mine.st_ino == there.st_ino && mine.st_dev == there.st_dev) {
      fd_ = fd;
      break;
    }
    ::close(fd);
  }
  std::ostringstream note;
  note << "pid " << static_cast<long>(::getpid()) << ": " << own_command_line() << "\n";
  const std::string s = note.str();
  if (::ftruncate(fd_, 0) == 0) {
    const ssize_t n = ::pwrite(fd_, s.data(), s.size(), 0);
    (void)n;  // the note is for messages only; the lock holds without it
  }
}

OutputLock::OutputLock(OutputLock&& other) noexcept
    : file_(std::move(other.file_)), fd_(other.fd_) {
  other.fd_ = -1;
}

OutputLock::~OutputLock() {
  if (fd_ < 0) return;
  // Removed while still held, so that a process waiting on this file finds it gone (above).
  ::unlink(file_.c_str());
  ::close(fd_);
}

}  // namespace beltlab::io
