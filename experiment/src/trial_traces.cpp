#include "lida/experiment/trial_traces.hpp"

#include <algorithm>
#include <cstdlib>
#include <map>
#include <set>

#include "lida/error.hpp"
#include "lida/experiment/experiment_file.hpp"
#include "lida/format.hpp"
#include "lida/messages.hpp"

namespace lida {

namespace {

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::size_t start = 0;
  for (;;) {
    const std::size_t at = s.find(sep, start);
    out.push_back(s.substr(start, at == std::string::npos ? std::string::npos : at - start));
    if (at == std::string::npos) return out;
    start = at + 1;
  }
}

std::string joined(const std::vector<std::string>& items, std::size_t most = 12) {
  std::string s;
  for (std::size_t i = 0; i < items.size() && i < most; ++i) s += (i ? ", " : "") + items[i];
  if (items.size() > most) s += ", … (" + std::to_string(items.size()) + " in all)";
  return s;
}

std::string value_text(const Json& v) {
  if (v.is_null()) return "(empty)";
  if (v.is_string()) return v.get<std::string>();
  if (v.is_number_float()) return format_number(v.get<double>());
  return v.dump();
}

bool matches(const Json& v, const std::string& text) {
  if (v.is_string()) return v.get<std::string>() == text;
  if (v.is_number()) {
    char* end = nullptr;
    const double x = std::strtod(text.c_str(), &end);
    return !text.empty() && end == text.c_str() + text.size() && x == v.get<double>();
  }
  return false;
}

// The distinct values of `column` among `trials`, numbers in increasing order.
std::vector<std::string> values_of(const std::vector<const TracedTrial*>& trials, const std::string& column) {
  std::vector<Json> values;
  for (const TracedTrial* t : trials) {
    const Json& v = t->keys.contains(column) ? t->keys.at(column) : Json();
    if (std::find(values.begin(), values.end(), v) == values.end()) values.push_back(v);
  }
  std::stable_sort(values.begin(), values.end(), [](const Json& a, const Json& b) {
    return a.is_number() && b.is_number() && a.get<double>() < b.get<double>();
  });
  std::vector<std::string> out;
  for (const Json& v : values) out.push_back(value_text(v));
  return out;
}

// The file name of a spec: its text with ':' as '-' and anything but letters, digits, '.', '=',
// '_' and '-' as '_'.
std::string file_of(const std::string& spec) {
  std::string name;
  for (char c : spec) {
    const bool plain = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' ||
                       c == '=' || c == '_' || c == '-';
    name += c == ':' ? '-' : plain ? c : '_';
  }
  return "traces/" + name + ".jsonl";
}

}  // namespace

std::vector<TracedTrial> resolve_trace_trials(const std::vector<std::string>& specs, const Protocol& protocol,
                                              const std::string& protocol_type,
                                              const std::vector<std::string>& condition_labels,
                                              const std::vector<std::pair<std::size_t, std::size_t>>& units,
                                              std::uint64_t seed) {
  std::vector<Diagnostic> problems;
  auto fail = [&](const std::string& spec, const std::string& message) {
    problems.push_back(Diagnostic{"--trace-trials " + spec, 0, 0, "", message});
  };
  // Every trial of every unit, by condition.
  std::vector<std::vector<TracedTrial>> trials(condition_labels.size());
  for (std::size_t g = 0; g < units.size(); ++g) {
    const auto [condition, unit] = units[g];
    const std::vector<Json> keys = protocol.trial_keys(condition, unit, unit_seeds(seed, g).protocol_rng, seed);
    for (std::size_t i = 0; i < keys.size(); ++i)
      trials[condition].push_back(TracedTrial{"", "", g, i, condition_labels[condition], unit, keys[i]});
  }
  const auto aliases = protocol.trial_key_aliases();

  std::vector<TracedTrial> chosen;
  for (const std::string& spec : specs) {
    const std::vector<std::string> fields = split(spec, ':');
    const std::string& label = fields.front();
    const auto c = std::find(condition_labels.begin(), condition_labels.end(), label);
    if (fields.size() < 2 || label.empty()) {
      fail(spec, "expected CONDITION:KEY=VALUE[:KEY=VALUE…] (the conditions: " + joined(condition_labels) + ")");
      continue;
    }
    if (c == condition_labels.end()) {
      const std::string hint = did_you_mean(label, condition_labels);
      fail(spec, "no condition '" + label + "' in this experiment (" + (hint.empty() ? "" : hint + " ") +
                     "the conditions: " + joined(condition_labels) + ")");
      continue;
    }
    const std::vector<TracedTrial>& all = trials[static_cast<std::size_t>(c - condition_labels.begin())];
    if (all.empty()) {
      fail(spec, "protocol " + protocol_type + " does not say which trials it runs before it runs them, so none can be chosen");
      continue;
    }
    // The keys: the columns of the trials' identities, each with its short names.
    std::vector<std::string> columns, names, listed;
    for (const auto& [k, v] : all.front().keys.items()) columns.push_back(k);
    for (const std::string& col : columns) {
      std::string shown = col;
      names.push_back(col);
      for (const auto& [alias, column] : aliases)
        if (column == col) {
          names.push_back(alias);
          shown += " (" + alias + ")";
        }
      listed.push_back(shown);
    }
    std::vector<const TracedTrial*> left;
    for (const TracedTrial& t : all) left.push_back(&t);
    bool bad = false;
    for (std::size_t f = 1; f < fields.size() && !bad; ++f) {
      const std::size_t eq = fields[f].find('=');
      if (eq == std::string::npos || eq == 0) {
        fail(spec, "'" + fields[f] + "' is not KEY=VALUE (the keys: " + joined(listed) + ")");
        bad = true;
        break;
      }
      std::string key = fields[f].substr(0, eq);
      const std::string value = fields[f].substr(eq + 1);
      for (const auto& [alias, column] : aliases)
        if (key == alias) key = column;
      if (std::find(columns.begin(), columns.end(), key) == columns.end()) {
        const std::string hint = did_you_mean(fields[f].substr(0, eq), names);
        fail(spec, "no key '" + fields[f].substr(0, eq) + "' identifies the trials of " + label + " (" +
                       (hint.empty() ? "" : hint + " ") + "the keys: " + joined(listed) + ")");
        bad = true;
        break;
      }
      std::vector<const TracedTrial*> kept;
      for (const TracedTrial* t : left)
        if (matches(t->keys.at(key), value)) kept.push_back(t);
      if (kept.empty()) {
        const std::vector<std::string> values = values_of(left, key);
        // A near-miss name is worth a hint; a near number is not.
        const std::string hint = left.front()->keys.at(key).is_string() ? did_you_mean(value, values) : std::string();
        fail(spec, "no trial of " + label + (f > 1 ? " with the keys before it" : std::string()) + " has " + key + "=" + value +
                       " (" + (hint.empty() ? "" : hint + " ") + key + " takes the values " + joined(values) + ")");
        bad = true;
        break;
      }
      left = std::move(kept);
    }
    if (bad) continue;
    if (left.size() > 1) {
      std::vector<std::string> apart;
      for (const std::string& col : columns) {
        const std::vector<std::string> values = values_of(left, col);
        if (values.size() > 1) apart.push_back(col + " (" + joined(values, 6) + ")");
      }
      fail(spec, "matches " + std::to_string(left.size()) + " trials; add a key to choose one: " + joined(apart));
      continue;
    }
    TracedTrial t = *left.front();
    t.spec = spec;
    t.file = file_of(spec);
    bool twice = false;
    for (const TracedTrial& o : chosen)
      if ((o.slot == t.slot && o.index == t.index) || o.file == t.file) {
        fail(spec, "chooses the " + std::string(o.file == t.file ? "trace file" : "trial") + " of --trace-trials " + o.spec);
        twice = true;
      }
    if (!twice) chosen.push_back(std::move(t));
  }
  if (!problems.empty()) throw ConfigError(problems);
  return chosen;
}

TrialTrace::TrialTrace(const std::string& path, const Event& trace_line, const Event& trial, bool running)
    : writer_(path), open_(!running) {
  writer_.on_event(trace_line);
  writer_.on_event(trial);
}

void TrialTrace::on_event(const Event& e) {
  if (!open_) {
    open_ = e.kind == "stop";  // the previous trial's
    return;
  }
  writer_.on_event(e);
  if (e.kind == "stop") closed_ = true;
}

Event trial_event(const std::string& experiment, const TracedTrial& t) {
  Event e{0, 0, "experiment", "trial", Json::object()};
  e.data["experiment"] = experiment;
  e.data["condition"] = t.condition;
  e.data["unit"] = t.unit;
  e.data["index"] = t.index;
  e.data["spec"] = t.spec;
  e.data["trial"] = t.keys;
  return e;
}

}  // namespace lida
