#include "lida/experiment/unit_store.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>

#include "lida/error.hpp"

namespace lida {
namespace fs = std::filesystem;

namespace {

constexpr int kFormat = 1; // the layout of a record; another is refused
constexpr const char *kOutputs = "outputs.txt";

std::string read_whole_file(const std::string &file) {
  std::ifstream in(file, std::ios::binary);
  if (!in)
    throw RuntimeError("cannot read " + file);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::vector<std::string> split_lines(const std::string &text) {
  std::vector<std::string> lines;
  std::size_t start = 0;
  while (start < text.size()) {
    const std::size_t end = text.find('\n', start);
    lines.push_back(text.substr(
        start, end == std::string::npos ? std::string::npos : end - start));
    if (end == std::string::npos)
      break;
    start = end + 1;
  }
  return lines;
}

} // namespace

void check_same_config(const std::string &out_dir, const std::string &name,
                       const std::string &text) {
  const std::string file = (fs::path(out_dir) / name).string();
  std::error_code ec;
  if (!fs::is_regular_file(file, ec))
    throw ConfigError(std::vector<Diagnostic>{
        Diagnostic{out_dir, 0, 0, "",
                   "--resume: nothing to resume: there is no " + name +
                       " (run without --resume to start)"}});
  const std::string old_text = read_whole_file(file);
  if (old_text == text)
    return;
  const std::vector<std::string> was = split_lines(old_text),
                                 now = split_lines(text);
  std::size_t i = 0;
  while (i < was.size() && i < now.size() && was[i] == now[i])
    ++i;
  auto shown = [](const std::vector<std::string> &lines, std::size_t k) {
    return k < lines.size() ? "'" + lines[k] + "'"
                            : std::string("the end of the file");
  };
  throw ConfigError(std::vector<Diagnostic>{Diagnostic{
      file, static_cast<int>(i + 1), 0, "",
      "--resume: the run in " + out_dir + " has another configuration: line " +
          std::to_string(i + 1) + " is " + shown(was, i) + " there and " +
          shown(now, i) +
          " for this run; resume with the files and options it was started "
          "with, or choose another --out"}});
}

std::string unit_record_bytes(const UnitRecord &r) {
  Json tables = Json::object();
  for (const auto &[name, rows] : r.tables)
    tables[name] = rows;
  const Json j{{"format", kFormat}, {"condition", r.condition},
               {"unit", r.unit},    {"trials", r.trials},
               {"fault", r.fault},  {"tables", std::move(tables)}};
  const std::vector<std::uint8_t> b = Json::to_cbor(j);
  return std::string(b.begin(), b.end());
}

UnitRecord unit_record_from_bytes(const std::string &bytes,
                                  const std::string &where) {
  const Json j = Json::from_cbor(bytes, true, false);
  if (j.is_discarded())
    throw RuntimeError(where + ": not a unit record (unreadable CBOR)");
  if (!j.is_object())
    throw RuntimeError(where + ": not a unit record (not a CBOR map)");
  try {
    if (j.at("format").get<int>() != kFormat)
      throw RuntimeError(where + ": a unit record of format " +
                         j.at("format").dump() + ", this lida reads format " +
                         std::to_string(kFormat));
    UnitRecord r;
    r.condition = j.at("condition").get<std::size_t>();
    r.unit = j.at("unit").get<std::size_t>();
    r.trials = j.at("trials").get<std::size_t>();
    r.fault = j.at("fault").get<std::string>();
    for (const auto &[name, rows] : j.at("tables").items()) {
      if (!rows.is_array())
        throw RuntimeError(where + ": table '" + name +
                           "' is not a list of rows");
      r.tables[name] = rows.get<std::vector<Json>>();
    }
    return r;
  } catch (const Json::exception &e) {
    throw RuntimeError(where + ": not a unit record (" + e.what() + ")");
  }
}

UnitStore::UnitStore(const std::string &out_dir)
    : path_((fs::path(out_dir) / kFolder).string()) {}

bool UnitStore::exists() const {
  std::error_code ec;
  return fs::is_directory(path_, ec);
}

void UnitStore::create() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!dir_)
    dir_.emplace(path_);
}

std::string UnitStore::file_name(std::size_t condition, std::size_t unit) {
  return "c" + std::to_string(condition) + "-u" + std::to_string(unit) +
         ".cbor";
}

void UnitStore::save(const UnitRecord &record) {
  const std::string bytes = unit_record_bytes(record);
  std::lock_guard<std::mutex> lock(mutex_);
  if (!dir_)
    dir_.emplace(path_);
  dir_->write_text(file_name(record.condition, record.unit), bytes);
}

std::optional<UnitRecord> UnitStore::load(std::size_t condition,
                                          std::size_t unit) const {
  const std::string file =
      (fs::path(path_) / file_name(condition, unit)).string();
  std::error_code ec;
  if (!fs::is_regular_file(file, ec))
    return std::nullopt;
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  if (!in && !in.eof())
    throw RuntimeError("cannot read " + file);
  const std::string hint = " (remove it to run the unit again)";
  UnitRecord r;
  try {
    r = unit_record_from_bytes(text.str(), file);
  } catch (const RuntimeError &e) {
    throw RuntimeError(e.what() + hint);
  }
  if (r.condition != condition || r.unit != unit)
    throw RuntimeError(file + ": the record of condition " +
                       std::to_string(r.condition) + ", unit " +
                       std::to_string(r.unit) + hint);
  return r;
}

void UnitStore::save_outputs(const std::vector<std::string> &names) {
  std::string text;
  for (const auto &n : names)
    text += n + "\n";
  std::lock_guard<std::mutex> lock(mutex_);
  if (!dir_)
    dir_.emplace(path_);
  dir_->write_text(kOutputs, text);
}

std::vector<std::string> UnitStore::outputs() const {
  const std::string file = (fs::path(path_) / kOutputs).string();
  std::error_code ec;
  if (!fs::is_regular_file(file, ec))
    return {};
  std::vector<std::string> names;
  for (auto &n : split_lines(read_whole_file(file)))
    if (!n.empty())
      names.push_back(std::move(n));
  return names;
}

void UnitStore::remove() {
  std::lock_guard<std::mutex> lock(mutex_);
  std::error_code ec;
  fs::remove_all(path_, ec);
  if (ec)
    throw RuntimeError("cannot remove " + path_ + ": " + ec.message());
  dir_.reset();
}

} // namespace lida
