#pragma once

// What the translation units of the dong2015 protocol share and nothing else needs: the names of
// the experiments as they appear in the tables, reading a field of a table row, and the number
// formats of the details and the report. The jobs themselves pass the plain structs of
// lida/protocols/dong2015.hpp between them (trials.cpp records rows, analysis.cpp aggregates
// them, checks.cpp judges the figures, outputs.cpp writes them).

#include <optional>
#include <string>

#include <lida/events.hpp>
#include <lida/format.hpp>

namespace lida::dong2015 {

// The `experiment` field of the rows and the condition labels.
inline constexpr const char* kExp1 = "exp1";
inline constexpr const char* kExp2 = "exp2";
inline constexpr const char* kExp2Control = "exp2_control";

// The row's `experiment` (nullptr when it has none or it is not a string).
inline const std::string* experiment_of(const Json& row) {
  auto e = row.find("experiment");
  return e == row.end() ? nullptr : e->get_ptr<const std::string*>();
}

// A number field of a row, or nothing when it is absent or null.
inline std::optional<double> number_of(const Json& row, const char* key) {
  auto it = row.find(key);
  if (it == row.end() || !it->is_number()) return std::nullopt;
  return it->get<double>();
}

inline std::string num(double v) { return format_number(v); }

inline std::string fixed(double v, int digits) { return format_fixed(v, digits); }

inline std::string mm(double m) { return format_fixed(m * 1e3, 2) + " mm"; }

inline std::string mm3(double m) { return format_fixed(m * 1e3, 3) + " mm"; }

inline std::string percent(double share) { return fixed(share * 100.0, 1) + " %"; }

}  // namespace lida::dong2015
