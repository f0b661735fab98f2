#include "lida/experiment/output_dir.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "lida/error.hpp"
#include "lida/experiment/output_lock.hpp"
#include "lida/format.hpp"

namespace lida {
namespace fs = std::filesystem;

namespace {

void write_all(int fd, const std::string& text, const std::string& where) {
  std::size_t off = 0;
  while (off < text.size()) {
    const ssize_t n = ::write(fd, text.data() + off, text.size() - off);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw RuntimeError("cannot write " + where + ": " + std::strerror(errno));
    }
    off += static_cast<std::size_t>(n);
  }
}

std::string csv_field(const Json& v) {
  if (v.is_null()) return {};
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  if (v.is_number_integer()) return v.is_number_unsigned() ? std::to_string(v.get<std::uint64_t>()) : std::to_string(v.get<std::int64_t>());
  if (v.is_number_float()) return format_number(v.get<double>());
  const std::string s = v.is_string() ? v.get<std::string>() : v.dump();
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) {
    if (c == '"') q += '"';
    q += c;
  }
  return q + "\"";
}

}  // namespace

std::string csv_text(const std::string& name, const std::vector<std::string>& columns, const std::vector<Json>& rows) {
  std::string text;
  for (std::size_t i = 0; i < columns.size(); ++i) text += (i ? "," : "") + csv_field(Json(columns[i]));
  text += "\n";
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const Json& row = rows[r];
    for (std::size_t i = 0; i < columns.size(); ++i) {
      if (!row.is_object() || !row.contains(columns[i]))
        throw RuntimeError(name + ": row " + std::to_string(r + 1) + " has no column '" + columns[i] + "'");
      if (i) text += ",";
      text += csv_field(row[columns[i]]);
    }
    text += "\n";
  }
  return text;
}

FileOutputDir::FileOutputDir(std::string dir) : dir_(std::move(dir)) {
  std::error_code ec;
  fs::create_directories(dir_, ec);
  if (ec || !fs::is_directory(dir_, ec))
    throw RuntimeError("cannot create the output directory " + dir_ + (ec ? ": " + ec.message() : ": it is not a directory"));
}

std::string FileOutputDir::path(const std::string& name) const { return (fs::path(dir_) / name).string(); }

void FileOutputDir::write_text(const std::string& name, const std::string& text) {
  if (name.empty() || name.find('/') != std::string::npos || name == "." || name == "..")
    throw RuntimeError("output file name '" + name + "' must be a plain file name");
  const std::string final_path = path(name);
  // Named for this process, so that two runs never write one temporary file.
  const std::string part = final_path + ".part." + std::to_string(::getpid());
  const int fd = ::open(part.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw RuntimeError("cannot write " + part + ": " + std::strerror(errno));
  try {
    write_all(fd, text, part);
    if (::fsync(fd) != 0) throw RuntimeError("cannot write " + part + ": " + std::strerror(errno));
  } catch (...) {
    ::close(fd);
    ::unlink(part.c_str());
    throw;
  }
  if (::close(fd) != 0) {
    const std::string msg = std::strerror(errno);
    ::unlink(part.c_str());
    throw RuntimeError("cannot write " + part + ": " + msg);
  }
  if (std::rename(part.c_str(), final_path.c_str()) != 0) {
    const std::string msg = std::strerror(errno);
    ::unlink(part.c_str());
    throw RuntimeError("cannot rename " + part + " to " + final_path + ": " + msg);
  }
  if (std::find(written_.begin(), written_.end(), name) == written_.end()) written_.push_back(name);
}

void FileOutputDir::write_csv(const std::string& name, const std::vector<std::string>& columns,
                              const std::vector<Json>& rows) {
  write_text(name, csv_text(name, columns, rows));
}

void FileOutputDir::write_json(const std::string& name, const Json& value) { write_text(name, value.dump(2) + "\n"); }

std::vector<std::string> list_output_files(const std::string& dir) {
  std::vector<std::string> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (!e.is_regular_file()) continue;
    const std::string name = e.path().filename().string();
    if (is_temporary_output(name) || name == kOutputLockName) continue;
    out.push_back(name);
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace lida
