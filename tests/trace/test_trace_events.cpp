// The events a trace carries besides the modules' own (docs/trace_format.md): the `trace` line
// that opens it, the world's `truth` every tick, every module's `summaries` after each
// broadcast, and the coalitions of each competition in the `broadcast` event.
#include <cstdint>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include <lida/agent.hpp>
#include <lida/config.hpp>
#include <lida/events.hpp>
#include <lida/global_workspace.hpp>
#include <lida/registry.hpp>

namespace {

using lida::Json;

std::unique_ptr<lida::Agent> load_agent(lida::Registry& reg, const std::string& file) {
  auto cfg = lida::load_agent_config(std::string(LIDA_SOURCE_DIR) + "/config/agents/" + file, {}, reg);
  return std::make_unique<lida::Agent>(cfg, reg);
}

// Keeps every event, and checks each `truth` and `summaries` against the agent as it is when
// the event arrives.
struct Checker : lida::EventSink {
  explicit Checker(lida::Agent& a) : agent(a) {}
  lida::Agent& agent;
  std::vector<lida::Event> events;
  std::vector<std::string> mismatches;
  void on_event(const lida::Event& e) override {
    events.push_back(e);
    if (e.kind == "truth") {
      Json expected = Json::object();
      std::vector<double> values;
      agent.world()->truth(values);
      for (std::size_t i = 0; i < values.size(); ++i) expected[agent.world()->truths()[i].name] = values[i];
      if (e.data != expected) mismatches.push_back("truth at tick " + std::to_string(e.tick));
    } else if (e.kind == "summaries") {
      Json expected = Json::object();
      for (const lida::Module* m : agent.modules()) expected[m->name()] = m->summary();
      expected["world"] = agent.world()->summary();
      if (e.data != Json{{"modules", expected}}) mismatches.push_back("summaries at tick " + std::to_string(e.tick));
    }
  }
  std::size_t count(const std::string& kind) const {
    std::size_t n = 0;
    for (const auto& e : events) n += e.kind == kind;
    return n;
  }
};

std::string line(const lida::Event& e) {
  std::ostringstream os;
  lida::TraceWriter w(os);
  w.on_event(e);
  w.close();
  return os.str();
}

}  // namespace

TEST_CASE("a trace opens with its format, version, agent and seed", "[trace]") {
  lida::Registry reg;
  lida::register_builtins(reg);
  auto agent = load_agent(reg, "demo.yaml");
  std::ostringstream os;
  lida::TraceWriter writer(os);
  agent->add_sink(&writer);
  agent->run_ticks(2);
  agent->remove_sink(&writer);
  writer.close();
  const std::string text = os.str();
  CHECK(text.substr(0, text.find('\n') + 1) ==
        R"({"tick":0,"cycle":0,"module":"agent","event":"trace","data":{"format":"lida-trace","version":2,"agent":"demo","seed":42}})"
        "\n");
  CHECK(text.find(R"("event":"trace")", text.find('\n')) == std::string::npos);  // once
}

TEST_CASE("the demo agent's trace: one truth per tick, summaries after each broadcast", "[trace]") {
  lida::Registry reg;
  lida::register_builtins(reg);
  auto agent = load_agent(reg, "demo.yaml");
  Checker sink(*agent);
  agent->add_sink(&sink);
  agent->run_ticks(500);

  CHECK(sink.mismatches.empty());
  CHECK(sink.count("trace") == 1);
  CHECK(sink.events.front().kind == "trace");
  CHECK(sink.count("truth") == 500);
  const std::size_t broadcasts = sink.count("broadcast");
  CHECK(broadcasts >= 8);
  CHECK(sink.count("summaries") == broadcasts);
  std::int64_t tick = 0;
  for (std::size_t i = 0; i < sink.events.size(); ++i) {
    const lida::Event& e = sink.events[i];
    if (e.kind == "truth") CHECK(e.tick == ++tick);
    if (e.kind != "broadcast") continue;
    REQUIRE(i + 1 < sink.events.size());
    const lida::Event& next = sink.events[i + 1];
    CHECK(next.kind == "summaries");
    CHECK(next.module == "agent");
    CHECK(next.tick == e.tick);
    CHECK(next.cycle == e.cycle);
    std::vector<std::string> names;
    for (const auto& [name, text] : next.data.at("modules").items()) names.push_back(name);
    CHECK(names == std::vector<std::string>{"sensory_memory", "pam", "workspace", "attention", "global_workspace",
                                            "procedural_memory", "action_selection", "sensory_motor", "world"});
  }

  // The first of each, as written (the demo is deterministic).
  auto first = [&](const std::string& kind) {
    for (const auto& e : sink.events)
      if (e.kind == kind) return line(e);
    return std::string();
  };
  CHECK(first("truth") ==
        R"({"tick":1,"cycle":0,"module":"world","event":"truth","data":{"hand_x":0.0,"hand_z":0.2,"object_x":0.5,"object_z":0.0,"holding":0.0,"lifted":0.0,"tone":0.0}})"
        "\n");
  CHECK(first("broadcast") ==
        R"({"tick":2,"cycle":1,"module":"global_workspace","event":"broadcast","data":{"trigger":"individual","codelet":"notice-object","activation":0.4,"content":{"object-wanted":1.0},"coalitions":[{"codelet":"notice-object","activation":0.4,"content":{"object-wanted":1.0}}]}})"
        "\n");
}

TEST_CASE("a broadcast lists every coalition of its competition, the winner among them", "[trace]") {
  lida::Registry reg;
  lida::register_builtins(reg);
  // A long refractory period and slow decay let coalitions pile up between broadcasts.
  auto cfg = lida::load_agent_config(std::string(LIDA_SOURCE_DIR) + "/config/agents/demo.yaml",
                                     {lida::Override{"modules.global_workspace.params.refractory_ticks", "60", "test"},
                                      lida::Override{"modules.global_workspace.params.coalition_decay_rate", "0.001", "test"}},
                                     reg);
  lida::Agent agent(cfg, reg);
  auto* gw = dynamic_cast<lida::GlobalWorkspaceModule*>(agent.module("global_workspace"));
  REQUIRE(gw != nullptr);
  // The coalitions left in the global workspace after the competition, with the winner: what
  // the broadcast's "coalitions" must list, in the order they formed.
  struct Competition : lida::EventSink {
    lida::GlobalWorkspaceModule* gw = nullptr;
    std::vector<std::string> mismatches;
    std::size_t broadcasts = 0, contested = 0;
    bool wants(const std::string& kind) const override { return kind == "broadcast"; }
    void on_event(const lida::Event& e) override {
      ++broadcasts;
      const Json& all = e.data.at("coalitions");
      const Json winner = {{"codelet", e.data.at("codelet")}, {"activation", e.data.at("activation")},
                           {"content", e.data.at("content")}};
      Json others = Json::array();
      std::size_t winners = 0;
      for (const Json& c : all) {
        if (c == winner && winners == 0) {
          ++winners;
          continue;
        }
        others.push_back(c);
      }
      Json left = Json::array();
      for (const lida::Coalition& c : gw->coalitions()) {
        Json content = Json::object();
        for (const auto& n : c.content.nodes()) content[n.label] = n.act.activation();
        left.push_back({{"codelet", c.codelet}, {"activation", c.activation}, {"content", content}});
      }
      if (winners != 1 || others != left) mismatches.push_back("broadcast at tick " + std::to_string(e.tick) + ": " + e.data.dump());
      contested += all.size() > 1;
    }
  } competition;
  competition.gw = gw;
  agent.add_sink(&competition);
  agent.run_ticks(500);
  CHECK(competition.mismatches == std::vector<std::string>{});
  CHECK(competition.broadcasts >= 4);
  CHECK(competition.contested >= 2);
}

TEST_CASE("a sink that wants neither truth nor summaries gets neither, nor the trace line", "[trace]") {
  lida::Registry reg;
  lida::register_builtins(reg);
  auto agent = load_agent(reg, "demo.yaml");
  struct Broadcasts : lida::EventSink {
    std::map<std::string, int> kinds;
    bool wants(const std::string& kind) const override { return kind == "broadcast"; }
    void on_event(const lida::Event& e) override { ++kinds[e.kind]; }
  } sink;
  agent->add_sink(&sink);
  agent->run_ticks(500);
  REQUIRE(sink.kinds.size() == 1);
  CHECK(sink.kinds.begin()->first == "broadcast");
}

#ifdef LIDA_TRACE_YOUBOT
TEST_CASE("the lifting agent's trace has one summaries per broadcast and one truth per tick", "[trace][youbot]") {
  lida::Registry reg;
  lida::register_builtins(reg);
  auto agent = load_agent(reg, "lifting.yaml");
  Checker sink(*agent);
  agent->add_sink(&sink);
  agent->run_ticks(400);
  CHECK(sink.mismatches.empty());
  CHECK(sink.count("truth") == 400);
  CHECK(sink.count("broadcast") >= 4);
  CHECK(sink.count("summaries") == sink.count("broadcast"));
  for (const auto& e : sink.events) {
    if (e.kind != "truth") continue;
    // The youBot's channels in the world's order: time first, the tip, the object.
    auto it = e.data.begin();
    CHECK(it.key() == "time");
    CHECK((++it).key() == "tip.x");
    CHECK(e.data.contains("object.lift"));
    break;
  }
}
#endif
