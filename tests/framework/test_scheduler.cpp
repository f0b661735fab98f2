#include <atomic>
#include <cstdlib>
#include <new>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include <lida/task_manager.hpp>

// Counts heap allocations, to show that a steady-state tick allocates nothing. AddressSanitizer
// replaces the allocation functions itself, so its build leaves this test out; the regular
// build runs it. GCC says so with __SANITIZE_ADDRESS__, clang 14 only with __has_feature.
#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#define LIDA_TEST_ASAN 1
#endif
#endif
#if !defined(__SANITIZE_ADDRESS__) && !defined(LIDA_TEST_ASAN)
#define LIDA_COUNT_ALLOCATIONS 1
namespace {
std::atomic<long> g_allocations{0};
}
void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#endif

using lida::Task;
using lida::TaskManager;
using lida::TaskStatus;

namespace {

// Appends "<name>@<tick>" to a shared log on each run.
class Recorder : public Task {
 public:
  Recorder(std::string name, std::int64_t period, int phase, std::vector<std::string>& log)
      : Task(period, phase), name_(std::move(name)), log_(log) {}
  void run(std::int64_t tick) override { log_.push_back(name_ + "@" + std::to_string(tick)); }

 private:
  std::string name_;
  std::vector<std::string>& log_;
};

class Counter : public Task {
 public:
  Counter(std::int64_t period, long& n) : Task(period), n_(n) {}
  void run(std::int64_t) override { ++n_; }

 private:
  long& n_;
};

template <class F>
class Lambda : public Task {
 public:
  Lambda(std::int64_t period, F f) : Task(period), f_(std::move(f)) {}
  void run(std::int64_t tick) override { f_(*this, tick); }

 private:
  F f_;
};
template <class F>
std::unique_ptr<Task> lambda_task(std::int64_t period, F f) {
  return std::make_unique<Lambda<F>>(period, std::move(f));
}

}  // namespace

TEST_CASE("tasks due on one tick run by phase, then in creation order", "[scheduler]") {
  TaskManager tm;
  std::vector<std::string> log;
  tm.add(std::make_unique<Recorder>("late-phase", 1, 70, log));
  tm.add(std::make_unique<Recorder>("b", 1, 10, log));
  tm.add(std::make_unique<Recorder>("c", 2, 10, log));
  tm.add(std::make_unique<Recorder>("first-phase", 1, 0, log));
  tm.tick();
  tm.tick();
  CHECK(log == std::vector<std::string>{"first-phase@1", "b@1", "late-phase@1", "first-phase@2", "b@2", "c@2",
                                        "late-phase@2"});
}

TEST_CASE("a task first runs ticks_per_run ticks after it is added, or after an explicit delay", "[scheduler]") {
  TaskManager tm;
  std::vector<std::string> log;
  tm.add(std::make_unique<Recorder>("p3", 3, 50, log));
  tm.add(std::make_unique<Recorder>("d1", 3, 50, log), 1);
  for (int i = 0; i < 7; ++i) tm.tick();
  CHECK(log == std::vector<std::string>{"d1@1", "p3@3", "d1@4", "p3@6", "d1@7"});
}

TEST_CASE("periods longer than the wheel are kept in order", "[scheduler]") {
  TaskManager tm;
  std::vector<std::string> log;
  tm.add(std::make_unique<Recorder>("long", 1000, 50, log));
  tm.add(std::make_unique<Recorder>("longer", 1000, 40, log));
  tm.add(std::make_unique<Recorder>("wheel", 300, 50, log));
  for (int i = 0; i < 2000; ++i) tm.tick();
  CHECK(log == std::vector<std::string>{"wheel@300", "wheel@600", "wheel@900", "longer@1000", "long@1000",
                                        "wheel@1200", "wheel@1500", "wheel@1800", "longer@2000", "long@2000"});
}

TEST_CASE("finished, finished-with-results and cancelled tasks leave the manager", "[scheduler]") {
  TaskManager tm;
  std::vector<std::pair<std::string, TaskStatus>> ended;
  tm.on_task_end([&](Task& t) { ended.emplace_back(t.name(), t.status()); });
  int a = 0, b = 0, c = 0;
  auto* ta = tm.add(lambda_task(1, [&](Task& t, std::int64_t) {
    if (++a == 3) t.finish();
  }));
  ta->set_name("a");
  auto* tb = tm.add(lambda_task(2, [&](Task& t, std::int64_t) {
    ++b;
    t.finish_with_results();
  }));
  tb->set_name("b");
  auto* tc = tm.add(lambda_task(1, [&](Task&, std::int64_t) { ++c; }));
  tc->set_name("c");
  REQUIRE(tm.live_tasks() == 3);
  for (int i = 0; i < 4; ++i) tm.tick();
  tm.cancel(tc);
  for (int i = 0; i < 4; ++i) tm.tick();
  CHECK(a == 3);
  CHECK(b == 1);
  CHECK(c == 4);
  CHECK(tm.live_tasks() == 0);
  REQUIRE(ended.size() == 3);
  CHECK(ended[0] == std::make_pair(std::string("b"), TaskStatus::FinishedWithResults));
  CHECK(ended[1] == std::make_pair(std::string("a"), TaskStatus::Finished));
  CHECK(ended[2] == std::make_pair(std::string("c"), TaskStatus::Cancelled));
}

TEST_CASE("a task can change its next delay once, then its period applies again", "[scheduler]") {
  TaskManager tm;
  std::vector<std::int64_t> ticks;
  tm.add(lambda_task(2, [&](Task& t, std::int64_t tick) {
    ticks.push_back(tick);
    if (tick == 2) t.set_next_delay(7);
  }));
  for (int i = 0; i < 14; ++i) tm.tick();
  CHECK(ticks == std::vector<std::int64_t>{2, 9, 11, 13});
}

TEST_CASE("a task may cancel another due on the same tick, and itself", "[scheduler]") {
  TaskManager tm;
  int victim_runs = 0, self_runs = 0;
  Task* victim = nullptr;
  tm.add(lambda_task(1, [&](Task&, std::int64_t) {
    tm.cancel(victim);
    victim = nullptr;
  }));
  victim = tm.add(lambda_task(1, [&](Task&, std::int64_t) { ++victim_runs; }));
  Task* self = nullptr;
  self = tm.add(lambda_task(1, [&](Task&, std::int64_t) {
    ++self_runs;
    tm.cancel(self);
  }));
  for (int i = 0; i < 3; ++i) tm.tick();
  CHECK(victim_runs == 0);
  CHECK(self_runs == 1);
  CHECK(tm.live_tasks() == 1);
}

TEST_CASE("tasks spawned during a run start on a later tick, in a new phase too", "[scheduler]") {
  TaskManager tm;
  std::vector<std::string> log;
  tm.add(lambda_task(1, [&](Task& t, std::int64_t tick) {
    if (tick == 1) tm.add(std::make_unique<Recorder>("spawned-early-phase", 1, 5, log));
    log.push_back("spawner@" + std::to_string(tick));
    if (tick == 3) t.finish();
  }));
  for (int i = 0; i < 3; ++i) tm.tick();
  CHECK(log == std::vector<std::string>{"spawner@1", "spawned-early-phase@2", "spawner@2", "spawned-early-phase@3",
                                        "spawner@3"});
}

TEST_CASE("many finished tasks are compacted away without changing the order", "[scheduler]") {
  TaskManager tm;
  std::vector<std::string> log;
  for (int i = 0; i < 300; ++i)
    tm.add(lambda_task(1, [](Task& t, std::int64_t) { t.finish(); }));
  tm.add(std::make_unique<Recorder>("x", 1, 50, log));
  tm.add(std::make_unique<Recorder>("y", 1, 50, log));
  tm.tick();  // the 300 finish; compaction renumbers x and y
  tm.add(std::make_unique<Recorder>("z", 1, 50, log));
  tm.tick();
  CHECK(tm.live_tasks() == 3);
  CHECK(log == std::vector<std::string>{"x@1", "y@1", "x@2", "y@2", "z@2"});
}

TEST_CASE("jittered periods come from the seeded generator: same seed, same runs", "[scheduler]") {
  auto trace = [](std::uint64_t seed) {
    TaskManager tm(seed);
    std::vector<std::string> log;
    for (int i = 0; i < 5; ++i) {
      auto t = std::make_unique<Recorder>("t" + std::to_string(i), 10, 50, log);
      t->set_jitter(0.3);
      tm.add(std::move(t));
    }
    for (int i = 0; i < 500; ++i) tm.tick();
    return log;
  };
  const auto a = trace(1), b = trace(1), c = trace(2);
  CHECK(a == b);
  CHECK(a != c);
  // ±30 % around 10 ticks: 500 ticks give between 500/13 and 500/7 runs per task.
  CHECK(a.size() >= 5 * 38);
  CHECK(a.size() <= 5 * 72);
}

#if defined(LIDA_COUNT_ALLOCATIONS)
TEST_CASE("a steady-state tick allocates nothing", "[scheduler]") {
  TaskManager tm;
  long n = 0;
  static constexpr std::int64_t periods[] = {1, 5, 5, 10, 15, 50};
  for (int i = 0; i < 1000; ++i) tm.add(std::make_unique<Counter>(periods[i % 6], n));
  for (int i = 0; i < 300; ++i) tm.tick();  // warm-up: every period has come round
  const long before = g_allocations.load();
  for (int i = 0; i < 3000; ++i) tm.tick();
  CHECK(g_allocations.load() - before == 0);
  // 3000 ticks × Σ 1000/6 × (1 + 1/5 + 1/5 + 1/10 + 1/15 + 1/50) runs.
  CHECK(n > 0);
}
#endif

TEST_CASE("the benchmark workload runs the expected number of tasks", "[scheduler]") {
  TaskManager tm;
  long n = 0;
  static constexpr std::int64_t periods[] = {1, 5, 5, 10, 15, 50};
  for (int i = 0; i < 6; ++i) tm.add(std::make_unique<Counter>(periods[i], n));
  for (int i = 0; i < 150; ++i) tm.tick();
  CHECK(n == 150 + 30 + 30 + 15 + 10 + 3);
  CHECK(tm.total_runs() == 238u);
}

TEST_CASE("clear removes every task and restarts the clock", "[scheduler]") {
  TaskManager tm;
  long n = 0;
  tm.add(std::make_unique<Counter>(1, n));
  tm.tick();
  tm.clear();
  CHECK(tm.current_tick() == 0);
  CHECK(tm.live_tasks() == 0);
  tm.tick();
  CHECK(n == 1);
}
