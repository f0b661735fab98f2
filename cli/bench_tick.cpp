#include <chrono>
#include <memory>

#include <lida/sdm/sdm.hpp>
#include <lida/task_manager.hpp>

#include "commands.hpp"

namespace lida::cli {
namespace {
class CounterTask final : public Task {
 public:
  CounterTask(std::int64_t period, std::uint64_t& counter) : Task(period), counter_(counter) {}
  void run(std::int64_t) override { ++counter_; }

 private:
  std::uint64_t& counter_;
};
}  // namespace

TickBenchResult bench_tick(std::int64_t tasks, std::int64_t ticks) {
  static constexpr std::int64_t kPeriods[] = {1, 5, 5, 10, 15, 50};
  TaskManager tm(0);
  std::uint64_t counter = 0;
  for (std::int64_t i = 0; i < tasks; ++i) tm.add(std::make_unique<CounterTask>(kPeriods[i % 6], counter));
  const auto t0 = std::chrono::steady_clock::now();
  for (std::int64_t t = 0; t < ticks; ++t) tm.tick();
  const auto t1 = std::chrono::steady_clock::now();
  TickBenchResult r;
  r.tasks = tasks;
  r.ticks = ticks;
  r.task_runs = counter;
  r.seconds = std::chrono::duration<double>(t1 - t0).count();
  return r;
}

SdmBenchResult bench_sdm(std::int64_t locations, std::int64_t bits, std::int64_t ops) {
  const auto n = static_cast<std::size_t>(bits);
  sdm::Memory mem(sdm::Config{static_cast<std::size_t>(locations), n, n, n * 451 / 1000, 1});
  sdm::SplitMix64 rng(2);
  std::vector<sdm::BitVector> words;
  for (std::int64_t i = 0; i < ops; ++i) words.push_back(sdm::BitVector::random(n, rng));
  std::size_t active = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (const auto& w : words) active += mem.write(w);
  const auto t1 = std::chrono::steady_clock::now();
  std::size_t read_active = 0;
  for (const auto& w : words) read_active += mem.read(w).active;
  const auto t2 = std::chrono::steady_clock::now();
  SdmBenchResult r;
  r.locations = locations;
  r.bits = bits;
  r.ops = ops;
  r.write_seconds = std::chrono::duration<double>(t1 - t0).count();
  r.read_seconds = std::chrono::duration<double>(t2 - t1).count();
  r.mean_active = static_cast<double>(active) / static_cast<double>(ops);
  (void)read_active;
  return r;
}

}  // namespace lida::cli
