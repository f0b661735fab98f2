#include "lida/experiment/sweep_file.hpp"

#include <algorithm>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>

#include "lida/config.hpp"
#include "lida/experiment/summary_path.hpp"
#include "lida/yaml_source.hpp"

namespace lida {
namespace fs = std::filesystem;

namespace {

const std::vector<std::string> kTopKeys{"name", "experiment", "seed", "set", "grid", "points", "summary", "plot"};
const std::vector<std::string> kPlotKeys{"x", "y"};
// More points than this is almost certainly a mistake in the grid (and each is validated).
constexpr std::size_t kMaxPoints = 100000;

using Reader = detail::YamlSource;
using detail::read_seed;
using detail::read_string;
using detail::unknown_keys;

// The text of a value as an override takes it: a scalar as written, anything else in YAML flow
// style (a list `[0.9, 0.5]`), which the override reads back as YAML.
std::string value_text(const YAML::Node& n) {
  if (n.IsScalar()) return n.Scalar();
  YAML::Emitter e;
  e << YAML::Flow << n;
  return e.c_str();
}

// Whether a swept key is a key path that an override of the experiment can take (an error if not).
bool check_key(const Reader& r, const YAML::Node& key_node, const std::string& key, const std::string& path) {
  try {
    (void)parse_override(key + "=0");
  } catch (const ConfigError&) {
    r.error(key_node, path, "'" + key + "' is not a key path (expected e.g. agent.modules.sms.params.eta or protocol.params.blocks)");
    return false;
  }
  if (key == "agent" || key.rfind("agent[", 0) == 0) {
    r.error(key_node, path, "the agent file is the experiment's 'agent'; to vary a value in it use agent.<key path> "
                            "(e.g. agent.modules.sms.params.eta)");
    return false;
  }
  return true;
}

// One swept value read from the file.
struct Value {
  std::string text;
  SourceMark mark;
};

bool read_value(const Reader& r, const YAML::Node& n, const std::string& path, Value& out) {
  if (!n.IsDefined() || n.IsNull()) {
    r.error(n, path, "expected a value (a scalar or a list), got null");
    return false;
  }
  out.text = value_text(n);
  out.mark = r.mark(n, path);
  return true;
}


ParsedSweep parse_root(YAML::Node root, const std::string& file) {
  ParsedSweep ps;
  SweepSpec& spec = ps.spec;
  Diagnostics& diag = ps.diag;
  spec.file = file;
  spec.base_dir = fs::path(file).parent_path().string();
  if (spec.base_dir.empty()) spec.base_dir = ".";
  spec.name = fs::path(file).stem().string();
  Reader r{file, diag, {}};
  if (!root.IsDefined() || root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  if (!root.IsMap()) {
    r.error(root, "", "expected a map with the keys name, experiment, seed, set, grid or points, summary, plot; got " +
                          describe_node(root));
    return ps;
  }

  bool experiment_ok = false;
  if (auto n = root["name"]) read_string(r, n, "name", spec.name);
  if (auto n = root["experiment"]) {
    std::string exp;
    if (read_string(r, n, "experiment", exp)) {
      fs::path p(exp);
      if (p.is_relative()) p = fs::path(spec.base_dir) / p;
      spec.experiment_file = p.lexically_normal().string();
      std::error_code ec;
      if (fs::is_regular_file(spec.experiment_file, ec))
        experiment_ok = true;
      else
        r.error(n, "experiment",
                "cannot read the experiment file '" + spec.experiment_file + "' (the path is relative to the sweep file)");
    }
  } else {
    r.error(root, "", "missing required key 'experiment' (the experiment file, relative to this file)");
  }
  if (auto n = root["seed"]) {
    std::uint64_t s = 0;
    if (read_seed(r, n, "seed", s)) spec.seed = s;
  }

  // set: overrides of every point.
  struct SetEntry {
    std::string path;  // the override's key path
    YAML::Node node;
    std::string where;  // its key path in the sweep file
  };
  std::vector<SetEntry> set_nodes;
  if (auto n = root["set"]) {
    std::vector<YAML::Node> items;
    if (n.IsSequence())
      for (std::size_t i = 0; i < n.size(); ++i) items.push_back(n[i]);
    else if (n.IsScalar())
      items.push_back(n);
    else
      r.error(n, "set", "expected a list of key.path=value overrides, got " + describe_node(n));
    for (std::size_t i = 0; i < items.size(); ++i) {
      const std::string path = n.IsSequence() ? "set[" + std::to_string(i) + "]" : "set";
      std::string text;
      if (!read_string(r, items[i], path, text)) continue;
      try {
        const Override o = parse_override(text);
        spec.sets.push_back(text);
        spec.set_marks.emplace_back(text, r.mark(items[i], path));
        set_nodes.push_back(SetEntry{o.path, items[i], path});
      } catch (const ConfigError&) {
        r.error(items[i], path, "expected key.path=value (e.g. protocol.params.blocks=4), got " + describe_node(items[i]));
      }
    }
  }

  // grid or points.
  const YAML::Node grid = root["grid"];
  const YAML::Node points = root["points"];
  bool points_ok = true;
  if (grid && points) {
    r.error(points, "points", "give either 'grid' (a cartesian product) or 'points' (a list), not both");
    points_ok = false;
  } else if (!grid && !points) {
    r.error(root, "", "missing 'grid' (a map of key to values) or 'points' (a list of maps of key to value)");
    points_ok = false;
  } else if (grid) {
    // Each key's values; the points are their cartesian product, the first key outermost.
    std::vector<std::vector<Value>> values;
    if (!grid.IsMap() || grid.size() == 0) {
      r.error(grid, "grid", "expected a map of key to a value or a list of values, got " + describe_node(grid));
      points_ok = false;
    } else {
      for (auto it = grid.begin(); it != grid.end(); ++it) {
        const std::string key = it->first.Scalar();
        const std::string path = "grid." + key;
        if (!check_key(r, it->first, key, path)) {
          points_ok = false;
          continue;
        }
        std::vector<Value> vs;
        const YAML::Node v = it->second;
        if (v.IsSequence()) {
          if (v.size() == 0) r.error(v, path, "no values (an empty list)");
          for (std::size_t i = 0; i < v.size(); ++i) {
            Value x;
            if (read_value(r, v[i], path + "[" + std::to_string(i) + "]", x)) vs.push_back(std::move(x));
          }
        } else if (v.IsMap()) {
          r.error(v, path, "expected a value or a list of values, got a map (a map-valued parameter is written as a "
                           "list of maps)");
        } else {
          Value x;
          if (read_value(r, v, path, x)) vs.push_back(std::move(x));
        }
        if (vs.empty()) {
          points_ok = false;
          continue;
        }
        spec.keys.push_back(key);
        values.push_back(std::move(vs));
      }
    }
    if (points_ok) {
      std::size_t total = 1;
      for (const auto& vs : values) {
        if (total > kMaxPoints / vs.size()) {
          r.error(grid, "grid", "the grid has more than " + std::to_string(kMaxPoints) + " points");
          points_ok = false;
          break;
        }
        total *= vs.size();
      }
      for (std::size_t p = 0; points_ok && p < total; ++p) {
        SweepPoint pt;
        pt.index = p;
        // The last key varies fastest.
        std::size_t rest = p;
        std::vector<std::size_t> idx(values.size());
        for (std::size_t k = values.size(); k-- > 0;) {
          idx[k] = rest % values[k].size();
          rest /= values[k].size();
        }
        for (std::size_t k = 0; k < values.size(); ++k) {
          const Value& v = values[k][idx[k]];
          pt.values.emplace_back(spec.keys[k], v.text);
          pt.marks.emplace_back(spec.keys[k] + "=" + v.text, v.mark);
        }
        spec.points.push_back(std::move(pt));
      }
    }
  } else {
    if (!points.IsSequence() || points.size() == 0) {
      r.error(points, "points", "expected a list of maps of key to value, got " + describe_node(points));
      points_ok = false;
    } else if (points.size() > kMaxPoints) {
      r.error(points, "points", "more than " + std::to_string(kMaxPoints) + " points");
      points_ok = false;
    } else {
      for (std::size_t i = 0; i < points.size(); ++i) {
        const std::string base = "points[" + std::to_string(i) + "]";
        const YAML::Node pn = points[i];
        SweepPoint pt;
        pt.index = i;
        if (pn.IsNull()) {
          spec.points.push_back(std::move(pt));  // the experiment as it is
          continue;
        }
        if (!pn.IsMap()) {
          r.error(pn, base, "expected a map of key to value, got " + describe_node(pn));
          points_ok = false;
          continue;
        }
        for (auto it = pn.begin(); it != pn.end(); ++it) {
          const std::string key = it->first.Scalar();
          const std::string path = base + "." + key;
          if (!check_key(r, it->first, key, path)) {
            points_ok = false;
            continue;
          }
          Value v;
          if (!read_value(r, it->second, path, v)) {
            points_ok = false;
            continue;
          }
          if (std::find(spec.keys.begin(), spec.keys.end(), key) == spec.keys.end()) spec.keys.push_back(key);
          pt.values.emplace_back(key, v.text);
          pt.marks.emplace_back(key + "=" + v.text, v.mark);
        }
        spec.points.push_back(std::move(pt));
      }
      // Values in the order of the columns (the keys as first met).
      for (auto& pt : spec.points) {
        std::vector<std::pair<std::string, std::string>> sorted;
        for (const auto& k : spec.keys)
          for (const auto& kv : pt.values)
            if (kv.first == k) sorted.push_back(kv);
        pt.values = std::move(sorted);
      }
    }
  }
  const std::size_t width = std::max<std::size_t>(3, std::to_string(spec.points.empty() ? 0 : spec.points.size() - 1).size());
  for (auto& pt : spec.points) {
    std::string n = std::to_string(pt.index);
    pt.dir = "point-" + std::string(width - std::min(width, n.size()), '0') + n;
  }

  // A key both fixed and swept: the swept value would silently win.
  for (const auto& e : set_nodes)
    if (std::find(spec.keys.begin(), spec.keys.end(), e.path) != spec.keys.end())
      r.error(e.node, e.where,
              "'" + e.path + "' is also swept (" + (grid ? "grid" : "points") + "); fix it or sweep it, not both");
  if (spec.seed && std::find(spec.keys.begin(), spec.keys.end(), "seed") != spec.keys.end())
    r.error(root["seed"], "seed", "the seed is also swept (" + std::string(grid ? "grid" : "points") + "); give one or the other");

  // summary: paths into summary.json.
  auto reserved = [&](const std::string& p) {
    return p == "point" || p == "dir" || std::find(spec.keys.begin(), spec.keys.end(), p) != spec.keys.end();
  };
  if (auto n = root["summary"]) {
    std::vector<YAML::Node> items;
    if (n.IsSequence())
      for (std::size_t i = 0; i < n.size(); ++i) items.push_back(n[i]);
    else if (n.IsScalar())
      items.push_back(n);
    else
      r.error(n, "summary", "expected a list of summary paths (e.g. [fig2.peak_error_m]), got " + describe_node(n));
    spec.summary_all = false;
    for (std::size_t i = 0; i < items.size(); ++i) {
      const std::string path = n.IsSequence() ? "summary[" + std::to_string(i) + "]" : "summary";
      std::string text, why;
      std::vector<SummaryStep> steps;
      if (!read_string(r, items[i], path, text)) continue;
      if (!parse_summary_path(text, steps, why)) {
        r.error(items[i], path, why);
      } else if (reserved(text)) {
        r.error(items[i], path, "'" + text + "' is already a column of sweep.csv (point, dir and the swept keys)");
      } else if (std::find(spec.summary.begin(), spec.summary.end(), text) != spec.summary.end()) {
        r.error(items[i], path, "'" + text + "' is listed twice");
      } else {
        spec.summary.push_back(text);
        spec.summary_marks.push_back(r.mark(items[i], path));
      }
    }
  }

  // plot: {x, y} or false.
  if (auto n = root["plot"]) {
    if (n.IsScalar() && (n.Scalar() == "false" || n.Scalar() == "no" || n.Scalar() == "off")) {
      spec.plot = false;
    } else if (n.IsScalar() && (n.Scalar() == "true" || n.Scalar() == "yes" || n.Scalar() == "on")) {
      // the default plot
    } else if (!n.IsMap()) {
      r.error(n, "plot", "expected a map {x: <swept key>, y: <summary path or list>} or false, got " + describe_node(n));
    } else {
      spec.plot_given = true;
      if (auto x = n["x"]) {
        if (read_string(r, x, "plot.x", spec.plot_x) && points_ok &&
            std::find(spec.keys.begin(), spec.keys.end(), spec.plot_x) == spec.keys.end()) {
          std::string msg = "'" + spec.plot_x + "' is not a swept key";
          const std::string hint = did_you_mean(spec.plot_x, spec.keys);
          if (!hint.empty()) {
            msg += " (" + hint + ")";
          } else {
            msg += "; the swept keys are:";
            for (const auto& k : spec.keys) msg += " " + k;
          }
          r.error(x, "plot.x", msg);
        }
      }
      if (auto y = n["y"]) {
        std::vector<YAML::Node> items;
        if (y.IsSequence())
          for (std::size_t i = 0; i < y.size(); ++i) items.push_back(y[i]);
        else
          items.push_back(y);
        for (std::size_t i = 0; i < items.size(); ++i) {
          const std::string path = y.IsSequence() ? "plot.y[" + std::to_string(i) + "]" : "plot.y";
          std::string text, why;
          std::vector<SummaryStep> steps;
          if (!read_string(r, items[i], path, text)) continue;
          if (!parse_summary_path(text, steps, why)) {
            r.error(items[i], path, why);
          } else if (reserved(text)) {
            r.error(items[i], path, "'" + text + "' is a swept key, not a summary value");
          } else {
            spec.plot_y.push_back(text);
            spec.plot_y_marks.push_back(r.mark(items[i], path));
          }
        }
      } else if (spec.summary_all) {
        r.error(n, "plot", "missing 'y' (the summary path to plot, e.g. fig2.peak_error_m)");
      }
      unknown_keys(r, n, "plot", kPlotKeys);
    }
  }
  if (spec.plot && spec.plot_x.empty() && !spec.keys.empty()) spec.plot_x = spec.keys.front();
  if (spec.plot && spec.plot_y.empty() && !spec.summary_all) {
    spec.plot_y = spec.summary;
    spec.plot_y_marks = spec.summary_marks;
  }
  if (spec.plot_y.empty()) spec.plot = false;  // nothing chosen to plot

  unknown_keys(r, root, "", kTopKeys);
  ps.usable = experiment_ok && points_ok && !spec.points.empty();
  return ps;
}

}  // namespace

std::string path_of_override(const std::string& text) {
  const auto eq = text.find('=');
  return eq == std::string::npos ? text : text.substr(0, eq);
}

ParsedSweep read_sweep_file(const std::string& path) { return parse_root(load_yaml_file(path), path); }

std::vector<std::string> SweepPoint::overrides() const {
  std::vector<std::string> out;
  for (const auto& [k, v] : values) out.push_back(k + "=" + v);
  return out;
}

std::string SweepPoint::label() const {
  std::string out;
  for (const auto& [k, v] : values) out += (out.empty() ? "" : ", ") + k + "=" + v;
  return out;
}

SweepSpec parse_sweep(const std::string& text, const std::string& file) {
  ParsedSweep ps = parse_root(load_yaml_text(text, file), file);
  ps.diag.throw_if_any();
  return ps.spec;
}

SweepSpec load_sweep(const std::string& path) {
  ParsedSweep ps = read_sweep_file(path);
  ps.diag.throw_if_any();
  return ps.spec;
}

}  // namespace lida
