// The events a trace carries besides the modules' own (docs/trace_format.md): the `trace` line
// that opens it, the world's `truth` every tick, every module's `summaries` after each
// broadcast, and the coalitions of each competition in the `broadcast` event.
#include <sys/wait.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <map>
#include <regex>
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
#ifdef LIDA_TRACE_YOUBOT
#include <lida/youbot/world_adapter.hpp>
#endif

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

struct Run {
  int exit_code = -1;
  std::string output;  // standard output and error
};

Run run_lida(const std::string& args) {
  Run r;
  const std::string cmd = std::string("'") + LIDA_BINARY + "' " + args + " 2>&1";
  FILE* p = ::popen(cmd.c_str(), "r");
  if (p == nullptr) return r;
  char buf[4096];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) r.output.append(buf, n);
  const int status = ::pclose(p);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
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

TEST_CASE("the world's scene is traced only with --trace, and a world without one traces none", "[trace]") {
  const Run alone = run_lida("run '" LIDA_SOURCE_DIR "/config/agents/demo.yaml' --ticks 5 --trace-world");
  CHECK(alone.exit_code == 2);
  CHECK(alone.output.find("--trace-world requires --trace") != std::string::npos);

  lida::Registry reg;
  lida::register_builtins(reg);
  auto agent = load_agent(reg, "demo.yaml");
  agent->set_trace_world(true);
  Checker sink(*agent);
  agent->add_sink(&sink);
  agent->run_ticks(20);
  CHECK(sink.count("truth") == 20);
  CHECK(sink.count("world_geometry") == 0);
  CHECK(sink.count("world_pose") == 0);
}

#ifdef LIDA_TRACE_YOUBOT
namespace {

std::array<double, 3> position(const Json& pose) { return {pose[0].get<double>(), pose[1].get<double>(), pose[2].get<double>()}; }

// The links and their collision boxes' sizes in the URDF's own text, in file order.
std::vector<std::pair<std::string, std::array<double, 3>>> urdf_boxes() {
  std::ifstream in(LIDA_YOUBOT_URDF);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  std::vector<std::pair<std::string, std::array<double, 3>>> out;
  const std::regex link(R"re(<link name="([^"]+)">([\s\S]*?)</link>)re");
  const std::regex box(R"re(<collision>[\s\S]*?<box size="([^"]+)"/>)re");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), link); it != std::sregex_iterator(); ++it) {
    const std::string body = (*it)[2];
    for (auto b = std::sregex_iterator(body.begin(), body.end(), box); b != std::sregex_iterator(); ++b) {
      std::istringstream size((*b)[1].str());
      std::array<double, 3> s{};
      size >> s[0] >> s[1] >> s[2];
      out.emplace_back((*it)[1], s);
    }
  }
  return out;
}

}  // namespace

TEST_CASE("the youBot scene's traced geometry matches the URDF and the world, its poses the truth", "[trace][youbot]") {
  lida::Registry reg;
  lida::register_builtins(reg);
  auto agent = load_agent(reg, "lifting.yaml");
  agent->set_trace_world(true);
  const auto* world = dynamic_cast<const lida::youbot::YoubotLidaWorld*>(agent->world());
  REQUIRE(world != nullptr);
  // Each world_pose against the truth channels and the link frames of the world as it is then.
  struct PoseCheck : lida::EventSink {
    const lida::youbot::YoubotLidaWorld* world = nullptr;
    std::vector<lida::Event> geometry;
    std::vector<std::int64_t> pose_ticks;
    std::vector<std::string> mismatches;
    bool wants(const std::string& kind) const override { return kind == "world_geometry" || kind == "world_pose"; }
    void on_event(const lida::Event& e) override {
      if (e.kind == "world_geometry") {
        geometry.push_back(e);
        return;
      }
      pose_ticks.push_back(e.tick);
      const Json& bodies = e.data.at("bodies");
      auto near = [&](const std::string& what, double a, double b) {
        if (std::abs(a - b) > 1e-12) mismatches.push_back("tick " + std::to_string(e.tick) + " " + what);
      };
      const Json& object = bodies.at("object");
      const char* channels[] = {"object.x", "object.y", "object.z", "object.qw", "object.qx", "object.qy", "object.qz"};
      for (std::size_t i = 0; i < 7; ++i) near(channels[i], object[i].get<double>(), world->truth_value(channels[i]));
      // The tip is a point in the tip link's frame (tip_link, tip_offset).
      const auto& cfg = world->config();
      const Json& tip_link = bodies.at(cfg.tip_link);
      const Eigen::Quaterniond q(tip_link[3].get<double>(), tip_link[4].get<double>(), tip_link[5].get<double>(),
                                 tip_link[6].get<double>());
      const Eigen::Vector3d p(tip_link[0].get<double>(), tip_link[1].get<double>(), tip_link[2].get<double>());
      const Eigen::Vector3d tip = p + q * Eigen::Vector3d(cfg.tip_offset[0], cfg.tip_offset[1], cfg.tip_offset[2]);
      near("tip.x", tip.x(), world->truth_value("tip.x"));
      near("tip.y", tip.y(), world->truth_value("tip.y"));
      near("tip.z", tip.z(), world->truth_value("tip.z"));
      // Every arm body's frame is its URDF link's frame.
      for (const auto& f : world->simulation()->ground_truth().link_frames) {
        if (!bodies.contains(f.name)) continue;
        const auto at = position(bodies.at(f.name));
        for (std::size_t i = 0; i < 3; ++i) near(f.name + " position", at[i], f.pose.position[static_cast<Eigen::Index>(i)]);
      }
    }
  } sink;
  sink.world = world;
  agent->add_sink(&sink);
  agent->run_ticks(120);
  CHECK(sink.mismatches == std::vector<std::string>{});

  // One pose at tick 0 (with the geometry) and one per tick after.
  REQUIRE(sink.pose_ticks.size() == 121);
  for (std::size_t i = 0; i < sink.pose_ticks.size(); ++i) CHECK(sink.pose_ticks[i] == static_cast<std::int64_t>(i));

  REQUIRE(sink.geometry.size() == 1);
  const lida::Event& g = sink.geometry[0];
  CHECK(g.tick == 0);
  CHECK(g.module == "world");
  CHECK(g.data.at("units") == "m");
  CHECK(g.data.at("up") == "z");
  const Json& bodies = g.data.at("bodies");
  // The arm: one body per URDF link with a collision box, in the URDF's order, its box the URDF's.
  const auto urdf = urdf_boxes();
  REQUIRE(urdf.size() == 9);
  REQUIRE(bodies.size() == urdf.size() + 2);
  std::map<std::string, std::size_t> kinds;
  for (std::size_t i = 0; i < urdf.size(); ++i) {
    const Json& b = bodies[i];
    INFO(b.dump());
    CHECK(b.at("name") == urdf[i].first);
    REQUIRE(b.at("boxes").size() == 1);
    for (std::size_t k = 0; k < 3; ++k) CHECK(b.at("boxes")[0].at("size")[k].get<double>() == Approx(urdf[i].second[k]).margin(1e-12));
    ++kinds[b.at("kind").get<std::string>()];
  }
  CHECK(kinds == std::map<std::string, std::size_t>{{"base", 1}, {"link", 6}, {"finger", 2}});
  const auto& cfg = world->config();
  const Json& table = bodies[urdf.size()];
  const Json& object = bodies[urdf.size() + 1];
  CHECK(table.at("name") == "table");
  CHECK(table.at("kind") == "table");
  CHECK(object.at("name") == "object");
  CHECK(object.at("kind") == "object");
  for (std::size_t k = 0; k < 3; ++k) {
    CHECK(table.at("boxes")[0].at("size")[k].get<double>() == Approx(cfg.table.size[k]).margin(1e-12));
    CHECK(object.at("boxes")[0].at("size")[k].get<double>() == Approx(cfg.object.size[k]).margin(1e-12));
  }
  const std::regex color("#[0-9a-f]{6}");
  for (const Json& b : bodies) CHECK(std::regex_match(b.at("color").get<std::string>(), color));
}

TEST_CASE("the youBot scene's geometry is traced again after each reset_trial", "[trace][youbot]") {
  lida::Registry reg;
  lida::register_builtins(reg);
  auto agent = load_agent(reg, "lifting.yaml");
  agent->set_trace_world(true);
  struct Geometry : lida::EventSink {
    std::vector<lida::Event> events;
    bool wants(const std::string& kind) const override { return kind == "world_geometry"; }
    void on_event(const lida::Event& e) override { events.push_back(e); }
  } sink;
  agent->add_sink(&sink);
  agent->run_ticks(3);
  agent->reset_trial(lida::TrialSettings{7, {{"object.mass", 0.4}}});
  agent->run_ticks(3);
  REQUIRE(sink.events.size() == 2);
  CHECK(sink.events[1].tick == 0);
  CHECK(sink.events[1].data == sink.events[0].data);
}
#endif
