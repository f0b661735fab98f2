#include <chrono>

#include <catch2/catch.hpp>

#include <lida/codelet.hpp>

#include <lida/agent.hpp>
#include <lida/config.hpp>
#include <lida/plugin.hpp>

#include "support.hpp"

using Catch::Matchers::Contains;

namespace {

// Counts its decays and its task's runs.
class Probe final : public lida::Module {
 public:
  void decay(std::int64_t ticks) override { decays += ticks; }
  void reset() override { decays = 0; runs = 0; }
  std::string summary() const override { return "decays=" + std::to_string(decays); }
  std::int64_t decays = 0;
  std::int64_t runs = 0;
};

class ProbeTask final : public lida::Task {
 public:
  explicit ProbeTask(Probe& p) : probe_(p) {}
  void run(std::int64_t) override {
    ++probe_.runs;
    probe_.ctx().emit("probe_run", [&](lida::Json& d) { d["runs"] = probe_.runs; });
  }

 private:
  Probe& probe_;
};

// Spawns a codelet at start; the codelet finishes after three runs.
class Spawner final : public lida::Module {
 public:
  class Tick final : public lida::Codelet {
   public:
    explicit Tick(Spawner& s) : lida::Codelet(2, lida::phase::kAttend), s_(s) {}
    void run(std::int64_t tick) override {
      s_.ran_at.push_back(tick);
      s_.name = name();
      if (s_.ran_at.size() == 3) finish();
    }

   private:
    Spawner& s_;
  };
  void start() override {
    auto c = std::make_unique<Tick>(*this);
    c->set_base_level_activation(0.4);
    codelet = ctx().spawn(std::move(c));
  }
  void reset() override { ran_at.clear(); }
  lida::Task* codelet = nullptr;
  std::vector<std::int64_t> ran_at;
  std::string name;
};

lida::Registry test_registry() {
  lida::Registry reg = lida::test::demo_registry();
  reg.add_module(lida::ManifestBuilder("test.probe", lida::TypeKind::Module, "counts decays").provides("test.probe"),
                 [] { return std::make_unique<Probe>(); });
  reg.add_task(lida::ManifestBuilder("test.probe_run", lida::TypeKind::Task, "counts runs").module_interface("test.probe"),
               [](const lida::TaskArgs& a) { return std::make_unique<ProbeTask>(dynamic_cast<Probe&>(a.module)); });
  reg.add_module(lida::ManifestBuilder("test.spawner", lida::TypeKind::Module, "spawns a codelet"),
                 [] { return std::make_unique<Spawner>(); });
  return reg;
}

lida::AgentConfig demo_config(lida::Registry& reg, std::vector<lida::Override> ovs = {}) {
  return lida::load_agent_config(lida::test::source_path("config/agents/plugin_demo.yaml"), ovs, reg);
}

std::vector<double> truth_of(const lida::Agent& a) {
  std::vector<double> t;
  a.world()->truth(t);
  return t;
}

}  // namespace

TEST_CASE("every module decays on every tick, also on ticks without tasks", "[agent]") {
  auto reg = test_registry();
  auto cfg = lida::parse_agent_config(R"(modules:
  - name: probe
    type: test.probe
tasks:
  - type: test.probe_run
    module: probe
    ticks_per_run: 50
)",
                                      "probe.yaml", {}, reg);
  lida::Agent agent(cfg, reg);
  agent.run_ticks(120);
  auto* p = dynamic_cast<Probe*>(agent.module("probe"));
  REQUIRE(p != nullptr);
  CHECK(p->decays == 120);
  CHECK(p->runs == 2);
}

TEST_CASE("two agents in one process keep their own clocks, tasks and random streams", "[agent]") {
  auto reg = lida::test::demo_registry();
  auto cfg = demo_config(reg);
  lida::Agent reference(cfg, reg);
  reference.run_ticks(100);

  lida::Agent a(cfg, reg), b(cfg, reg);
  for (int i = 0; i < 100; ++i) {
    a.tick();
    if (i % 3 == 0) b.tick();
  }
  CHECK(a.current_tick() == 100);
  CHECK(b.current_tick() == 34);
  CHECK(truth_of(a) == truth_of(reference));
  b.run_ticks(66);
  CHECK(truth_of(b) == truth_of(reference));
}

TEST_CASE("run controls: N ticks, until a predicate, until the next event of a kind", "[agent]") {
  auto reg = lida::test::demo_registry();
  auto cfg = demo_config(reg);
  lida::Agent agent(cfg, reg);
  CHECK(agent.run_until_event("decision", 1000));
  CHECK(agent.current_tick() == 10);  // the pilot decides every 10 ticks, after the first sample
  CHECK(agent.current_cycle() == 1);  // demo.yaml: a decision starts a cycle
  CHECK(agent.run_until_event("decision", 1000));
  CHECK(agent.current_tick() == 20);
  CHECK_FALSE(agent.run_until_event("no-such-event", 25));
  CHECK(agent.current_tick() == 45);
  const auto ran = agent.run_until([&] { return agent.world()->truth_value("position") > 0.5; }, 10000);
  CHECK(ran > 0);
  CHECK(agent.world()->truth_value("position") > 0.5);
}

TEST_CASE("reset_trial returns to tick 0 and replays the same run", "[agent]") {
  auto reg = lida::test::demo_registry();
  auto cfg = demo_config(reg);
  lida::Agent agent(cfg, reg);
  agent.run_ticks(150);
  const auto first = truth_of(agent);
  agent.reset_trial(lida::TrialSettings{cfg.seed, {}});
  CHECK(agent.current_tick() == 0);
  CHECK(agent.current_cycle() == 0);
  CHECK(agent.tasks().live_tasks() == 3);
  agent.run_ticks(150);
  CHECK(truth_of(agent) == first);
}

TEST_CASE("a module's own checks fail the agent before anything runs", "[agent]") {
  auto reg = lida::test::demo_registry();
  auto cfg = lida::parse_agent_config("modules:\n  - name: senses\n    type: demo.senses\n", "noworld.yaml", {}, reg);
  CHECK_THROWS_WITH(lida::Agent(cfg, reg), Contains("module 'senses' needs a world to sense"));
}

TEST_CASE("events carry the tick and the cycle, which the cycle event advances", "[agent]") {
  struct Collect : lida::EventSink {
    std::vector<lida::Event> events;
    void on_event(const lida::Event& e) override { events.push_back(e); }
  } sink;
  auto reg = lida::test::demo_registry();
  auto cfg = demo_config(reg);
  lida::Agent agent(cfg, reg);
  agent.add_sink(&sink);
  agent.run_ticks(30);
  std::vector<std::pair<std::int64_t, std::int64_t>> decisions;
  for (const auto& e : sink.events)
    if (e.kind == "decision") decisions.emplace_back(e.tick, e.cycle);
  CHECK(decisions == std::vector<std::pair<std::int64_t, std::int64_t>>{{10, 1}, {20, 2}, {30, 3}});
  // The trace line the sink got when it was added, then the start.
  REQUIRE(sink.events.size() >= 2);
  CHECK(sink.events[0].kind == "trace");
  CHECK(sink.events[1].kind == "start");
}

TEST_CASE("a sink gets only the event kinds it wants, with the same data", "[agent]") {
  struct Collect : lida::EventSink {
    std::vector<lida::Event> events;
    void on_event(const lida::Event& e) override { events.push_back(e); }
  } all;
  struct Decisions : Collect {
    bool wants(const std::string& kind) const override { return kind == "decision"; }
  } decisions;
  auto reg = lida::test::demo_registry();
  auto cfg = demo_config(reg);
  lida::Agent agent(cfg, reg);
  agent.add_sink(&decisions);
  agent.add_sink(&all);
  agent.run_ticks(30);
  std::vector<std::string> expected;
  for (const auto& e : all.events)
    if (e.kind == "decision") expected.push_back(std::to_string(e.tick) + " " + e.data.dump());
  std::vector<std::string> got;
  for (const auto& e : decisions.events) got.push_back(std::to_string(e.tick) + " " + e.data.dump());
  CHECK(expected.size() == 3);
  CHECK(got == expected);
  CHECK(all.events.size() > decisions.events.size());
  // Alone, the filtering sink still sees the decisions, and the cycle count does not depend on sinks.
  lida::Agent alone(cfg, reg);
  Decisions only;
  alone.add_sink(&only);
  alone.run_ticks(30);
  REQUIRE(only.events.size() == 3);
  CHECK(only.events.back().cycle == 3);
}

TEST_CASE("modules spawn codelets that the agent's task manager runs", "[agent]") {
  auto reg = test_registry();
  auto cfg = lida::parse_agent_config("modules:\n  - name: s\n    type: test.spawner\n", "spawn.yaml", {}, reg);
  lida::Agent agent(cfg, reg);
  agent.run_ticks(10);
  auto* s = dynamic_cast<Spawner*>(agent.module("s"));
  CHECK(s->ran_at == std::vector<std::int64_t>{2, 4, 6});
  CHECK(agent.tasks().live_tasks() == 0);
  CHECK(s->name == "s");  // spawned tasks are named after their module
}

TEST_CASE("a real-time factor paces ticks to wall time", "[agent]") {
  auto reg = lida::test::demo_registry();
  auto cfg = demo_config(reg, {lida::parse_override("ticks.duration_s=0.01")});
  lida::Agent agent(cfg, reg);
  agent.set_real_time_factor(2.0);  // 0.01 s ticks at twice real time: 5 ms each
  const auto t0 = std::chrono::steady_clock::now();
  agent.run_ticks(20);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  CHECK(s >= 0.095);  // a lower bound only: pacing never runs ahead of the clock
}
