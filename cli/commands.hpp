#pragma once

#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

namespace lida::cli {

// The whole `lida` command line, with its streams passed in so that tests can drive it.
// Returns the exit code: 0 success, 1 runtime failure, 2 bad configuration or usage.
int run_cli(const std::vector<std::string>& args, std::istream& in, std::ostream& out, std::ostream& err);

struct TickBenchResult {
  std::int64_t tasks = 0;
  std::int64_t ticks = 0;
  std::uint64_t task_runs = 0;
  double seconds = 0.0;
  double ticks_per_s() const { return seconds > 0 ? static_cast<double>(ticks) / seconds : 0.0; }
};

// N trivial tasks whose periods cycle through 1, 5, 5, 10, 15, 50 ticks; each run increments
// a counter. The workload the Java LIDA Framework's TaskManager was measured on.
TickBenchResult bench_tick(std::int64_t tasks, std::int64_t ticks);

struct SdmBenchResult {
  std::int64_t locations = 0, bits = 0, ops = 0;
  double write_seconds = 0.0, read_seconds = 0.0;
  double mean_active = 0.0;  // active locations per write
  double writes_per_s() const { return write_seconds > 0 ? static_cast<double>(ops) / write_seconds : 0.0; }
  double reads_per_s() const { return read_seconds > 0 ? static_cast<double>(ops) / read_seconds : 0.0; }
};

// A sparse distributed memory of `locations` hard locations with `bits`-bit addresses and
// words, and an activation radius of 0.451 × bits (Java LIDA's TEM: 451 of 1000): K
// auto-associative writes of random words, then K reads at random addresses.
SdmBenchResult bench_sdm(std::int64_t locations, std::int64_t bits, std::int64_t ops);

}  // namespace lida::cli
