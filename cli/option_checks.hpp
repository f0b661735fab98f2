#pragma once

// Checks for command-line option values, run on the text before CLI11 converts it (so an
// integer too large for its type is refused rather than clamped). CLI11 puts the option's
// name in front of the message: "--tasks: expected an integer from 1 to 1000000, got 0".

#include <cstdint>
#include <limits>

#include <CLI/CLI.hpp>

namespace lida::cli {

// A whole decimal number in [lo, hi].
CLI::Validator integer_in(std::int64_t lo, std::int64_t hi = std::numeric_limits<std::int64_t>::max());

// A finite number (no nan, no inf) of at least `lo`.
CLI::Validator finite_number_from(double lo);

// A --log value: LEVEL, or LOGGER=LEVEL (lida/logging.hpp).
CLI::Validator log_option();

// A non-empty path.
CLI::Validator non_empty_path();

}  // namespace lida::cli
