#include "lida/config.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "lida/files.hpp"
#include "lida/format.hpp"
#include "lida/plugin.hpp"
#include "lida/yaml_source.hpp"

namespace fs = std::filesystem;

namespace lida {
namespace {

// Where errors go, and which key paths came from --set rather than from the file.
using Ctx = detail::YamlSource;

std::string join_path(const std::string& base, const std::string& key) { return base.empty() ? key : base + "." + key; }

bool parse_int(const std::string& s, std::int64_t& out) {
  const char* b = s.data();
  const char* e = s.data() + s.size();
  if (b != e && *b == '+') ++b;
  auto r = std::from_chars(b, e, out);
  return r.ec == std::errc() && r.ptr == e && b != e;
}

bool parse_double(const std::string& s, double& out) {
  if (s.empty()) return false;
  const char* b = s.c_str();
  char* end = nullptr;
  out = std::strtod(b, &end);
  return end == b + s.size() && std::isfinite(out);
}

bool parse_bool(const std::string& s, bool& out) {
  if (s == "true" || s == "True" || s == "TRUE" || s == "yes" || s == "on") return out = true, true;
  if (s == "false" || s == "False" || s == "FALSE" || s == "no" || s == "off") return (out = false), true;
  return false;
}

// Reads the keys of one YAML map, reporting unknown keys (with a suggestion) at the end.
class MapReader {
 public:
  MapReader(const Ctx& ctx, const YAML::Node& node, std::string path, bool allow_null = true)
      : ctx_(ctx), node_(node), path_(std::move(path)) {
    ok_ = node.IsMap() || (allow_null && (!node.IsDefined() || node.IsNull()));
    if (!ok_) ctx_.error(node, path_, "expected a map, got " + describe_node(node));
  }
  bool ok() const { return ok_; }

  YAML::Node get(const std::string& key, bool required = false) {
    known_.push_back(key);
    if (!ok_ || !node_.IsMap()) {
      if (required && ok_) ctx_.error(node_, path_, "missing required key '" + key + "'");
      return YAML::Node(YAML::NodeType::Undefined);
    }
    YAML::Node v = node_[key];
    if (!v.IsDefined() && required) ctx_.error(node_, path_, "missing required key '" + key + "'");
    return v;
  }

  void finish() {
    if (!ok_ || !node_.IsMap()) return;
    for (auto it = node_.begin(); it != node_.end(); ++it) {
      const std::string key = it->first.Scalar();
      if (std::find(known_.begin(), known_.end(), key) != known_.end()) continue;
      ctx_.error(it->first, join_path(path_, key), unknown_key_message(key, known_));
    }
  }

  const std::string& path() const { return path_; }
  std::string child(const std::string& key) const { return join_path(path_, key); }

 private:
  const Ctx& ctx_;
  YAML::Node node_;
  std::string path_;
  bool ok_ = true;
  std::vector<std::string> known_;
};

using detail::read_string;

bool read_int(const Ctx& ctx, const YAML::Node& n, const std::string& path, std::int64_t min, std::int64_t max,
              std::int64_t& out) {
  std::int64_t v = 0;
  if (!n.IsScalar() || !parse_int(n.Scalar(), v)) {
    ctx.error(n, path, "expected an integer, got " + describe_node(n));
    return false;
  }
  if (v < min || v > max) {
    ctx.error(n, path, "expected an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "], got " +
                           std::to_string(v));
    return false;
  }
  out = v;
  return true;
}

bool read_double(const Ctx& ctx, const YAML::Node& n, const std::string& path, double min, double max, double& out,
                 const std::string& range) {
  double v = 0;
  if (!n.IsScalar() || !parse_double(n.Scalar(), v)) {
    ctx.error(n, path, "expected a number" + (range.empty() ? std::string() : " in " + range) + ", got " + describe_node(n));
    return false;
  }
  if (v < min || v > max) {
    ctx.error(n, path, "expected a number in " + range + ", got " + format_short(v));
    return false;
  }
  out = v;
  return true;
}

bool is_identifier(const std::string& s) {
  if (s.empty()) return false;
  for (char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-')) return false;
  return true;
}

Params read_params(const Ctx& ctx, const YAML::Node& node, const Manifest& manifest, const std::string& path) {
  Params params(manifest, ctx.mark(node, path));
  MapReader r(ctx, node, path);
  for (const auto& spec : manifest.params) {
    YAML::Node v = r.get(spec.name);
    const std::string p = r.child(spec.name);
    const bool given = v.IsDefined() && !(v.IsNull() && spec.type != ParamType::Yaml);
    if (!given) {
      if (spec.required()) {
        if (r.ok()) ctx.error(node, path, "missing required parameter '" + spec.name + "' (" + to_string(spec.type) + ": " + spec.doc + ")");
        continue;
      }
      params.set(spec.name, spec.default_value, ctx.mark(node, p), false);
      continue;
    }
    const std::string range = spec.range_text();
    switch (spec.type) {
      case ParamType::Bool: {
        bool b = false;
        if (!v.IsScalar() || !parse_bool(v.Scalar(), b)) {
          ctx.error(v, p, "expected true or false, got " + describe_node(v));
          continue;
        }
        params.set(spec.name, b, ctx.mark(v, p), true);
        break;
      }
      case ParamType::Int: {
        std::int64_t i = 0;
        if (!read_int(ctx, v, p, static_cast<std::int64_t>(std::max(spec.min, -9.2e18)),
                      static_cast<std::int64_t>(std::min(spec.max, 9.2e18)), i))
          continue;
        params.set(spec.name, i, ctx.mark(v, p), true);
        break;
      }
      case ParamType::Double: {
        double d = 0;
        if (!read_double(ctx, v, p, spec.min, spec.max, d, range)) continue;
        params.set(spec.name, d, ctx.mark(v, p), true);
        break;
      }
      case ParamType::String: {
        std::string s;
        if (!read_string(ctx, v, p, s)) continue;
        params.set(spec.name, s, ctx.mark(v, p), true);
        break;
      }
      case ParamType::Choice: {
        std::string s;
        if (!read_string(ctx, v, p, s)) continue;
        if (std::find(spec.choices.begin(), spec.choices.end(), s) == spec.choices.end()) {
          std::string msg = "expected " + range + ", got \"" + s + "\"";
          const std::string hint = did_you_mean(s, spec.choices);
          if (!hint.empty()) msg += " (" + hint + ")";
          ctx.error(v, p, msg);
          continue;
        }
        params.set(spec.name, s, ctx.mark(v, p), true);
        break;
      }
      case ParamType::DoubleList: {
        if (!v.IsSequence()) {
          ctx.error(v, p, std::string("expected a list of numbers") + (range.empty() ? "" : " in " + range) + ", got " + describe_node(v));
          continue;
        }
        std::vector<double> xs;
        bool good = true;
        for (std::size_t i = 0; i < v.size(); ++i) {
          double d = 0;
          good = read_double(ctx, v[i], p + "[" + std::to_string(i) + "]", spec.min, spec.max, d, range) && good;
          xs.push_back(d);
        }
        if (good) params.set(spec.name, xs, ctx.mark(v, p), true);
        break;
      }
      case ParamType::StringList: {
        if (!v.IsSequence()) {
          ctx.error(v, p, "expected a list of strings, got " + describe_node(v));
          continue;
        }
        std::vector<std::string> xs;
        bool good = true;
        for (std::size_t i = 0; i < v.size(); ++i) {
          std::string s;
          good = read_string(ctx, v[i], p + "[" + std::to_string(i) + "]", s) && good;
          xs.push_back(s);
        }
        if (good) params.set(spec.name, xs, ctx.mark(v, p), true);
        break;
      }
      case ParamType::Yaml:
        params.set(spec.name, v, ctx.mark(v, p), true);
        break;
    }
  }
  r.finish();
  std::vector<std::pair<std::string, std::string>> inside;
  for (const auto& [p, name] : ctx.overridden)
    if (p.size() > path.size() && p.compare(0, path.size(), path) == 0 && p[path.size()] == '.') inside.emplace_back(p, name);
  params.set_overrides(std::move(inside));
  return params;
}

struct PathToken {
  bool is_index = false;
  std::string key;
  std::size_t index = 0;
};

bool split_path(const std::string& path, std::vector<PathToken>& out) {
  std::size_t i = 0;
  while (i < path.size()) {
    if (path[i] == '[') {
      const std::size_t close = path.find(']', i);
      if (close == std::string::npos) return false;
      std::int64_t idx = 0;
      if (!parse_int(path.substr(i + 1, close - i - 1), idx) || idx < 0) return false;
      out.push_back(PathToken{true, {}, static_cast<std::size_t>(idx)});
      i = close + 1;
      if (i < path.size() && path[i] == '.') ++i;
      continue;
    }
    std::size_t end = path.find_first_of(".[", i);
    if (end == std::string::npos) end = path.size();
    if (end == i) return false;
    out.push_back(PathToken{false, path.substr(i, end - i), 0});
    i = end;
    if (i < path.size() && path[i] == '.') ++i;
  }
  return !out.empty();
}

const char* kind_word(TypeKind k) { return to_string(k); }

std::vector<std::string> names_of_kind(const Registry& reg, TypeKind k) {
  std::vector<std::string> out;
  for (const auto* t : reg.of_kind(k)) out.push_back(t->manifest.type);
  return out;
}

// When a plugin of the file failed to load, the types no library provides may be its own: they
// are named once, in a note on the plugin's error, not as an error each.
struct FailedPlugins {
  std::size_t first_error = 0;  // index in the diagnostics
  bool any = false;
  std::vector<std::string> unknown;  // "type (key path)"
};

void unknown_type(const Ctx& ctx, const YAML::Node& n, const std::string& path, const std::string& type,
                  const Registry& reg, TypeKind k, FailedPlugins& failed) {
  const RegisteredType* other = reg.find(type);
  if (other != nullptr) {
    ctx.error(n, path, "'" + type + "' is a " + kind_word(other->manifest.kind) + " type, not a " + kind_word(k) + " type");
    return;
  }
  if (failed.any) {
    failed.unknown.push_back(type + " (" + path + ")");
    return;
  }
  std::string msg = std::string("unknown ") + kind_word(k) + " type '" + type + "'";
  const std::string hint = did_you_mean(type, names_of_kind(reg, k));
  msg += hint.empty() ? " (run `lida list` to see the registered types)" : " (" + hint + ")";
  ctx.error(n, path, msg);
}

bool provides(const Manifest& m, const std::string& iface) {
  return iface.empty() || std::find(m.provides.begin(), m.provides.end(), iface) != m.provides.end();
}

std::string provides_text(const Manifest& m) {
  if (m.provides.empty()) return "nothing";
  std::string s;
  for (const auto& p : m.provides) s += (s.empty() ? "" : ", ") + p;
  return s;
}

[[noreturn]] void refuse_file(const std::string& path, const std::string& why) {
  throw ConfigError({Diagnostic{path, 0, 0, "", why}});
}

}  // namespace

std::string read_config_file(const std::string& path) {
  // The type is read before the file is opened: opening a FIFO with no writer blocks, and a
  // device may never end.
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (st.type() == fs::file_type::not_found || st.type() == fs::file_type::none) refuse_file(path, "cannot read the file");
  if (st.type() == fs::file_type::directory) refuse_file(path, "is a directory, not a file");
  if (st.type() != fs::file_type::regular)
    refuse_file(path, "not a regular file (" + describe_file_type(st.type()) + ")");
  auto too_big = [&](std::uintmax_t size) {
    refuse_file(path, format_fixed(static_cast<double>(size) / (1024.0 * 1024.0), 1) + " MiB, more than the " +
                          std::to_string(kMaxConfigFileBytes >> 20) + " MiB a configuration file may have");
  };
  const std::uintmax_t size = fs::file_size(path, ec);
  if (!ec && size > kMaxConfigFileBytes) too_big(size);
  std::ifstream in(path, std::ios::binary);
  if (!in) refuse_file(path, "cannot read the file");
  // The file may have grown since it was measured: stop one chunk past the limit.
  std::string text;
  if (!ec) text.reserve(static_cast<std::size_t>(size));
  char chunk[1 << 16];
  while (in.read(chunk, sizeof chunk) || in.gcount() > 0) {
    text.append(chunk, static_cast<std::size_t>(in.gcount()));
    if (text.size() > kMaxConfigFileBytes) too_big(text.size());
  }
  return text;
}

std::string override_label(const std::string& arg, int index) {
  return (index < 0 ? std::string("--set ") : "--set[" + std::to_string(index) + "] ") + arg;
}

Override parse_override(const std::string& arg, int index) {
  const std::size_t eq = arg.find('=');
  std::vector<PathToken> toks;
  if (eq == std::string::npos || eq == 0 || !split_path(arg.substr(0, eq), toks))
    throw ConfigError(override_label(arg, index) + ": expected key.path=value (e.g. modules.pam.params.threshold=0.5)");
  return Override{arg.substr(0, eq), arg.substr(eq + 1), override_label(arg, index)};
}

namespace {

// A copy of `n` whose nodes have no position: a value parsed from an override's text would
// otherwise carry line and column inside that text, which a message would show as the file's.
YAML::Node without_marks(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Map: {
      YAML::Node out(YAML::NodeType::Map);
      for (auto it = n.begin(); it != n.end(); ++it) out[without_marks(it->first)] = without_marks(it->second);
      return out;
    }
    case YAML::NodeType::Sequence: {
      YAML::Node out(YAML::NodeType::Sequence);
      for (std::size_t i = 0; i < n.size(); ++i) out.push_back(without_marks(n[i]));
      return out;
    }
    case YAML::NodeType::Scalar: {
      YAML::Node out(n.Scalar());
      out.SetTag(n.Tag());
      return out;
    }
    case YAML::NodeType::Null: return YAML::Node(YAML::NodeType::Null);
    case YAML::NodeType::Undefined: break;
  }
  return YAML::Node();
}

}  // namespace

std::vector<std::pair<std::string, std::string>> apply_overrides(YAML::Node& root, const std::vector<Override>& overrides,
                                                                 Diagnostics& diag) {
  std::vector<std::pair<std::string, std::string>> applied;
  for (const auto& o : overrides) {
    auto fail = [&](const std::string& msg) { diag.add(Diagnostic{o.text, 0, 0, o.path, msg}); };
    std::vector<PathToken> toks;
    if (!split_path(o.path, toks)) {
      fail("cannot read the key path");
      continue;
    }
    YAML::Node value;
    try {
      value = YAML::Load(o.value);
    } catch (const YAML::Exception&) {
      value = YAML::Node(o.value);
    }
    if (!value.IsDefined() || (value.IsNull() && o.value.empty())) value = YAML::Node(std::string());
    value = without_marks(value);
    YAML::Node cur;
    cur.reset(root);
    std::string canon;
    bool good = true;
    for (std::size_t i = 0; i < toks.size() && good; ++i) {
      const bool last = i + 1 == toks.size();
      const PathToken& t = toks[i];
      if (t.is_index) {
        if (!cur.IsSequence() || t.index >= cur.size()) {
          fail("'" + canon + "' has no element [" + std::to_string(t.index) + "]");
          good = false;
          break;
        }
        canon += "[" + std::to_string(t.index) + "]";
        if (last) {
          cur[t.index] = value;
        } else {
          YAML::Node next = cur[t.index];
          cur.reset(next);
        }
        continue;
      }
      if (cur.IsSequence()) {
        std::size_t found = cur.size();
        for (std::size_t k = 0; k < cur.size(); ++k)
          if (cur[k].IsMap() && cur[k]["name"] && cur[k]["name"].IsScalar() && cur[k]["name"].Scalar() == t.key) found = k;
        if (found == cur.size() || last) {
          fail("'" + canon + "' has no element named '" + t.key + "'");
          good = false;
          break;
        }
        canon += "[" + std::to_string(found) + "]";
        YAML::Node next = cur[found];
        cur.reset(next);
        continue;
      }
      if (!cur.IsMap() && !cur.IsNull()) {
        fail("'" + (canon.empty() ? std::string("(root)") : canon) + "' is " + describe_node(cur) + ", not a map");
        good = false;
        break;
      }
      canon = join_path(canon, t.key);
      if (last) {
        cur[t.key] = value;
      } else {
        if (!cur[t.key]) cur[t.key] = YAML::Node(YAML::NodeType::Map);
        YAML::Node next = cur[t.key];
        cur.reset(next);
      }
    }
    if (good) applied.emplace_back(canon, o.text);
  }
  return applied;
}

YAML::Node load_yaml_text(const std::string& text, const std::string& file) {
  try {
    Diagnostics diag;
    if (detail::check_utf8(text, file, diag)) detail::check_yaml_document(text, file, diag);
    diag.throw_if_any();
    return YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw ConfigError({Diagnostic{file, e.mark.line + 1, e.mark.column + 1, "", "invalid YAML: " + e.msg}});
  }
}

YAML::Node load_yaml_file(const std::string& path) { return load_yaml_text(read_config_file(path), path); }

Params validate_params(const YAML::Node& node, const Manifest& manifest, const std::string& file,
                       const std::string& path, Diagnostics& diag) {
  Ctx ctx{file, diag, {}};
  return read_params(ctx, node, manifest, path);
}

const ModuleSpec* AgentConfig::find_module(const std::string& n) const {
  for (const auto& m : modules)
    if (m.name == n) return &m;
  return nullptr;
}

namespace {

// The agent file's sections, each read into `cfg` with every problem reported into the context.
// `top` is the file's top-level map: reading a key marks it as known.

void read_identity(Ctx& ctx, MapReader& top, AgentConfig& cfg) {
  if (auto n = top.get("name"); n.IsDefined() && read_string(ctx, n, "name", cfg.name) &&
                                cfg.name.find_first_not_of(" \t") == std::string::npos)
    ctx.error(n, "name", "expected a non-empty name, got \"" + cfg.name + "\"");
  if (auto n = top.get("description")) read_string(ctx, n, "description", cfg.description);
  if (auto n = top.get("seed")) {
    std::int64_t s = 0;
    if (read_int(ctx, n, "seed", 0, INT64_MAX, s)) cfg.seed = static_cast<std::uint64_t>(s);
  }
}

void read_ticks(Ctx& ctx, MapReader& top, AgentConfig& cfg) {
  MapReader r(ctx, top.get("ticks"), "ticks");
  if (auto n = r.get("count")) read_int(ctx, n, r.child("count"), 0, INT64_MAX, cfg.ticks.count);
  if (auto n = r.get("duration_s")) read_double(ctx, n, r.child("duration_s"), 1e-9, 3600, cfg.ticks.duration_s, "[1e-09, 3600]");
  if (auto n = r.get("real_time_factor"))
    read_double(ctx, n, r.child("real_time_factor"), 0, 1e6, cfg.ticks.real_time_factor, "[0, 1e+06]");
  if (auto n = r.get("cycle_event")) read_string(ctx, n, r.child("cycle_event"), cfg.ticks.cycle_event);
  r.finish();
}

void read_logging(Ctx& ctx, MapReader& top, AgentConfig& cfg) {
  MapReader r(ctx, top.get("logging"), "logging");
  if (auto n = r.get("level")) {
    std::string s;
    if (read_string(ctx, n, r.child("level"), s) && !parse_level(s, cfg.logging.levels.default_level))
      ctx.error(n, r.child("level"), "expected one of " + std::string(level_names()) + ", got \"" + s + "\"");
  }
  if (auto n = r.get("loggers")) {
    if (!n.IsMap()) {
      ctx.error(n, r.child("loggers"), "expected a map of logger name to level, got " + describe_node(n));
    } else {
      for (auto it = n.begin(); it != n.end(); ++it) {
        const std::string name = it->first.Scalar();
        const std::string p = r.child("loggers") + "." + name;
        std::string s;
        spdlog::level::level_enum lvl{};
        if (read_string(ctx, it->second, p, s) && !parse_level(s, lvl))
          ctx.error(it->second, p, "expected one of " + std::string(level_names()) + ", got \"" + s + "\"");
        else
          cfg.logging.levels.per_logger[name] = lvl;
      }
    }
  }
  if (auto n = r.get("trace_tasks")) {
    if (!n.IsScalar() || !parse_bool(n.Scalar(), cfg.logging.trace_tasks))
      ctx.error(n, r.child("trace_tasks"), "expected true or false, got " + describe_node(n));
  }
  r.finish();
}

// Plugins first: they add the types the rest of the file may name.
void read_plugins(Ctx& ctx, MapReader& top, AgentConfig& cfg, Registry& registry, FailedPlugins& failed) {
  if (auto n = top.get("plugins")) {
    if (!n.IsSequence()) {
      ctx.error(n, "plugins", "expected a list of plugin names or paths, got " + describe_node(n));
    } else {
      for (std::size_t i = 0; i < n.size(); ++i) {
        const std::string p = "plugins[" + std::to_string(i) + "]";
        std::string ref;
        if (!read_string(ctx, n[i], p, ref)) continue;
        try {
          const std::string resolved = resolve_plugin(ref, cfg.base_dir);
          load_plugin(registry, resolved);
          cfg.plugins.push_back(resolved);
        } catch (const ConfigError& e) {
          if (!failed.any) failed = FailedPlugins{ctx.diag.size(), true, {}};
          ctx.error(n[i], p, e.what());
        }
      }
    }
  }
}

void read_world(Ctx& ctx, MapReader& top, AgentConfig& cfg, const Registry& registry, FailedPlugins& failed) {
  if (auto n = top.get("world"); n.IsDefined() && !n.IsNull()) {
    MapReader r(ctx, n, "world", false);
    cfg.world.mark = ctx.mark(n, "world");
    if (auto t = r.get("type", true); t.IsDefined() && read_string(ctx, t, "world.type", cfg.world.type)) {
      const RegisteredType* rt = registry.find(cfg.world.type);
      if (rt == nullptr || rt->manifest.kind != TypeKind::World) {
        unknown_type(ctx, t, "world.type", cfg.world.type, registry, TypeKind::World, failed);
      } else {
        cfg.world.registered = rt;
        cfg.world.present = true;
        cfg.world.params = read_params(ctx, r.get("params"), rt->manifest, "world.params");
      }
    }
    r.finish();
  }
}

// The modules and, by index, each one's `connections` node (read once every name is known);
// `module_index` maps a module's name to its index.
void read_modules(Ctx& ctx, MapReader& top, AgentConfig& cfg, const Registry& registry, FailedPlugins& failed,
                  std::map<std::string, std::size_t>& module_index, std::vector<YAML::Node>& connection_nodes) {
  if (auto n = top.get("modules")) {
    if (n.IsMap() && n.size() == 0) return;  // `modules: {}`: an agent that says it has none
    if (!n.IsSequence()) {
      ctx.error(n, "modules", "expected a list of modules, got " + describe_node(n));
    } else {
      for (std::size_t i = 0; i < n.size(); ++i) {
        const std::string p = "modules[" + std::to_string(i) + "]";
        MapReader r(ctx, n[i], p, false);
        if (!r.ok()) continue;
        ModuleSpec m;
        m.mark = ctx.mark(n[i], p);
        auto name_node = r.get("name", true);
        if (name_node.IsDefined() && read_string(ctx, name_node, p + ".name", m.name)) {
          if (!is_identifier(m.name)) {
            ctx.error(name_node, p + ".name", "expected a name of letters, digits, '_' or '-', got \"" + m.name + "\"");
          } else if (module_index.count(m.name)) {
            ctx.error(name_node, p + ".name",
                      "duplicate module name '" + m.name + "' (also modules[" + std::to_string(module_index[m.name]) + "])");
          }
        }
        auto type_node = r.get("type", true);
        if (type_node.IsDefined() && read_string(ctx, type_node, p + ".type", m.type)) {
          const RegisteredType* rt = registry.find(m.type);
          if (rt == nullptr || rt->manifest.kind != TypeKind::Module)
            unknown_type(ctx, type_node, p + ".type", m.type, registry, TypeKind::Module, failed);
          else
            m.registered = rt;
        }
        YAML::Node params = r.get("params");
        YAML::Node conns = r.get("connections");
        r.finish();
        if (m.registered != nullptr) m.params = read_params(ctx, params, m.registered->manifest, p + ".params");
        if (!m.name.empty() && !module_index.count(m.name)) module_index[m.name] = cfg.modules.size();
        cfg.modules.push_back(std::move(m));
        connection_nodes.push_back(conns);
      }
    }
  }
}

// Connections, once every module name is known.
void read_connections(Ctx& ctx, AgentConfig& cfg, const std::map<std::string, std::size_t>& module_index,
                      const std::vector<YAML::Node>& connection_nodes) {
  for (std::size_t i = 0; i < cfg.modules.size(); ++i) {
    ModuleSpec& m = cfg.modules[i];
    if (m.registered == nullptr) continue;
    const Manifest& man = m.registered->manifest;
    const std::string p = "modules[" + std::to_string(i) + "].connections";
    const YAML::Node& node = connection_nodes[i];
    std::vector<std::string> declared;
    for (const auto& c : man.connections) declared.push_back(c.name);
    if (node.IsDefined() && !node.IsNull() && !node.IsMap()) {
      ctx.error(node, p, "expected a map of connection name to module name(s), got " + describe_node(node));
      continue;
    }
    std::set<std::string> given;
    if (node.IsMap()) {
      for (auto it = node.begin(); it != node.end(); ++it) {
        const std::string cname = it->first.Scalar();
        const std::string cp = p + "." + cname;
        const ConnectionSpec* spec = nullptr;
        for (const auto& c : man.connections)
          if (c.name == cname) spec = &c;
        if (spec == nullptr) {
          std::string msg = "module type '" + man.type + "' has no connection '" + cname + "'";
          const std::string hint = did_you_mean(cname, declared);
          if (!hint.empty()) msg += " (" + hint + ")";
          else if (declared.empty()) msg += " (it takes none)";
          ctx.error(it->first, cp, msg);
          continue;
        }
        given.insert(cname);
        ConnectionBinding b;
        b.name = cname;
        b.mark = ctx.mark(it->second, cp);
        std::vector<std::pair<YAML::Node, std::string>> targets;
        if (it->second.IsScalar()) {
          targets.emplace_back(it->second, cp);
        } else if (it->second.IsSequence()) {
          for (std::size_t k = 0; k < it->second.size(); ++k) targets.emplace_back(it->second[k], cp + "[" + std::to_string(k) + "]");
          if (!spec->multiple && targets.size() != 1) {
            ctx.error(it->second, cp, "connection '" + cname + "' takes exactly one module, got " + std::to_string(targets.size()));
            continue;
          }
        } else {
          ctx.error(it->second, cp, "expected a module name or a list of module names, got " + describe_node(it->second));
          continue;
        }
        for (auto& [tn, tp] : targets) {
          std::string target;
          if (!read_string(ctx, tn, tp, target)) continue;
          auto found = module_index.find(target);
          if (found == module_index.end()) {
            std::vector<std::string> names;
            for (const auto& [k, v] : module_index) names.push_back(k);
            std::string msg = "connection '" + cname + "' names module '" + target + "', which is not defined";
            const std::string hint = did_you_mean(target, names);
            if (!hint.empty()) msg += " (" + hint + ")";
            ctx.error(tn, tp, msg);
            continue;
          }
          const ModuleSpec& other = cfg.modules[found->second];
          if (other.registered != nullptr && !provides(other.registered->manifest, spec->interface)) {
            ctx.error(tn, tp, "connection '" + cname + "' needs a module providing '" + spec->interface + "', but '" + target +
                                  "' is a '" + other.type + "', which provides " + provides_text(other.registered->manifest));
            continue;
          }
          b.targets.push_back(target);
        }
        m.connections.push_back(std::move(b));
      }
    }
    for (const auto& c : man.connections)
      if (c.required && !given.count(c.name))
        ctx.error_at(SourceMark{m.mark.file, m.mark.line, m.mark.column, "modules[" + std::to_string(i) + "]"},
                     "module '" + m.name + "' (" + man.type + ") is missing its required connection '" + c.name +
                         "' (a module providing '" + c.interface + "': " + c.doc + ")");
  }
}

void read_tasks(Ctx& ctx, MapReader& top, AgentConfig& cfg, const Registry& registry, FailedPlugins& failed,
                const std::map<std::string, std::size_t>& module_index) {
  if (auto n = top.get("tasks")) {
    if (!n.IsSequence()) {
      ctx.error(n, "tasks", "expected a list of tasks, got " + describe_node(n));
    } else {
      for (std::size_t i = 0; i < n.size(); ++i) {
        const std::string p = "tasks[" + std::to_string(i) + "]";
        MapReader r(ctx, n[i], p, false);
        if (!r.ok()) continue;
        TaskSpec t;
        t.mark = ctx.mark(n[i], p);
        if (auto v = r.get("name")) read_string(ctx, v, p + ".name", t.name);
        auto type_node = r.get("type", true);
        if (type_node.IsDefined() && read_string(ctx, type_node, p + ".type", t.type)) {
          const RegisteredType* rt = registry.find(t.type);
          if (rt == nullptr || rt->manifest.kind != TypeKind::Task)
            unknown_type(ctx, type_node, p + ".type", t.type, registry, TypeKind::Task, failed);
          else
            t.registered = rt;
        }
        auto mod_node = r.get("module", true);
        if (mod_node.IsDefined() && read_string(ctx, mod_node, p + ".module", t.module)) {
          auto found = module_index.find(t.module);
          if (found == module_index.end()) {
            std::vector<std::string> names;
            for (const auto& [k, v] : module_index) names.push_back(k);
            std::string msg = "task names module '" + t.module + "', which is not defined";
            const std::string hint = did_you_mean(t.module, names);
            if (!hint.empty()) msg += " (" + hint + ")";
            ctx.error(mod_node, p + ".module", msg);
          } else if (t.registered != nullptr) {
            const ModuleSpec& ms = cfg.modules[found->second];
            const std::string& iface = t.registered->manifest.module_interface;
            if (ms.registered != nullptr && !provides(ms.registered->manifest, iface))
              ctx.error(mod_node, p + ".module", "task type '" + t.type + "' runs on a module providing '" + iface + "', but '" +
                                                     t.module + "' is a '" + ms.type + "', which provides " +
                                                     provides_text(ms.registered->manifest));
          }
        }
        if (auto v = r.get("ticks_per_run")) read_int(ctx, v, p + ".ticks_per_run", 1, 1000000000, t.ticks_per_run);
        if (auto v = r.get("delay")) read_int(ctx, v, p + ".delay", 1, 1000000000, t.delay);
        if (auto v = r.get("phase")) {
          std::int64_t ph = 0;
          if (read_int(ctx, v, p + ".phase", 0, 99, ph)) t.phase = static_cast<int>(ph);
        }
        if (auto v = r.get("jitter")) read_double(ctx, v, p + ".jitter", 0.0, 0.5, t.jitter, "[0, 0.5]");
        YAML::Node params = r.get("params");
        r.finish();
        if (t.registered != nullptr) t.params = read_params(ctx, params, t.registered->manifest, p + ".params");
        if (t.name.empty()) t.name = t.module + "/" + t.type;
        cfg.tasks.push_back(std::move(t));
      }
    }
  }
}

AgentConfig parse_root(YAML::Node root, const std::string& file, const std::vector<Override>& overrides,
                       Registry& registry) {
  Diagnostics diag;
  AgentConfig cfg;
  cfg.file = file;
  cfg.base_dir = fs::path(file).parent_path().string();
  if (cfg.base_dir.empty()) cfg.base_dir = ".";
  if (!root.IsDefined() || root.IsNull())
    throw ConfigError({Diagnostic{file, 0, 0, "", "empty agent file: expected a map with at least 'name' and 'modules'"}});
  Ctx ctx{file, diag, {}};
  if (root.IsMap()) ctx.overridden = apply_overrides(root, overrides, diag);

  MapReader top(ctx, root, "", false);
  if (!top.ok()) diag.throw_if_any();

  read_identity(ctx, top, cfg);
  read_ticks(ctx, top, cfg);
  read_logging(ctx, top, cfg);
  FailedPlugins failed;
  read_plugins(ctx, top, cfg, registry, failed);
  read_world(ctx, top, cfg, registry, failed);
  std::map<std::string, std::size_t> module_index;
  std::vector<YAML::Node> connection_nodes;
  read_modules(ctx, top, cfg, registry, failed, module_index, connection_nodes);
  read_connections(ctx, cfg, module_index, connection_nodes);
  read_tasks(ctx, top, cfg, registry, failed, module_index);
  // An agent of nothing is almost always a file that is not an agent file; `modules: {}` (or
  // `[]`) says that none is meant.
  const YAML::Node& given = root;
  if (!given["modules"].IsDefined() && (!given["world"].IsDefined() || given["world"].IsNull()))
    ctx.error(root, "", "the agent has no modules and no world (write `modules: {}` for an agent of none)");
  top.finish();
  if (!failed.unknown.empty()) {
    std::vector<Diagnostic> items = diag.items();
    std::string note = "\n    not checked, as a plugin that failed to load may provide them:";
    for (std::size_t i = 0; i < failed.unknown.size(); ++i) note += (i ? ", " : " ") + failed.unknown[i];
    items[failed.first_error].message += note;
    throw ConfigError(std::move(items));
  }
  diag.throw_if_any();
  return cfg;
}

}  // namespace

AgentConfig parse_agent_config(const std::string& text, const std::string& file, const std::vector<Override>& overrides,
                               Registry& registry) {
  return parse_root(load_yaml_text(text, file), file, overrides, registry);
}

AgentConfig load_agent_config(const std::string& path, const std::vector<Override>& overrides, Registry& registry) {
  return parse_root(load_yaml_file(path), path, overrides, registry);
}

YAML::Node AgentConfig::to_yaml() const {
  YAML::Node n(YAML::NodeType::Map);
  n["name"] = name;
  if (!description.empty()) n["description"] = description;
  n["seed"] = seed;
  n["ticks"]["count"] = ticks.count;
  n["ticks"]["duration_s"] = ticks.duration_s;
  n["ticks"]["real_time_factor"] = ticks.real_time_factor;
  n["ticks"]["cycle_event"] = ticks.cycle_event;
  if (!plugins.empty()) {
    for (const auto& p : plugins) n["plugins"].push_back(p);
  }
  if (world.present) {
    n["world"]["type"] = world.type;
    n["world"]["params"] = params_to_yaml(world.params);
  }
  for (const auto& m : modules) {
    YAML::Node mn(YAML::NodeType::Map);
    mn["name"] = m.name;
    mn["type"] = m.type;
    mn["params"] = params_to_yaml(m.params);
    if (!m.connections.empty()) {
      for (const auto& c : m.connections) {
        if (c.targets.size() == 1) mn["connections"][c.name] = c.targets.front();
        else
          for (const auto& t : c.targets) mn["connections"][c.name].push_back(t);
      }
    }
    n["modules"].push_back(mn);
  }
  for (const auto& t : tasks) {
    YAML::Node tn(YAML::NodeType::Map);
    tn["name"] = t.name;
    tn["type"] = t.type;
    tn["module"] = t.module;
    tn["ticks_per_run"] = t.ticks_per_run;
    if (t.delay > 0) tn["delay"] = t.delay;
    tn["phase"] = t.phase;
    tn["jitter"] = t.jitter;
    tn["params"] = params_to_yaml(t.params);
    n["tasks"].push_back(tn);
  }
  n["logging"]["level"] = std::string(spdlog::level::to_string_view(logging.levels.default_level).data());
  for (const auto& [k, v] : logging.levels.per_logger)
    n["logging"]["loggers"][k] = std::string(spdlog::level::to_string_view(v).data());
  n["logging"]["trace_tasks"] = logging.trace_tasks;
  return n;
}

}  // namespace lida
