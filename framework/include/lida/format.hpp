#pragma once

// Numbers as text, in the three forms the framework and the libraries above it write.

#include <string>

namespace lida {

// The shortest decimal text that reads back to exactly `v` ("nan", "inf", "-inf" otherwise):
// result files (CSV, YAML), so that a value read back is the value written.
std::string format_number(double v);

// `v` with exactly `digits` decimals (std::fixed), for reports: format_fixed(1.2345, 2) == "1.23".
std::string format_fixed(double v, int digits);

// `v` with at most 12 significant digits (the stream's default form: 0.1, 1e-06, 2.5e+20, inf):
// for messages, parameter ranges and defaults, where 0.1 must not read 0.10000000000000001.
std::string format_short(double v);

}  // namespace lida
