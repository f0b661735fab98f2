#include "option_checks.hpp"

#include <charconv>
#include <cmath>
#include <string>

#include <lida/format.hpp>
#include <lida/logging.hpp>

namespace lida::cli {

CLI::Validator integer_in(std::int64_t lo, std::int64_t hi) {
  const std::string range = "an integer from " + std::to_string(lo) + " to " + std::to_string(hi);
  return CLI::Validator(
      [lo, hi, range](std::string& text) -> std::string {
        std::int64_t v = 0;
        const char* end = text.data() + text.size();
        const auto [ptr, ec] = std::from_chars(text.data(), end, v);
        if (ec != std::errc() || ptr != end || text.empty() || v < lo || v > hi)
          return "expected " + range + ", got " + (text.empty() ? "nothing" : text);
        return std::string();
      },
      "INT from " + std::to_string(lo) + " to " + std::to_string(hi));
}

CLI::Validator finite_number_from(double lo) {
  const std::string what = "a finite number of at least " + format_number(lo);
  return CLI::Validator(
      [lo, what](std::string& text) -> std::string {
        double v = 0.0;
        const char* end = text.data() + text.size();
        const auto [ptr, ec] = std::from_chars(text.data(), end, v);
        if (text.empty() || ec != std::errc() || ptr != end || !std::isfinite(v) || v < lo)
          return "expected " + what + ", got " + (text.empty() ? "nothing" : text);
        return std::string();
      },
      "NUMBER >= " + format_number(lo));
}

CLI::Validator log_option() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        LogOptions ignored;
        const std::string why = add_log_option(ignored, text);
        return why.empty() ? why : text + ": " + why;
      },
      "LEVEL or lida.<module>=LEVEL");
}

CLI::Validator non_empty_path() {
  return CLI::Validator(
      [](std::string& text) -> std::string { return text.empty() ? "expected a path, got an empty string" : std::string(); },
      "PATH");
}

}  // namespace lida::cli
