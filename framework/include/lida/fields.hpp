#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "lida/error.hpp"
#include "lida/params.hpp"

namespace lida {

// Reads one map inside a structured (param_yaml) parameter with the same strictness as the
// agent file: wrong types, values out of range, missing and unknown keys become diagnostics
// pointing at the file position and key path. A field without a default is required.
//
//   for (std::size_t i = 0; i < nodes.size(); ++i) {
//     Fields f(params, nodes[i], "nodes[" + std::to_string(i) + "]", diag);
//     std::string label = f.string("label");
//     double base = f.number("base_level", 0.0, 0.0, 1.0);
//     std::vector<double> xyz = f.numbers("xyz", std::vector<double>{0, 0, 0}, -1.0, 1.0, 3);
//     f.finish();
//   }
class Fields {
 public:
  Fields(const Params& params, const YAML::Node& node, std::string path, Diagnostics& diag);
  bool ok() const { return ok_; }

  std::string string(const std::string& key, std::optional<std::string> def = std::nullopt);
  double number(const std::string& key, std::optional<double> def, double min, double max);
  std::int64_t integer(const std::string& key, std::optional<std::int64_t> def, std::int64_t min, std::int64_t max);
  bool boolean(const std::string& key, std::optional<bool> def);
  std::vector<std::string> strings(const std::string& key, std::optional<std::vector<std::string>> def = std::nullopt);
  // A list of numbers, each in [min, max]; `count` > 0 requires exactly that many. Each bad
  // element is reported at its own position and path (`servo.kp[2]`); on any error the
  // default comes back whole.
  std::vector<double> numbers(const std::string& key, std::optional<std::vector<double>> def, double min, double max,
                              std::size_t count = 0);
  // A sub-node for the caller to read (undefined when absent).
  YAML::Node node(const std::string& key);
  bool has(const std::string& key) const;
  // Reports keys that no accessor asked for (with "did you mean …?").
  void finish();

  std::string child(const std::string& key) const { return path_ + "." + key; }
  void error(const YAML::Node& at, const std::string& path, const std::string& message);

 private:
  YAML::Node get(const std::string& key, bool required);
  const Params& params_;
  YAML::Node node_;
  std::string path_;
  Diagnostics& diag_;
  bool ok_ = true;
  std::vector<std::string> known_;
};

// Checks that a structured parameter is a list (or absent when allowed); reports otherwise.
bool expect_list(const Params& params, const std::string& name, Diagnostics& diag, bool allow_absent = true);

}  // namespace lida
