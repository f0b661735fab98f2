#include "lida/experiment/summary_path.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <set>

#include "lida/messages.hpp"

namespace lida {

namespace {

std::string steps_text(const std::vector<SummaryStep>& steps, std::size_t n) {
  std::string out;
  for (std::size_t i = 0; i < n && i < steps.size(); ++i) {
    const SummaryStep& s = steps[i];
    if (s.kind == SummaryStep::Kind::Key)
      out += (out.empty() ? "" : ".") + s.text;
    else
      out += "[" + s.text + "]";
  }
  return out;
}

std::string key_list(const Json& obj) {
  std::string out;
  for (const auto& [k, v] : obj.items()) out += (out.empty() ? "" : ", ") + k;
  return out;
}


void flatten_into(const Json& v, const std::string& prefix, std::vector<std::pair<std::string, Json>>& out,
                  const std::string& skip_key) {
  if (v.is_object()) {
    for (const auto& [k, x] : v.items()) {
      if (!skip_key.empty() && k == skip_key) continue;
      flatten_into(x, prefix.empty() ? k : prefix + "." + k, out, "");
    }
  } else if (v.is_array()) {
    std::set<std::string> seen;
    for (const auto& e : v) {
      if (!e.is_object()) continue;
      for (const char* key : {"label", "name"}) {
        auto it = e.find(key);
        if (it == e.end() || !it->is_string()) continue;
        const std::string label = it->get<std::string>();
        if (seen.insert(label).second && label.find(']') == std::string::npos)
          flatten_into(e, prefix + "[" + label + "]", out, key);
        break;
      }
    }
  } else if (!prefix.empty()) {
    out.emplace_back(prefix, v);
  }
}

}  // namespace

const Json* summary_element(const Json& list, const std::string& label) {
  for (const auto& e : list) {
    if (!e.is_object()) continue;
    for (const char* key : {"label", "name"}) {
      auto it = e.find(key);
      if (it != e.end() && it->is_string() && it->get<std::string>() == label) return &e;
    }
  }
  return nullptr;
}

// "" when `path` names a value of summaries shaped like `shape`, or when that depends on the
// data (a list element, a value that is null without data); otherwise what is wrong.
std::string check_summary_path(const Json& shape, const std::string& path) {
  std::vector<SummaryStep> steps;
  std::string why;
  if (!parse_summary_path(path, steps, why)) return why;
  const Json* cur = &shape;
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const SummaryStep& s = steps[i];
    const std::string here = i == 0 ? std::string("summary.json") : "'" + steps_text(steps, i) + "'";
    if (cur->is_null()) return {};
    if (s.kind == SummaryStep::Kind::Key) {
      if (cur->is_array()) return here + " is a list: name an element as [i] or [label]";
      if (!cur->is_object()) return here + " is a value (" + cur->dump() + "), it has no key '" + s.text + "'";
      auto it = cur->find(s.text);
      if (it == cur->end()) {
        std::vector<std::string> keys;
        for (const auto& [k, v] : cur->items()) keys.push_back(k);
        std::string msg = "unknown summary path '" + path + "': " + here + " has no key '" + s.text + "'";
        const std::string hint = did_you_mean(s.text, keys);
        msg += hint.empty() ? " (it has: " + key_list(*cur) + ")" : " (" + hint + ")";
        return msg;
      }
      cur = &*it;
    } else {
      if (cur->is_object()) return here + " is a map, not a list: name one of its keys (" + key_list(*cur) + ")";
      if (!cur->is_array()) return here + " is a value (" + cur->dump() + "), not a list";
      const Json* next = nullptr;
      if (s.kind == SummaryStep::Kind::Index) {
        if (s.index < cur->size()) next = &(*cur)[s.index];
      } else {
        next = summary_element(*cur, s.text);
      }
      if (next == nullptr) return {};  // the list's elements may come with the data
      cur = next;
    }
  }
  if (cur->is_object())
    return "'" + path + "' is a map in summary.json, not a value: name one of its keys (" + key_list(*cur) + ")";
  if (cur->is_array()) return "'" + path + "' is a list in summary.json, not a value: name an element as [i] or [label]";
  return {};
}

bool parse_summary_path(const std::string& path, std::vector<SummaryStep>& steps, std::string& error) {
  steps.clear();
  auto fail = [&](const std::string& why) {
    error = "cannot read the summary path '" + path + "': " + why +
            " (expected keys separated by dots, [i] or [label] for a list element, e.g. conditions[eta=1].peak_bias_m)";
    return false;
  };
  if (path.empty()) return fail("it is empty");
  std::size_t i = 0;
  bool expect_key = true;  // at the start and after a dot
  while (i < path.size()) {
    if (path[i] == '[') {
      const std::size_t close = path.find(']', i + 1);
      if (close == std::string::npos) return fail("a '[' without its ']'");
      const std::string inner = path.substr(i + 1, close - i - 1);
      if (inner.empty()) return fail("an empty []");
      SummaryStep s;
      if (inner.find_first_not_of("0123456789") == std::string::npos && inner.size() < 19) {
        s.kind = SummaryStep::Kind::Index;
        s.index = static_cast<std::size_t>(std::stoull(inner));
      } else {
        s.kind = SummaryStep::Kind::Label;
      }
      s.text = inner;
      steps.push_back(std::move(s));
      i = close + 1;
      expect_key = false;
      if (i < path.size()) {
        if (path[i] == '.') {
          ++i;
          expect_key = true;
          if (i == path.size()) return fail("it ends with a dot");
        } else if (path[i] != '[') {
          return fail("expected '.' or '[' after ']'");
        }
      }
      continue;
    }
    if (!expect_key) return fail("expected '.' or '['");
    const std::size_t end = path.find_first_of(".[", i);
    const std::string key = path.substr(i, end == std::string::npos ? std::string::npos : end - i);
    if (key.empty()) return fail("an empty key");
    if (key.find(']') != std::string::npos) return fail("a ']' without its '['");
    steps.push_back(SummaryStep{SummaryStep::Kind::Key, key, 0});
    i = end == std::string::npos ? path.size() : end;
    expect_key = false;
    if (i < path.size() && path[i] == '.') {
      ++i;
      expect_key = true;
      if (i == path.size()) return fail("it ends with a dot");
    }
  }
  return true;
}

Json summary_value(const Json& summary, const std::string& path) {
  std::vector<SummaryStep> steps;
  std::string why;
  if (!parse_summary_path(path, steps, why)) return Json();
  const Json* cur = &summary;
  for (const auto& s : steps) {
    if (s.kind == SummaryStep::Kind::Key) {
      if (!cur->is_object()) return Json();
      auto it = cur->find(s.text);
      if (it == cur->end()) return Json();
      cur = &*it;
    } else {
      if (!cur->is_array()) return Json();
      const Json* next = s.kind == SummaryStep::Kind::Index ? (s.index < cur->size() ? &(*cur)[s.index] : nullptr)
                                                            : summary_element(*cur, s.text);
      if (next == nullptr) return Json();
      cur = next;
    }
  }
  return *cur;
}

namespace {

enum class CheckStatus { kPass, kFail, kSkipped };

std::optional<CheckStatus> status_word(const Json& w) {
  if (!w.is_string()) return std::nullopt;
  const std::string& s = w.get_ref<const std::string&>();
  if (s == "pass") return CheckStatus::kPass;
  if (s == "fail") return CheckStatus::kFail;
  if (s == "skipped") return CheckStatus::kSkipped;
  return std::nullopt;
}

// The status of one entry of a summary's `checks`: its `status` word, else its `passed`
// (null: skipped), else the entry itself as a word; none when it is not a check.
std::optional<CheckStatus> check_status(const Json& c) {
  if (!c.is_object()) return status_word(c);
  if (auto it = c.find("status"); it != c.end())
    if (auto st = status_word(*it)) return st;
  if (auto it = c.find("passed"); it != c.end()) {
    if (it->is_boolean()) return it->get<bool>() ? CheckStatus::kPass : CheckStatus::kFail;
    if (it->is_null()) return CheckStatus::kSkipped;
  }
  return std::nullopt;
}

}  // namespace

bool tally_checks(const Json& summary, std::vector<CheckTally>& tallies) {
  if (!summary.is_object()) return false;
  auto checks = summary.find("checks");
  if (checks == summary.end() || !checks->is_object()) return false;
  bool any = false;
  for (const auto& [name, c] : checks->items()) {
    const std::optional<CheckStatus> st = check_status(c);
    if (!st) continue;
    any = true;
    auto it = std::find_if(tallies.begin(), tallies.end(), [&key = name](const CheckTally& t) { return t.name == key; });
    if (it == tallies.end()) {
      tallies.push_back(CheckTally{});
      tallies.back().name = name;
      it = std::prev(tallies.end());
    }
    ++it->points;
    if (*st == CheckStatus::kPass) ++it->passed;
    if (*st == CheckStatus::kFail) ++it->failed;
    if (*st == CheckStatus::kSkipped) ++it->skipped;
    if (c.is_object())
      if (auto m = c.find("margin"); m != c.end() && m->is_number()) {
        const double v = m->get<double>();
        if (!it->min_margin || v < *it->min_margin) it->min_margin = v;
      }
  }
  return any;
}

const std::vector<std::string>& check_columns() {
  static const std::vector<std::string> columns{"check", "points", "passed", "failed", "skipped", "pass_rate", "min_margin"};
  return columns;
}

std::vector<Json> check_rows(const std::vector<CheckTally>& tallies) {
  std::vector<Json> rows;
  for (const auto& t : tallies) {
    Json row = Json::object();
    row["check"] = t.name;
    row["points"] = t.points;
    row["passed"] = t.passed;
    row["failed"] = t.failed;
    row["skipped"] = t.skipped;
    const std::size_t decided = t.passed + t.failed;
    row["pass_rate"] = decided == 0 ? Json() : Json(static_cast<double>(t.passed) / static_cast<double>(decided));
    row["min_margin"] = t.min_margin ? Json(*t.min_margin) : Json();
    rows.push_back(std::move(row));
  }
  return rows;
}

std::string check_line(const CheckTally& t) {
  std::string line = t.name + " passed " + std::to_string(t.passed) + "/" + std::to_string(t.passed + t.failed);
  std::vector<std::string> notes;
  if (t.skipped > 0) notes.push_back(std::to_string(t.skipped) + " skipped");
  if (t.min_margin) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3g", *t.min_margin);
    notes.push_back(std::string("min margin ") + buf);
  }
  for (std::size_t i = 0; i < notes.size(); ++i) line += (i == 0 ? " (" : ", ") + notes[i];
  if (!notes.empty()) line += ")";
  return line;
}

std::vector<std::pair<std::string, Json>> flatten_summary(const Json& summary) {
  std::vector<std::pair<std::string, Json>> out;
  if (summary.is_object()) flatten_into(summary, "", out, "");
  return out;
}

}  // namespace lida
