#include "lida/yaml_source.hpp"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <climits>

#include "lida/messages.hpp"


namespace lida::detail {

namespace {

// `path` is `base` or lies under it.
bool under(const std::string& path, const std::string& base) {
  if (path == base) return true;
  return path.size() > base.size() && path.compare(0, base.size(), base) == 0 &&
         (base.empty() || path[base.size()] == '.' || path[base.size()] == '[');
}

}  // namespace

const std::string* YamlSource::override_for(const std::string& path) const {
  // The last override that reached the path set its value.
  for (auto it = overridden.rbegin(); it != overridden.rend(); ++it)
    if (under(path, it->first)) return &it->second;
  return nullptr;
}

SourceMark YamlSource::mark(const YAML::Node& n, const std::string& path) const {
  SourceMark m{file, 0, 0, path};
  const bool placed = n.IsDefined() && n.Mark().line >= 0;
  if (const std::string* o = override_for(path)) {
    m.file = *o;
  } else if (!placed && !path.empty()) {
    // A key an override added on its way down (`--set nosuch.key=1` adds `nosuch`).
    for (auto it = overridden.rbegin(); it != overridden.rend(); ++it)
      if (under(it->first, path)) {
        m.file = it->second;
        break;
      }
  }
  if (m.file == file && placed) {
    m.line = n.Mark().line + 1;
    m.column = n.Mark().column + 1;
  }
  return m;
}

void YamlSource::error(const YAML::Node& n, const std::string& path, const std::string& msg) const {
  error_at(mark(n, path), msg);
}

void YamlSource::error_at(const SourceMark& m, const std::string& msg) const {
  diag.add(Diagnostic{m.file, m.line, m.column, m.path, msg});
}

bool read_string(const YamlSource& r, const YAML::Node& n, const std::string& path, std::string& out) {
  if (!n.IsScalar()) {
    r.error(n, path, "expected a string, got " + describe_node(n));
    return false;
  }
  out = n.Scalar();
  return true;
}

bool read_bool(const YamlSource& r, const YAML::Node& n, const std::string& path, bool& out) {
  const std::string s = n.IsScalar() ? n.Scalar() : std::string();
  if (s == "true" || s == "True" || s == "TRUE" || s == "yes" || s == "on") return out = true, true;
  if (s == "false" || s == "False" || s == "FALSE" || s == "no" || s == "off") return out = false, true;
  r.error(n, path, "expected true or false, got " + describe_node(n));
  return false;
}

bool read_seed(const YamlSource& r, const YAML::Node& n, const std::string& path, std::uint64_t& out) {
  std::uint64_t v = 0;
  const std::string s = n.IsScalar() ? n.Scalar() : std::string();
  const char* b = s.data();
  const char* e = s.data() + s.size();
  if (b != e && *b == '+') ++b;
  auto res = std::from_chars(b, e, v);
  if (s.empty() || res.ec != std::errc() || res.ptr != e || b == e || v > static_cast<std::uint64_t>(INT64_MAX)) {
    r.error(n, path, "expected an integer in [0, " + std::to_string(INT64_MAX) + "], got " + describe_node(n));
    return false;
  }
  out = v;
  return true;
}

void unknown_keys(const YamlSource& r, const YAML::Node& map, const std::string& base,
                  const std::vector<std::string>& known) {
  if (!map.IsMap()) return;
  for (auto it = map.begin(); it != map.end(); ++it) {
    const std::string key = it->first.Scalar();
    if (std::find(known.begin(), known.end(), key) != known.end()) continue;
    r.error(it->first, base.empty() ? key : base + "." + key, unknown_key_message(key, known));
  }
}

}  // namespace lida::detail
