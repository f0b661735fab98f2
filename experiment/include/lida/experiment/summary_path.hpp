#pragma once

// Reading a protocol's summary (summary.json): values by path, every scalar flattened, and
// the tally of its checks over several summaries (a sweep's points).

#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "lida/events.hpp"

namespace lida {

// A summary path: keys separated by dots, `[i]` a list element by index, `[text]` the element
// of a list of maps whose `label` (or `name`) is text: `fig2.peak_error_m`,
// `conditions[eta=1].peak_bias_m`, `fig3.curves[(a) 90 %].mean_error_m`.
struct SummaryStep {
  enum class Kind { Key, Index, Label };
  Kind kind = Kind::Key;
  std::string text;  // the key or the label
  std::size_t index = 0;
};
// Splits a summary path; false (with `error` set) when it cannot be read.
bool parse_summary_path(const std::string& path, std::vector<SummaryStep>& steps, std::string& error);
// The element of a list of maps whose `label` (or `name`) is `label`; nullptr if none.
const Json* summary_element(const Json& list, const std::string& label);
// "" when `path` names a value of summaries shaped like `shape` (what a protocol writes for no
// data), or when that depends on the data (a list element, a value that is null without data);
// otherwise what is wrong, with a suggestion.
std::string check_summary_path(const Json& shape, const std::string& path);
// The value at `path` in a summary; null when it is not there.
Json summary_value(const Json& summary, const std::string& path);
// Every scalar (number, bool, string, null) of a summary with its path: maps are flattened
// with dots; the maps in a list are included as `[label]` when they have a string `label` or
// `name` (that key itself left out); other lists (bins, raw series) are left out.
std::vector<std::pair<std::string, Json>> flatten_summary(const Json& summary);

// The checks of a summary's `checks` object tallied over the points (checks.csv): each entry
// whose status can be read ({"status": "pass"|"fail"|"skipped", "margin": …} as dong2015
// writes them, {"passed": true|false|null} as wolpert1995 does, or the word alone) counts for
// the points that have it; other entries are not checks and are left out.
struct CheckTally {
  std::string name;
  std::size_t points = 0;  // the points whose summary has this check
  std::size_t passed = 0;
  std::size_t failed = 0;
  std::size_t skipped = 0;
  std::optional<double> min_margin;  // the smallest margin over the points; none without one
};
// Adds one point's summary to `tallies` (new checks at the end); false when it has no check.
bool tally_checks(const Json& summary, std::vector<CheckTally>& tallies);
// The columns and rows of checks.csv: check, points, passed, failed, skipped, pass_rate
// (passed / (passed + failed), null when both are 0) and min_margin (null without a margin).
const std::vector<std::string>& check_columns();
std::vector<Json> check_rows(const std::vector<CheckTally>& tallies);
// "fig3_peak_order passed 7/10 (1 skipped, min margin -0.004)", margins to 3 significant digits.
std::string check_line(const CheckTally& tally);

}  // namespace lida
