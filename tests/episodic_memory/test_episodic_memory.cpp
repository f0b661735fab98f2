// The transient episodic memory, the declarative memory and the workspace's cue task and
// episodic buffer (docs/modules/episodic_memory.md), in small agents built from YAML.
#include <algorithm>

#include <catch2/catch.hpp>

#include <lida/agent.hpp>
#include <lida/config.hpp>
#include <lida/episodic_memory.hpp>
#include <lida/workspace.hpp>

using Catch::Matchers::Contains;

namespace {

struct Events : lida::EventSink {
  void on_event(const lida::Event& e) override { events.push_back(e); }
  std::vector<lida::Event> of(const std::string& kind) const {
    std::vector<lida::Event> out;
    for (const auto& e : events)
      if (e.kind == kind) out.push_back(e);
    return out;
  }
  std::vector<lida::Event> events;
};

lida::Registry registry() {
  lida::Registry reg;
  lida::register_builtins(reg);
  return reg;
}

struct Rig {
  lida::Registry reg = registry();
  Events events;
  std::unique_ptr<lida::Agent> agent;
  explicit Rig(const std::string& yaml) {
    auto cfg = lida::parse_agent_config(yaml, "rig.yaml", {}, reg);
    agent = std::make_unique<lida::Agent>(cfg, reg);
    agent->add_sink(&events);
    agent->start();
  }
  template <class T>
  T& get(const std::string& name) {
    return *dynamic_cast<T*>(agent->module(name));
  }
};

// The configuration error of an agent file, or "" when it builds.
std::string config_error(const std::string& yaml) {
  auto reg = registry();
  try {
    auto cfg = lida::parse_agent_config(yaml, "bad.yaml", {}, reg);
    lida::Agent agent(cfg, reg);
  } catch (const lida::ConfigError& e) {
    return e.what();
  }
  return "";
}

lida::Coalition broadcast(const std::vector<std::string>& labels) {
  lida::Coalition c;
  for (const auto& l : labels) c.content.add_node(l, 1.0);
  c.activation = 1.0;
  c.codelet = "test";
  return c;
}

lida::NodeStructure nodes(const std::vector<std::string>& labels, double activation) {
  lida::NodeStructure ns;
  for (const auto& l : labels) ns.add_node(l, activation);
  return ns;
}

std::vector<std::string> labels(const lida::NodeStructure& ns) {
  std::vector<std::string> out;
  for (const auto& n : ns.nodes()) out.push_back(n.label);
  return out;
}

const std::vector<std::string> A{"a1", "a2", "a3", "a4"}, B{"b1", "b2", "b3", "b4"}, C{"c1", "c2", "c3", "c4"};

// A workspace that cues `tem` every 15 ticks from its CSM, with no CSM decay.
std::string cue_rig(int seed, const std::string& tem_params) {
  return "seed: 7\nmodules:\n"
         "  - name: ws\n    type: lida.workspace\n"
         "    params: {decay_rate: 0.0, removal_threshold: 0.0, cue_ticks_per_run: 15, cue_threshold: 0.4}\n"
         "    connections: {cue_listeners: [tem]}\n"
         "  - name: tem\n    type: lida.transient_episodic_memory\n"
         "    params: {seed: " + std::to_string(seed) + (tem_params.empty() ? "" : ", " + tem_params) + "}\n"
         "    connections: {local_association_listeners: [ws]}\n";
}

}  // namespace

TEST_CASE("episodic memory: a cue with part of B brings B's other nodes into the episodic buffer, then the CSM",
          "[episodic_memory]") {
  for (int seed : {1, 2, 3}) {
    INFO("seed " << seed);
    Rig rig(cue_rig(seed, "decay_ticks: 0"));
    auto& ws = rig.get<lida::WorkspaceModule>("ws");
    auto& tem = rig.get<lida::EpisodicMemoryModule>("tem");
    for (const auto* e : {&A, &B, &C}) tem.receive_broadcast(broadcast(*e));
    CHECK(tem.stored() == 3);
    CHECK(tem.episodes().size() == 3);
    CHECK(tem.vocabulary().size() == 12);
    REQUIRE(rig.events.of("episode_stored").size() == 3);
    CHECK(rig.events.of("episode_stored")[1].data["labels"] == lida::Json(B));
    CHECK(rig.events.of("episode_stored")[1].data["episode"] == 2);

    // b1 and b2 are perceived; b9 (never stored) too, at 0.3, below the cue threshold 0.4.
    lida::NodeStructure percept = nodes({"b1", "b2"}, 0.8);
    percept.add_node("b9", 0.3);
    ws.receive_percept(percept);
    rig.agent->run_ticks(14);  // the CSM update of tick 5 brought b1, b2, b9; no cue yet
    CHECK(rig.events.of("cue").empty());
    CHECK(ws.episodic_buffer().empty());
    rig.agent->run_ticks(1);  // tick 15: the CSM update (nothing new), then the cue
    REQUIRE(rig.events.of("cue").size() == 1);
    CHECK(rig.events.of("cue")[0].data["labels"] == lida::Json(std::vector<std::string>{"b1", "b2"}));
    CHECK(rig.events.of("cue")[0].data["source"] == "csm");
    const auto assoc = rig.events.of("local_association");
    REQUIRE(assoc.size() == 1);
    CHECK(assoc[0].data["cue"] == lida::Json(std::vector<std::string>{"b1", "b2"}));
    CHECK(assoc[0].data["decoded"] == lida::Json(B));
    CHECK(assoc[0].data["labels"] == lida::Json(std::vector<std::string>{"b3", "b4"}));
    CHECK(assoc[0].data["converged"] == true);
    CHECK(tem.last_recall().tick == 15);
    // The iterated read ends on B's code: its distance from the cue's code is the number of
    // bits b3 and b4 add to {b1, b2}.
    const auto& codec = tem.codec();
    CHECK(tem.last_recall().distance == codec.encode(B).distance(codec.encode({"b1", "b2"})));
    // Only B was recalled.
    for (const auto& e : tem.episodes()) CHECK(e.recalls == (e.labels == B ? 1u : 0u));

    CHECK(labels(ws.episodic_buffer()) == std::vector<std::string>{"b3", "b4"});
    CHECK(ws.episodic_buffer().find("b3")->act.activation() == Approx(0.5));  // recall_activation
    CHECK_FALSE(ws.current_situational_model().contains("b3"));
    CHECK_THAT(ws.summary(), Contains("| episodic buffer: "));
    CHECK_THAT(tem.summary(), Contains("3 episodes (3 writes), 12 labels"));
    CHECK_THAT(tem.summary(), Contains("last cue [b1, b2] at tick 15 → [b3, b4]"));

    const std::size_t updates = rig.events.of("csm_update").size();  // 1: tick 5
    CHECK(updates == 1);
    rig.agent->run_ticks(5);  // tick 20: the CSM update merges the episodic buffer
    CHECK(ws.episodic_buffer().empty());
    CHECK(ws.current_situational_model().find("b3")->act.activation() == Approx(0.5));
    CHECK(ws.current_situational_model().find("b4")->act.activation() == Approx(0.5));
    const auto csm = rig.events.of("csm_update");
    REQUIRE(csm.size() == 2);
    CHECK(csm[1].tick == 20);
    CHECK(csm[1].data["entered"] == lida::Json(std::vector<std::string>{"b3", "b4"}));
    CHECK_THAT(ws.summary(), !Contains("episodic buffer"));
  }
}

TEST_CASE("episodic memory: include_cued sends the cue's labels too, a cue of unknown labels recalls nothing",
          "[episodic_memory]") {
  Rig rig(cue_rig(1, "decay_ticks: 0, include_cued: true, recall_activation: 0.25"));
  auto& ws = rig.get<lida::WorkspaceModule>("ws");
  auto& tem = rig.get<lida::EpisodicMemoryModule>("tem");
  for (const auto* e : {&A, &B, &C}) tem.receive_broadcast(broadcast(*e));
  tem.receive_cue(nodes({"x", "y"}, 1.0));
  CHECK(tem.last_recall().cue.empty());
  CHECK(tem.last_recall().iterations == 0);
  CHECK(ws.episodic_buffer().empty());
  tem.receive_cue(nodes({"c2", "c4"}, 1.0));
  CHECK(labels(ws.episodic_buffer()) == C);
  CHECK(ws.episodic_buffer().find("c1")->act.activation() == Approx(0.25));
  CHECK(rig.events.of("local_association").size() == 2);
  CHECK(rig.events.of("local_association")[0].data["labels"].empty());
}

TEST_CASE("episodic memory: the decay forgets a trace written once within the stated horizon", "[episodic_memory]") {
  // write_weight 4, decay_factor 0.5 every 10 ticks: a counter of ±4 goes 4 → 2 → 1 → 0, so a
  // trace written once is gone after 3 decays, at tick 30 (the horizon, 3 × 10 ticks).
  Rig rig(cue_rig(2, "decay_ticks: 10, decay_factor: 0.5, write_weight: 4"));
  auto& tem = rig.get<lida::EpisodicMemoryModule>("tem");
  CHECK(tem.horizon_decays() == 3);
  CHECK_THAT(tem.summary(), Contains("forgets a single trace within 30 ticks"));
  tem.receive_broadcast(broadcast(A));
  // Every counter of every active location was changed by ±4: magnitude = active × 256 × 4.
  const std::size_t active = rig.events.of("episode_stored")[0].data["active"].get<std::size_t>();
  REQUIRE(active > 0);
  CHECK(tem.memory().total_magnitude() == active * 256 * 4);
  rig.agent->run_ticks(20);  // decays at ticks 10 and 20: ±4 → ±2 → ±1
  CHECK(tem.memory().total_magnitude() == active * 256 * 1);
  const auto decays = rig.events.of("memory_decay");
  REQUIRE(decays.size() == 2);
  CHECK(decays[0].data["magnitude"] == active * 256 * 2);
  tem.receive_cue(nodes({"a1", "a2"}, 1.0));
  CHECK(tem.last_recall().association == std::vector<std::string>{"a3", "a4"});  // the sign survives
  rig.agent->run_ticks(5);  // tick 25: B is written after two decays
  tem.receive_broadcast(broadcast(B));
  rig.agent->run_ticks(5);  // tick 30: the third decay, A's own counters reach 0
  CHECK(rig.events.of("memory_decay").size() == 3);
  tem.receive_cue(nodes({"a1", "a2"}, 1.0));
  const auto& r = tem.last_recall();
  CHECK(std::find(r.association.begin(), r.association.end(), "a3") == r.association.end());
  CHECK(std::find(r.association.begin(), r.association.end(), "a4") == r.association.end());
  tem.receive_cue(nodes({"b1", "b2"}, 1.0));  // B, younger, is still recalled (±4 → ±2)
  CHECK(tem.last_recall().association == std::vector<std::string>{"b3", "b4"});
}

namespace {
std::string consolidation_rig(const std::string& mode) {
  // TEM forgets fast (write_weight 4, halved every 10 ticks) and consolidates every 5 ticks;
  // DM never forgets here.
  return "seed: 3\nmodules:\n"
         "  - name: ws\n    type: lida.workspace\n    params: {decay_rate: 0.0}\n"
         "  - name: tem\n    type: lida.transient_episodic_memory\n"
         "    params: {seed: 11, decay_ticks: 10, decay_factor: 0.5, write_weight: 4, consolidation_ticks: 5, consolidate: " +
         mode +
         "}\n"
         "    connections: {local_association_listeners: [ws], consolidate_to: dm}\n"
         "  - name: dm\n    type: lida.declarative_memory\n    params: {seed: 12, decay_ticks: 0}\n"
         "    connections: {local_association_listeners: [ws]}\n";
}
}  // namespace

TEST_CASE("episodic memory: consolidation moves TEM's episodes into DM, which recalls after TEM has forgotten",
          "[episodic_memory]") {
  Rig rig(consolidation_rig("all"));
  auto& tem = rig.get<lida::EpisodicMemoryModule>("tem");
  auto& dm = rig.get<lida::EpisodicMemoryModule>("dm");
  for (const auto* e : {&A, &B, &C}) tem.receive_broadcast(broadcast(*e));
  tem.receive_broadcast(broadcast(B));  // a repeated broadcast: the same episode, written twice
  CHECK(tem.episodes().size() == 3);
  CHECK(tem.episodes()[1].writes == 2);
  rig.agent->run_ticks(5);  // tick 5: the consolidation writes the 3 pending episodes into DM
  const auto cons = rig.events.of("consolidation");
  REQUIRE(cons.size() == 1);
  CHECK(cons[0].data["to"] == "dm");
  CHECK(cons[0].data["count"] == 3);
  CHECK(cons[0].data["episodes"][2] == lida::Json(C));
  CHECK(dm.stored() == 3);
  CHECK(dm.vocabulary().size() == 12);
  rig.agent->run_ticks(35);  // tick 40: 4 decays; no counter of TEM exceeds 4 × 4 = 16 → 8, 4, 2, 1: one more
  CHECK(rig.events.of("consolidation").size() == 1);  // nothing new was pending
  rig.agent->run_ticks(10);  // tick 50: 5 decays take any counter of |c| <= 16 to 0
  CHECK(tem.memory().total_magnitude() == 0);
  tem.receive_cue(nodes({"b1", "b2"}, 1.0));
  CHECK(tem.last_recall().decoded.empty());
  dm.receive_cue(nodes({"b1", "b2"}, 1.0));
  CHECK(dm.last_recall().association == std::vector<std::string>{"b3", "b4"});
  CHECK(labels(rig.get<lida::WorkspaceModule>("ws").episodic_buffer()) == std::vector<std::string>{"b3", "b4"});
  CHECK_THAT(tem.summary(), Contains("3 consolidated"));
}

TEST_CASE("episodic memory: consolidate: recalled writes only the episodes a cue recalled", "[episodic_memory]") {
  Rig rig(consolidation_rig("recalled"));
  auto& tem = rig.get<lida::EpisodicMemoryModule>("tem");
  auto& dm = rig.get<lida::EpisodicMemoryModule>("dm");
  for (const auto* e : {&A, &B, &C}) tem.receive_broadcast(broadcast(*e));
  tem.receive_cue(nodes({"b1", "b2"}, 1.0));
  rig.agent->run_ticks(5);
  const auto cons = rig.events.of("consolidation");
  REQUIRE(cons.size() == 1);
  CHECK(cons[0].data["count"] == 1);
  CHECK(cons[0].data["episodes"][0] == lida::Json(B));
  CHECK(dm.stored() == 1);
  tem.receive_cue(nodes({"c1", "c3"}, 1.0));  // C, still pending, is recalled: the next one writes it
  rig.agent->run_ticks(5);
  REQUIRE(rig.events.of("consolidation").size() == 2);
  CHECK(rig.events.of("consolidation")[1].data["episodes"][0] == lida::Json(C));
  CHECK(dm.stored() == 2);
}

TEST_CASE("episodic memory: reset empties TEM (clear_on_reset) and keeps DM", "[episodic_memory]") {
  Rig rig(consolidation_rig("all"));
  auto& tem = rig.get<lida::EpisodicMemoryModule>("tem");
  auto& dm = rig.get<lida::EpisodicMemoryModule>("dm");
  tem.receive_broadcast(broadcast(A));
  rig.agent->run_ticks(5);
  tem.reset();
  dm.reset();
  CHECK(tem.stored() == 0);
  CHECK(tem.memory().total_magnitude() == 0);
  CHECK(tem.vocabulary().empty());
  CHECK(dm.stored() == 1);
  CHECK(dm.memory().total_magnitude() > 0);
}

TEST_CASE("episodic memory: configuration errors", "[episodic_memory]") {
  const std::string ws = "modules:\n  - name: ws\n    type: lida.workspace\n";
  SECTION("a cue task without memories to cue") {
    const std::string s = config_error(ws + "    params: {cue_ticks_per_run: 15}\n");
    // Line 4, column 33: the value 15 ("    params: {" is 13 characters, "cue_ticks_per_run: " 19).
    CHECK_THAT(s, Contains("bad.yaml:4:33: modules[0].params.cue_ticks_per_run: a cue task needs memories to cue: connect 'cue_listeners'"));
  }
  SECTION("cue listeners without a cue task") {
    const std::string s = config_error(ws + "    connections: {cue_listeners: [tem]}\n"
                                            "  - name: tem\n    type: lida.transient_episodic_memory\n");
    CHECK_THAT(s, Contains("modules[0].params.cue_ticks_per_run: 'cue_listeners' are connected but cue_ticks_per_run is 0"));
  }
  SECTION("a radius above the address length, a code longer than the word") {
    const std::string s = config_error("modules:\n  - name: tem\n    type: lida.transient_episodic_memory\n"
                                       "    params: {bits: 64, radius: 65, bits_per_label: 80}\n");
    // Columns 32 and 52: the values 65 and 80 (13 + "bits: 64, " 10 + "radius: " 8 = 31, ...).
    CHECK_THAT(s, Contains("bad.yaml:4:32: modules[0].params.radius: the activation radius (65) exceeds the address length (bits: 64)"));
    CHECK_THAT(s, Contains("bad.yaml:4:52: modules[0].params.bits_per_label: a label's code (80 bits) is longer than the word (bits: 64)"));
  }
  SECTION("a consolidation with nowhere to write") {
    const std::string s = config_error("modules:\n  - name: tem\n    type: lida.transient_episodic_memory\n"
                                       "    params: {consolidation_ticks: 50}\n");
    CHECK_THAT(s, Contains("modules[0].params.consolidation_ticks: a consolidation needs a declarative memory to write into: connect 'consolidate_to'"));
  }
  SECTION("a declarative memory has no consolidation of its own") {
    const std::string s = config_error("modules:\n  - name: dm\n    type: lida.declarative_memory\n"
                                       "    params: {consolidation_ticks: 50}\n");
    CHECK_THAT(s, Contains("unknown"));
    CHECK_THAT(s, Contains("consolidation_ticks"));
  }
  SECTION("a workspace as a consolidation target") {
    const std::string s = config_error(ws + "  - name: tem\n    type: lida.transient_episodic_memory\n"
                                            "    params: {consolidation_ticks: 50}\n    connections: {consolidate_to: ws}\n");
    CHECK_THAT(s, Contains("lida.episode_listener"));
  }
}

TEST_CASE("episodic memory: without cue parameters the workspace spawns no cue task", "[episodic_memory]") {
  Rig plain("modules:\n  - name: ws\n    type: lida.workspace\n");
  Rig cued(cue_rig(1, ""));
  // The cued agent has the workspace's CSM and cue tasks and TEM's decay task: two more.
  CHECK(cued.events.of("start")[0].data["tasks"].get<int>() == plain.events.of("start")[0].data["tasks"].get<int>() + 2);
  plain.agent->run_ticks(30);
  CHECK(plain.events.of("cue").empty());
}

TEST_CASE("episodic memory: the example agent cues its memories and recalls into the CSM", "[episodic_memory][integration]") {
  lida::Registry reg = registry();
  auto cfg = lida::load_agent_config(std::string(LIDA_SOURCE_DIR) + "/config/agents/episodic_demo.yaml", {}, reg);
  lida::Agent agent(cfg, reg);
  Events events;
  agent.add_sink(&events);
  agent.start();
  agent.run_ticks(200);
  // The cue task runs every 15 ticks: ticks 15, 30, ..., 195 (13 runs), each with a cue.
  const auto cues = events.of("cue");
  REQUIRE(cues.size() == 13);
  CHECK(cues[0].tick == 15);
  // Both memories answer every cue.
  CHECK(events.of("local_association").size() == 2 * cues.size());
  // At least one recall brought labels beyond its cue, and TEM consolidated into DM.
  bool recalled = false;
  for (const auto& e : events.of("local_association"))
    if (!e.data["labels"].empty()) recalled = true;
  CHECK(recalled);
  CHECK_FALSE(events.of("consolidation").empty());
  CHECK(events.of("consolidation")[0].tick == 50);
}

TEST_CASE("episodic memory: a memory kept across trials shorter than its period still decays on time",
          "[episodic_memory]") {
  // DM keeps its content across trials and decays every 30 ticks; each trial lasts 20 ticks and
  // sets the clock back to 0. Its decays come 30 and 60 ticks of running after the start:
  // trial 1 has none, trial 2 one at its tick 10 (20 + 10 = 30), trial 3 one at its tick 20
  // (40 + 20 = 60). Before the periods counted across trials, a 20-tick trial never reached 30.
  Rig rig("seed: 3\nmodules:\n"
          "  - name: dm\n    type: lida.declarative_memory\n    params: {seed: 12, decay_ticks: 30, write_weight: 8}\n");
  auto& dm = rig.get<lida::EpisodicMemoryModule>("dm");
  dm.receive_episode(lida::Episode{B, 1, 0, 0, 1, 0});
  const auto magnitude0 = dm.memory().total_magnitude();
  REQUIRE(magnitude0 > 0);
  std::vector<std::pair<int, std::int64_t>> decays;  // (trial, tick)
  for (int trial = 1; trial <= 3; ++trial) {
    if (trial > 1) rig.agent->reset_trial(lida::TrialSettings{});
    const std::size_t before = rig.events.of("memory_decay").size();
    rig.agent->run_ticks(20);
    const auto all = rig.events.of("memory_decay");
    for (std::size_t i = before; i < all.size(); ++i) decays.push_back({trial, all[i].tick});
  }
  CHECK(decays == std::vector<std::pair<int, std::int64_t>>{{2, 10}, {3, 20}});
  // Two halvings of counters of ±8 per active location: 8 → 4 → 2, a quarter of the magnitude.
  CHECK(dm.memory().total_magnitude() * 4 == magnitude0);
}

TEST_CASE("episodic memory: a reset of TEM first consolidates what is pending, and starts the episode ids again",
          "[episodic_memory]") {
  Rig rig(consolidation_rig("all"));
  auto& tem = rig.get<lida::EpisodicMemoryModule>("tem");
  auto& dm = rig.get<lida::EpisodicMemoryModule>("dm");
  rig.agent->run_ticks(6);              // past the consolidation at tick 5, with nothing pending
  tem.receive_broadcast(broadcast(A));  // pending until tick 10
  CHECK(dm.stored() == 0);
  rig.agent->reset_trial(lida::TrialSettings{});
  CHECK(dm.stored() == 1);  // A reached DM at the reset
  const auto cons = rig.events.of("consolidation");
  REQUIRE(cons.size() == 1);
  CHECK(cons[0].data["episodes"][0] == lida::Json(A));
  tem.receive_broadcast(broadcast(B));
  REQUIRE(tem.episodes().size() == 1);
  CHECK(tem.episodes()[0].id == 1);
}

TEST_CASE("episodic memory: the counters' size is bounded", "[episodic_memory]") {
  const std::string s = config_error("modules:\n  - name: tem\n    type: lida.transient_episodic_memory\n"
                                     "    params: {locations: 1000000, bits: 1000}\n");
  CHECK_THAT(s, Contains("modules[0].params.locations: locations × bits = 1000000000 counters (1907 MiB) exceeds the "
                         "limit of 134217728 counters (256 MiB)"));
}

TEST_CASE("episodic memory: a recalled node keeps the incentive salience it has in the CSM", "[episodic_memory]") {
  Rig rig(cue_rig(1, "decay_ticks: 0"));
  auto& ws = rig.get<lida::WorkspaceModule>("ws");
  lida::NodeStructure percept;
  percept.add_node("tone", 1.0).incentive_salience = 1.0;
  ws.receive_percept(percept);
  rig.agent->run_ticks(5);  // the CSM update at tick 5 takes the percept
  REQUIRE(ws.current_situational_model().find("tone") != nullptr);
  lida::NodeStructure recalled;
  recalled.add_node("tone", 0.5);  // a local association: no salience of its own
  recalled.add_node("bell", 0.5);
  ws.receive_local_association(recalled);
  rig.agent->run_ticks(5);
  const lida::Node* tone = ws.current_situational_model().find("tone");
  REQUIRE(tone != nullptr);
  CHECK(tone->incentive_salience == 1.0);
  REQUIRE(ws.current_situational_model().find("bell") != nullptr);
  CHECK(ws.current_situational_model().find("bell")->incentive_salience == 0.0);
}
