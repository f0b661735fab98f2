#include "lida/experiment/output_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "lida/error.hpp"

namespace lida {
namespace fs = std::filesystem;

namespace {

ConfigError dir_error(const std::string& dir, const std::string& message) {
  return ConfigError(std::vector<Diagnostic>{Diagnostic{"--out " + dir, 0, 0, "", message}});
}

bool ends_with(const std::string& s, const std::string& end) {
  return s.size() >= end.size() && s.compare(s.size() - end.size(), end.size(), end) == 0;
}

// The pid in a lock file; "" when it cannot be read (yet: the holder writes it once it
// holds the lock).
std::string holder_pid(int fd) {
  for (int attempt = 0; attempt < 50; ++attempt) {
    char buf[32] = {};
    const ssize_t n = ::pread(fd, buf, sizeof buf - 1, 0);
    std::string pid = n > 0 ? std::string(buf, static_cast<std::size_t>(n)) : std::string();
    while (!pid.empty() && (pid.back() == '\n' || pid.back() == ' ')) pid.pop_back();
    if (!pid.empty() && pid.find_first_not_of("0123456789") == std::string::npos) return pid;
    ::usleep(10000);
  }
  return {};
}

}  // namespace

OutputLock::OutputLock(const std::string& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir, ec))
    throw RuntimeError("cannot create the output directory " + dir + (ec ? ": " + ec.message() : ": it is not a directory"));
  path_ = (fs::path(dir) / kOutputLockName).string();
  // The lock file may be removed by the run that held it between our open() and flock(): the
  // lock then holds a file no other run sees, so take it again until the path names the file
  // locked.
  for (;;) {
    const int fd = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0) throw RuntimeError("cannot lock the output directory " + dir + ": " + std::strerror(errno));
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      const int e = errno;
      if (e == EWOULDBLOCK) {
        const std::string pid = holder_pid(fd);
        ::close(fd);
        throw dir_error(dir, "another lida run" + (pid.empty() ? std::string() : " (pid " + pid + ")") +
                                 " is writing into this directory; wait for it to end or choose another directory");
      }
      ::close(fd);
      throw RuntimeError("cannot lock the output directory " + dir + ": " + std::strerror(e));
    }
    struct stat held {}, named {};
    if (::fstat(fd, &held) == 0 && ::stat(path_.c_str(), &named) == 0 && held.st_dev == named.st_dev &&
        held.st_ino == named.st_ino) {
      fd_ = fd;
      break;
    }
    ::close(fd);
  }
  const std::string pid = std::to_string(::getpid()) + "\n";
  if (::ftruncate(fd_, 0) != 0 || ::pwrite(fd_, pid.data(), pid.size(), 0) != static_cast<ssize_t>(pid.size())) {
    const std::string why = std::strerror(errno);
    ::unlink(path_.c_str());
    ::close(fd_);
    throw RuntimeError("cannot write the lock file " + path_ + ": " + why);
  }
}

OutputLock::~OutputLock() {
  // Removed while still held, so that no other run locks the file on its way out.
  ::unlink(path_.c_str());
  ::close(fd_);
}

bool is_temporary_output(const std::string& name) {
  if (ends_with(name, ".part")) return true;
  const std::size_t at = name.rfind(".part.");
  return at != std::string::npos && at + 6 < name.size() &&
         name.find_first_not_of("0123456789", at + 6) == std::string::npos;
}

}  // namespace lida
