#include "lida/events.hpp"

#include <fcntl.h>
#include <limits.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <ostream>

#include "lida/error.hpp"

namespace lida {

namespace {

// The file a path names once its symlinks are followed (a dangling link names the file it
// would create); the path itself when it is no symlink. Empty for a link through /proc (as
// /dev/stdout is): its target is an open file of the process, to be written where it is.
std::string link_target(const std::string& path) {
  std::string p = path;
  for (int hops = 0; hops < 40; ++hops) {
    struct stat st {};
    if (::lstat(p.c_str(), &st) != 0 || !S_ISLNK(st.st_mode)) return p;
    if (p.rfind("/proc/", 0) == 0) return {};
    char buf[PATH_MAX];
    const ssize_t n = ::readlink(p.c_str(), buf, sizeof buf - 1);
    if (n <= 0) return p;
    const std::string to(buf, static_cast<std::size_t>(n));
    const std::size_t slash = p.rfind('/');
    p = (to.front() == '/' || slash == std::string::npos) ? to : p.substr(0, slash + 1) + to;
  }
  throw RuntimeError("cannot open trace file '" + path + "': too many levels of symbolic links");
}

}  // namespace

// A regular file (or none yet) is written as "<file>.part" and renamed into place when
// closed, so a run that is interrupted never leaves a truncated file under the requested name;
// a symlink is followed, so that the link stays a link and its target gets the trace. Anything
// else that exists (a device, a FIFO, /dev/stdout, even when it is a regular file) is opened and
// written as it is: renaming onto it would replace it with a regular file.
TraceWriter::TraceWriter(const std::string& path) : path_(path) {
  auto fail = [&](const std::string& why) { return RuntimeError("cannot open trace file '" + path + "': " + why); };
  const std::string target = link_target(path);
  struct stat st {};
  const bool exists = ::stat(path.c_str(), &st) == 0;
  if (exists && S_ISDIR(st.st_mode)) throw fail("it is a directory");
  if (exists && (!S_ISREG(st.st_mode) || target.empty())) {
    const int fd = ::open(path.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
    if (fd < 0 || (file_ = ::fdopen(fd, "wb")) == nullptr) {
      const std::string why = std::strerror(errno);
      if (fd >= 0) ::close(fd);
      throw fail(why);
    }
    return;
  }
  target_ = target;
  file_ = std::fopen((target_ + ".part").c_str(), "wb");
  if (file_ == nullptr) throw fail(std::strerror(errno));
}

TraceWriter::TraceWriter(std::ostream& out) : path_("-"), stream_(&out) {}

TraceWriter::~TraceWriter() {
  try {
    close();
  } catch (const RuntimeError&) {
  }
}

void TraceWriter::on_event(const Event& e) {
  Json j;
  j["tick"] = e.tick;
  j["cycle"] = e.cycle;
  j["module"] = e.module;
  j["event"] = e.kind;
  j["data"] = e.data.is_null() ? Json::object() : e.data;
  buffer_ = j.dump();
  buffer_ += '\n';
  if (stream_ != nullptr)
    stream_->write(buffer_.data(), static_cast<std::streamsize>(buffer_.size()));
  else if (file_ != nullptr)
    std::fwrite(buffer_.data(), 1, buffer_.size(), file_);
}

void TraceWriter::close() {
  if (stream_ != nullptr) {
    stream_->flush();
    const bool ok = static_cast<bool>(*stream_);
    stream_ = nullptr;
    if (!ok) throw RuntimeError("cannot write the trace to standard output");
    return;
  }
  if (file_ == nullptr) return;
  const bool ok = std::fflush(file_) == 0;
  const bool closed = std::fclose(file_) == 0;
  file_ = nullptr;
  if (target_.empty()) {
    if (!ok || !closed) throw RuntimeError("cannot write trace file '" + path_ + "'");
    return;
  }
  const std::string part = target_ + ".part";
  if (!ok || !closed || std::rename(part.c_str(), target_.c_str()) != 0) {
    std::remove(part.c_str());
    throw RuntimeError("cannot write trace file '" + path_ + "'");
  }
}

}  // namespace lida
