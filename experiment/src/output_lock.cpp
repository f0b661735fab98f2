#include "lida/experiment/output_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <cstdint>
#include <system_error>

#include "lida/error.hpp"
#include "lida/registry.hpp"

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

// "a, b/, c, …": the first names of a sorted list, directories marked with a slash.
std::string some_names(const std::vector<std::string>& names) {
  std::string s;
  for (std::size_t i = 0; i < names.size() && i < 3; ++i) s += (i ? ", " : "") + names[i];
  if (names.size() > 3) s += ", …";
  return s;
}

struct Entry {
  std::string name;  // a directory's with a trailing '/'
  fs::path path;
  bool regular = false;
  bool directory = false;
};

std::vector<Entry> entries_of(const fs::path& dir) {
  std::vector<Entry> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    Entry x;
    x.path = e.path();
    x.name = e.path().filename().string();
    if (x.name == kOutputLockName) continue;
    std::error_code kind_ec;  // an entry that vanished or cannot be read counts as neither
    x.regular = e.is_regular_file(kind_ec) && !e.is_symlink(kind_ec);
    x.directory = e.is_directory(kind_ec) && !e.is_symlink(kind_ec);
    if (x.directory) x.name += "/";
    out.push_back(std::move(x));
  }
  if (ec) throw RuntimeError("cannot read the output directory " + dir.string() + ": " + ec.message());
  std::sort(out.begin(), out.end(), [](const Entry& a, const Entry& b) { return a.name < b.name; });
  return out;
}

bool names_one_of(const std::string& name, const OutputKind& kind) {
  return name == kind.marker || std::find(kind.names.begin(), kind.names.end(), name) != kind.names.end();
}

// A file of `kind` by its exact name, or an unfinished temporary file of one.
bool is_ours(const Entry& e, const OutputKind& kind) {
  if (!e.regular) return false;
  if (names_one_of(e.name, kind)) return true;
  const std::string of = temporary_of(e.name);
  return !of.empty() && names_one_of(of, kind);
}

bool is_kind_dir(const Entry& e, const OutputKind& kind) {
  return e.directory && std::find(kind.dirs.begin(), kind.dirs.end(), e.name.substr(0, e.name.size() - 1)) != kind.dirs.end();
}

// A sweep's point directory: of its prefix, and itself a lida output directory.
bool is_point(const Entry& e, const OutputKind& kind) {
  return e.directory && kind.point_kind && !kind.point_prefix.empty() && e.name.rfind(kind.point_prefix, 0) == 0 &&
         fs::is_regular_file(e.path / kind.point_kind->marker);
}

// What --overwrite removes from `dir` (a lida output directory of `kind`), in order, into
// `doomed`: the files, then each point directory (its files, its marker, its lock file,
// itself), then the marker, so that a run killed on the way leaves directories still marked as
// lida's; into `ours` the names of lida's entries and into `foreign` those of the others, named
// relative to the top, in the order of their names.
void collect(const fs::path& dir, const std::string& prefix, const OutputKind& kind, std::vector<fs::path>& doomed,
             std::vector<std::string>& ours, std::vector<std::string>& foreign) {
  std::vector<fs::path> points, whole;
  bool marked = false;
  for (const Entry& e : entries_of(dir)) {
    if (e.regular && e.name == kind.marker) {
      marked = true;
      ours.push_back(prefix + e.name);
    } else if (is_ours(e, kind)) {
      doomed.push_back(e.path);
      ours.push_back(prefix + e.name);
    } else if (is_kind_dir(e, kind)) {
      whole.push_back(e.path);
      ours.push_back(prefix + e.name);
    } else if (is_point(e, kind)) {
      points.push_back(e.path);
      ours.push_back(prefix + e.name);
    } else {
      foreign.push_back(prefix + e.name);
    }
  }
  for (const fs::path& w : whole) doomed.push_back(w);
  for (const fs::path& p : points) {
    std::vector<std::string> inner;  // the point's own entries: `ours` names the point itself
    collect(p, prefix + p.filename().string() + "/", *kind.point_kind, doomed, inner, foreign);
    if (fs::is_regular_file(p / kOutputLockName)) doomed.push_back(p / kOutputLockName);
    doomed.push_back(p);
  }
  if (marked) doomed.push_back(dir / kind.marker);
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

OutputKind experiment_output_kind(const Registry& registry) {
  OutputKind k;
  k.marker = "effective_config.yaml";
  k.names = {"faults.json"};
  for (const RegisteredType* t : registry.of_kind(TypeKind::Protocol)) {
    if (!t->make_protocol) continue;
    for (const std::string& name : t->make_protocol()->output_files())
      if (name != k.marker && std::find(k.names.begin(), k.names.end(), name) == k.names.end()) k.names.push_back(name);
  }
  std::sort(k.names.begin(), k.names.end());
  k.dirs = {".units", "traces"};
  k.resumable = true;
  return k;
}

OutputKind sweep_output_kind(const Registry& registry) {
  OutputKind k;
  k.marker = "sweep.yaml";
  k.names = {"sweep.csv", "checks.csv", "sweep.png"};
  k.point_prefix = "point-";
  k.point_kind = std::make_shared<const OutputKind>(experiment_output_kind(registry));
  k.resumable = true;
  return k;
}

bool is_temporary_output(const std::string& name) {
  if (ends_with(name, ".part")) return true;
  const std::size_t at = name.rfind(".part.");
  return at != std::string::npos && at + 6 < name.size() &&
         name.find_first_not_of("0123456789", at + 6) == std::string::npos;
}

std::string temporary_of(const std::string& name) {
  // NAME.part.<pid>
  if (const std::size_t at = name.rfind(".part."); at != std::string::npos && at > 0 && at + 6 < name.size() &&
                                                   name.find_first_not_of("0123456789", at + 6) == std::string::npos)
    return name.substr(0, at);
  if (!ends_with(name, ".part") || name.size() <= 5) return {};
  const std::string base = name.substr(0, name.size() - 5);
  // .NAME.<pid>.part
  if (base.size() > 1 && base[0] == '.') {
    const std::size_t dot = base.rfind('.');
    if (dot > 1 && dot + 1 < base.size() && base.find_first_not_of("0123456789", dot + 1) == std::string::npos)
      return base.substr(1, dot - 1);
  }
  return base;  // NAME.part
}

void claim_output_dir(const std::string& dir, const OutputKind& kind, bool overwrite, bool resume) {
  std::error_code ec;
  if (!fs::exists(dir, ec)) return;
  const std::vector<Entry> entries = entries_of(dir);
  if (entries.empty() || resume) return;
  std::vector<fs::path> doomed;
  std::vector<std::string> ours, foreign;
  const bool marked = fs::is_regular_file(fs::path(dir) / kind.marker, ec);
  if (marked) {
    collect(dir, "", kind, doomed, ours, foreign);
  } else {
    for (const Entry& e : entries) foreign.push_back(e.name);  // no lida output directory: nothing in it is lida's
  }
  const std::string not_ours = "files that are not lida's: " + some_names(foreign);
  const std::string continue_it = kind.resumable ? " or --resume to continue that run" : std::string();
  if (!overwrite) {
    if (foreign.empty())
      throw dir_error(dir, "this output directory already holds files of another run (" + some_names(ours) +
                               "); pass --overwrite to replace them" + continue_it);
    if (ours.empty())
      throw dir_error(dir, "this output directory holds " + not_ours + "; move them away or choose another directory");
    throw dir_error(dir, "this output directory already holds files of another run (" + some_names(ours) + ") and " +
                             not_ours + (kind.resumable ? "; pass --resume to continue that run, or move them away and "
                                                          "pass --overwrite to replace it"
                                                        : "; move them away and pass --overwrite to replace that run"));
  }
  if (!marked)
    throw dir_error(dir, "--overwrite clears only a lida output directory, and this one holds no " + kind.marker +
                             "; it holds " + not_ours + "; empty it yourself or choose another directory");
  if (!foreign.empty())
    throw dir_error(dir, "--overwrite removes only lida's own files, and this directory also holds " + not_ours +
                             "; nothing was removed: move them away or choose another directory");
  for (const fs::path& p : doomed)
    if (fs::remove_all(p, ec) == static_cast<std::uintmax_t>(-1) || ec) throw RuntimeError("--overwrite: cannot remove " + p.string() + ": " + ec.message());
}

}  // namespace lida
