#pragma once

// Reading the framework's own YAML files (agent files here; experiment and sweep files in the
// experiment library) with diagnostics that point at the file, line and column of a node, or at
// the --set override that replaced it. Not a plugin API: the names may change.

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "lida/error.hpp"
#include "lida/params.hpp"

namespace lida::detail {

struct YamlSource {
  std::string file;
  Diagnostics& diag;
  /// Canonical key path → the name of the override that set it (and everything below), in
  /// the order they were applied (Override::text).
  std::vector<std::pair<std::string, std::string>> overridden;

  /// The name of the last override that set `path` or a key above it; nullptr if none did.
  const std::string* override_for(const std::string& path) const;
  /// The node's position in `file`, or the override's name (no line) if an override set `path`
  /// (or, for a node with no position, added `path` on its way to a key below it).
  SourceMark mark(const YAML::Node& n, const std::string& path) const;
  void error(const YAML::Node& n, const std::string& path, const std::string& msg) const;
  void error_at(const SourceMark& m, const std::string& msg) const;
};

/// Each reports "expected …, got <what the node is>" at the node and returns false on a mismatch.
bool read_string(const YamlSource& r, const YAML::Node& n, const std::string& path, std::string& out);
bool read_bool(const YamlSource& r, const YAML::Node& n, const std::string& path, bool& out);
/// An integer in [0, INT64_MAX].
bool read_seed(const YamlSource& r, const YAML::Node& n, const std::string& path, std::uint64_t& out);
/// Reports every key of `map` not in `known`, with a suggestion or the list of known keys.
void unknown_keys(const YamlSource& r, const YAML::Node& map, const std::string& base,
                  const std::vector<std::string>& known);

/// Reports the first byte of `text` that is not UTF-8 (line, column, byte offset); false if there is one.
bool check_utf8(const std::string& text, const std::string& file, Diagnostics& diag);
/// Reports what YAML::Load passes silently: a key repeated in a map (at the second, naming the
/// first), a second document, and a tag other than YAML's own (`!foo`). Throws YAML::ParserException.
void check_yaml_document(const std::string& text, const std::string& file, Diagnostics& diag);

}  // namespace lida::detail
