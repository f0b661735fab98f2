// PAM (docs/modules/pam.md): the lida propagation mode against hand-computed activations, the
// detector forms (ranges, all-of conditions, categorical and indexed channels) and their
// errors, and perceptual learning of base levels from the conscious broadcast.
#include <cmath>

#include <catch2/catch.hpp>

#include <lida/agent.hpp>
#include <lida/global_workspace.hpp>
#include <lida/pam.hpp>

using Catch::Matchers::Contains;

namespace {

// Sensor values set by the test: two numeric channels, a categorical one (`front`: food,
// wall or empty, its value the category's index) and a 3×3 grid of cells cell[0] … cell[8].
class GridWorld final : public lida::World {
 public:
  GridWorld() {
    sensors_ = {{"near", "", ""}, {"far", "", ""}, {"front", "", "what is ahead", {"food", "wall", "empty"}}};
    for (int i = 0; i < 9; ++i) sensors_.push_back({"cell[" + std::to_string(i) + "]", "", ""});
    values.assign(sensors_.size(), 0.0);
  }
  void configure(const lida::Params&, lida::Diagnostics&) override {}
  void reset(const lida::TrialSettings&) override {}
  void advance() override {}
  const std::vector<lida::Channel>& sensors() const override { return sensors_; }
  const std::vector<lida::Channel>& actuators() const override { return actuators_; }
  const std::vector<lida::Channel>& truths() const override { return sensors_; }
  void sense(std::vector<double>& out) const override { out = values; }
  void command(std::size_t, double) override {}
  void truth(std::vector<double>& out) const override { out = values; }
  std::string summary() const override { return "grid"; }
  void set(const std::string& channel, double v) { values[sensor_index(channel)] = v; }
  std::vector<double> values;

 private:
  std::vector<lida::Channel> sensors_;
  std::vector<lida::Channel> actuators_{{"move", "", ""}};
};

// Keeps every percept it receives.
class PerceptRecorder final : public lida::Module, public lida::PerceptListener {
 public:
  void receive_percept(const lida::NodeStructure& p) override { percepts.push_back({ctx().tick(), p}); }
  std::vector<std::pair<std::int64_t, lida::NodeStructure>> percepts;
};

lida::Registry registry() {
  lida::Registry reg;
  lida::register_builtins(reg);
  reg.add_world(lida::ManifestBuilder("test.grid", lida::TypeKind::World, "sensor values set by the test"),
                [] { return std::make_unique<GridWorld>(); });
  reg.add_module(lida::ManifestBuilder("test.percepts", lida::TypeKind::Module, "records percepts")
                     .provides(lida::PerceptListener::kInterface),
                 [] { return std::make_unique<PerceptRecorder>(); });
  return reg;
}

struct Rig {
  lida::Registry reg = registry();
  std::unique_ptr<lida::Agent> agent;
  explicit Rig(const std::string& yaml) {
    auto cfg = lida::parse_agent_config(yaml, "rig.yaml", {}, reg);
    agent = std::make_unique<lida::Agent>(cfg, reg);
    agent->start();
  }
  template <class T>
  T& get(const std::string& name) {
    return *dynamic_cast<T*>(agent->module(name));
  }
  GridWorld& world() { return *dynamic_cast<GridWorld*>(agent->world()); }
  double act(const std::string& label) { return get<lida::PerceptualAssociativeMemory>("pam").nodes().find(label)->act.activation(); }
  double base(const std::string& label) { return get<lida::PerceptualAssociativeMemory>("pam").nodes().find(label)->act.base_level(); }
};

// The configuration error an agent file gives.
std::string config_error(const std::string& yaml) {
  lida::Registry reg = registry();
  try {
    auto cfg = lida::parse_agent_config(yaml, "bad.yaml", {}, reg);
    lida::Agent agent(cfg, reg);
  } catch (const lida::ConfigError& e) {
    return e.what();
  }
  FAIL("expected a configuration error");
  return {};
}

// A PAM on the grid world with the given params lines (indented by 6) and detectors.
std::string pam_agent(const std::string& params) {
  return "world: {type: test.grid}\n"
         "modules:\n"
         "  - name: sm\n"
         "    type: lida.sensory_memory\n"
         "    params: {ticks_per_run: 1}\n"
         "  - name: pam\n"
         "    type: lida.pam\n"
         "    params:\n" +
         params +
         "    connections: {sensory_memory: sm, percept_listeners: [rec]}\n"
         "  - name: rec\n"
         "    type: test.percepts\n";
}

// Three levels: the features red and round (children) of apple, apple a child of fruit.
const char* kThreeLevels =
    "      propagation_mode: lida\n"
    "      upscale: 0.5\n"
    "      downscale: 0.2\n"
    "      selectivity: 0.35\n"
    "      propagation_threshold: 0.05\n"
    "      decay_rate: 0.1\n"
    "      nodes: [{label: red}, {label: round}, {label: apple, base_level: 0.1}, {label: fruit, base_level: 0.2}]\n"
    "      links:\n"
    "        - {source: red, sink: apple, category: feature-of, weight: 1.0}\n"
    "        - {source: round, sink: apple, category: feature-of, weight: 0.5}\n"
    "        - {source: apple, sink: fruit, category: kind-of, weight: 0.8}\n"
    "      detectors: [{node: red, channel: near, op: \">\", value: 0.5, excitation: 0.6}]\n";

}  // namespace

TEST_CASE("PAM lida mode: a detector's excitation spreads up with upscale and down with downscale", "[pam]") {
  Rig rig(pam_agent(kThreeLevels));
  rig.world().set("near", 1.0);
  rig.agent->run_ticks(5);
  // Tick 5, the detector: red 0 + 0.6 = 0.6 (total 0.6).
  CHECK(rig.act("red") == Approx(0.6));
  // red → apple (up): 0.5 × 0.6 × 1.0 = 0.3; apple's total 0.3 + 0.1 base = 0.4.
  CHECK(rig.act("apple") == Approx(0.3));
  // apple → fruit (up): 0.5 × 0.4 × 0.8 = 0.16 (total 0.36 with its 0.2 base).
  CHECK(rig.act("fruit") == Approx(0.16));
  // apple → round (down): 0.2 × 0.4 × 0.5 = 0.04; below the propagation threshold of 0.05
  // it spreads no further, and red, already reached, gets nothing back.
  CHECK(rig.act("round") == Approx(0.04));

  // The percept of tick 5: totals above 0.35 (red 0.6, apple 0.4, fruit 0.36; not round 0.04)
  // and the links between them.
  auto& rec = rig.get<PerceptRecorder>("rec");
  REQUIRE(rec.percepts.size() == 1);
  const lida::NodeStructure& p = rec.percepts[0].second;
  CHECK(rec.percepts[0].first == 5);
  REQUIRE(p.size() == 3);
  CHECK(p.find("red")->act.activation() == Approx(0.6));
  CHECK(p.find("apple")->act.activation() == Approx(0.4));
  CHECK(p.find("fruit")->act.activation() == Approx(0.36));
  CHECK_FALSE(p.contains("round"));
  REQUIRE(p.links().size() == 2);
  CHECK(p.links()[0].source == "red");
  CHECK(p.links()[0].sink == "apple");
  CHECK(p.links()[0].category == "feature-of");
  CHECK(p.links()[0].act.activation() == Approx(0.3));  // the link is excited by what it carried: 0.5 × 0.6
  CHECK(p.links()[1].source == "apple");
  CHECK(p.links()[1].sink == "fruit");
  CHECK(p.links()[1].weight == Approx(0.8));

  // Two ticks of linear decay 0.1: red 0.4, apple 0.1, fruit 0 (0.16 − 0.2), round 0.
  rig.agent->run_ticks(2);
  CHECK(rig.act("red") == Approx(0.4));
  CHECK(rig.act("apple") == Approx(0.1));
  CHECK(rig.act("fruit") == 0.0);
  CHECK(rig.act("round") == 0.0);
  CHECK(rig.base("apple") == Approx(0.1));  // base levels do not decay without learning
  // Links decay like the nodes in this mode: red → apple 0.3 − 2 × 0.1 = 0.1.
  CHECK(rig.get<lida::PerceptualAssociativeMemory>("pam").nodes().links()[0].act.activation() == Approx(0.1));

  // Tick 10, after five decays: red 0.6 − 0.5 = 0.1, the others 0. The detector gives red
  // 0.7; apple 0.5 × 0.7 = 0.35 (total 0.45); fruit 0.5 × 0.45 × 0.8 = 0.18; round 0.2 ×
  // 0.45 × 0.5 = 0.045.
  rig.agent->run_ticks(3);
  CHECK(rig.act("red") == Approx(0.7));
  CHECK(rig.act("apple") == Approx(0.35));
  CHECK(rig.act("fruit") == Approx(0.18));
  CHECK(rig.act("round") == Approx(0.045));
  REQUIRE(rec.percepts.size() == 2);
  CHECK(rec.percepts[1].second.find("fruit")->act.activation() == Approx(0.38));
  // The red → apple link decayed to 0 by tick 8 and carries 0.5 × 0.7 = 0.35 at tick 10 (it
  // would be 0.3 + 0.35 = 0.65 if links kept what earlier waves gave them).
  CHECK(rec.percepts[1].second.links()[0].act.activation() == Approx(0.35));

  // The step prompt shows the base levels in this mode.
  CHECK_THAT(rig.get<lida::PerceptualAssociativeMemory>("pam").summary(),
             Contains("; base levels: red=0, round=0, apple=0.1, fruit=0.2"));
}

TEST_CASE("PAM lida mode: a detector on a parent primes its children by downscale", "[pam]") {
  Rig rig(pam_agent(
      "      propagation_mode: lida\n"
      "      upscale: 0.5\n"
      "      downscale: 0.2\n"
      "      selectivity: 0.9\n"
      "      decay_rate: 0\n"
      "      nodes: [{label: red}, {label: round}, {label: apple}, {label: fruit}]\n"
      "      links:\n"
      "        - {source: red, sink: apple}\n"
      "        - {source: round, sink: apple, weight: 0.5}\n"
      "        - {source: apple, sink: fruit, weight: 0.8}\n"
      "      detectors: [{node: fruit, channel: far, op: \">=\", value: 1}]\n"
      "      detector_ticks_per_run: 1\n"));
  rig.world().set("far", 1.0);
  rig.agent->run_ticks(1);
  // fruit 1.0 → apple (down): 0.2 × 1.0 × 0.8 = 0.16 → red: 0.2 × 0.16 × 1 = 0.032 and round:
  // 0.2 × 0.16 × 0.5 = 0.016 (apple's 0.16 is above the default threshold 0.05).
  CHECK(rig.act("fruit") == Approx(1.0));
  CHECK(rig.act("apple") == Approx(0.16));
  CHECK(rig.act("red") == Approx(0.032));
  CHECK(rig.act("round") == Approx(0.016));
  // Nothing above the selectivity 0.9 but fruit (1.0 > 0.9); a percept of one node, no links.
  auto& rec = rig.get<PerceptRecorder>("rec");
  rig.agent->run_ticks(4);
  REQUIRE(rec.percepts.size() == 1);
  CHECK(rec.percepts[0].second.size() == 1);
  CHECK(rec.percepts[0].second.links().empty());
  // Each tick's detector run sends fruit's 1.0 again: apple 0.16 + 0.16 × 4 more runs = 0.8.
  CHECK(rig.act("apple") == Approx(0.8));
}

TEST_CASE("PAM passing mode, the default, sends no links and shows no base levels", "[pam]") {
  Rig rig(pam_agent(
      "      nodes: [{label: red}, {label: apple}]\n"
      "      links: [{source: red, sink: apple}]\n"
      "      detectors: [{node: red, channel: near, op: \">\", value: 0.5}]\n"));
  rig.world().set("near", 1.0);
  rig.agent->run_ticks(5);
  auto& pam = rig.get<lida::PerceptualAssociativeMemory>("pam");
  CHECK(pam.mode() == lida::PerceptualAssociativeMemory::Mode::Passing);
  // 1 × 1 × 0.5 passed to apple, both at or above 0.5.
  CHECK(rig.act("apple") == Approx(0.5));
  auto& rec = rig.get<PerceptRecorder>("rec");
  REQUIRE(rec.percepts.size() == 1);
  CHECK(rec.percepts[0].second.size() == 2);
  CHECK(rec.percepts[0].second.links().empty());
  CHECK(pam.summary() == "2 nodes, 1 links, 1 detectors; activations: red=1, apple=0.5; 1 links");
}

namespace {
// Each detector excites its own node by 1; decay 1 per tick empties every node before the
// next tick's detectors, so after a tick a node is 1 exactly when its detector held.
const char* kDetectorNodes =
    "      nodes: [{label: mid}, {label: both}, {label: food-ahead}, {label: not-wall}, {label: centre}, {label: corner}]\n"
    "      decay_rate: 1\n"
    "      propagation: 0\n"
    "      detector_ticks_per_run: 1\n"
    "      detectors:\n"
    "        - {node: mid, channel: near, min: 0.2, max: 0.6}\n"
    "        - node: both\n"
    "          when: [{channel: near, op: \">\", value: 0.1}, {channel: far, max: 0.5}]\n"
    "        - {node: food-ahead, channel: front, is: food}\n"
    "        - node: not-wall\n"
    "          when: [{channel: front, op: \"!=\", value: 1}]\n"
    "        - {node: centre, channel: cell, index: 4, op: \"==\", value: 1}\n"
    "        - {node: corner, channel: \"cell[8]\", min: 0.5}\n";
}  // namespace

TEST_CASE("PAM detectors: ranges, all-of conditions, categories and indexed channels", "[pam]") {
  Rig rig(pam_agent(kDetectorNodes));
  auto& w = rig.world();
  auto& pam = rig.get<lida::PerceptualAssociativeMemory>("pam");
  REQUIRE(pam.detectors().size() == 6);
  CHECK(pam.detectors()[4].when[0].channel == "cell[4]");
  CHECK(pam.detectors()[2].when[0].value == 0.0);  // food is category 0 of front

  // near 0.2 (the range's min is inclusive), far 0.4, front food, cell[4] 1, cell[8] 0.
  w.set("near", 0.2);
  w.set("far", 0.4);
  w.set("front", 0);  // food
  w.set("cell[4]", 1.0);
  rig.agent->run_ticks(2);
  CHECK(rig.act("mid") == 1.0);
  CHECK(rig.act("both") == 1.0);
  CHECK(rig.act("food-ahead") == 1.0);
  CHECK(rig.act("not-wall") == 1.0);
  CHECK(rig.act("centre") == 1.0);
  CHECK(rig.act("corner") == 0.0);

  // near 0.6 (the max is exclusive), far 0.5 (likewise), a wall ahead, cell[8] at its min.
  w.set("near", 0.6);
  w.set("far", 0.5);
  w.set("front", 1);  // wall
  w.set("cell[4]", 0.0);
  w.set("cell[8]", 0.5);
  rig.agent->run_ticks(1);
  CHECK(rig.act("mid") == 0.0);
  CHECK(rig.act("both") == 0.0);  // near > 0.1 holds, far < 0.5 does not: not all of them
  CHECK(rig.act("food-ahead") == 0.0);
  CHECK(rig.act("not-wall") == 0.0);
  CHECK(rig.act("centre") == 0.0);
  CHECK(rig.act("corner") == 1.0);

  // Just inside the range; far below its max again; nothing ahead (category 2).
  w.set("near", 0.59);
  w.set("far", 0.49);
  w.set("front", 2);
  rig.agent->run_ticks(1);
  CHECK(rig.act("mid") == 1.0);
  CHECK(rig.act("both") == 1.0);
  CHECK(rig.act("food-ahead") == 0.0);
  CHECK(rig.act("not-wall") == 1.0);
}

TEST_CASE("PAM detector errors: categories, indices and condition forms are checked", "[pam][config]") {
  const std::string s = config_error(pam_agent(
      "      nodes: [{label: a}]\n"
      "      detectors:\n"
      "        - {node: a, channel: front, is: fod}\n"
      "        - {node: a, channel: cell, index: 9, min: 0}\n"
      "        - {node: a, channel: near, is: food}\n"
      "        - {node: a, channel: near, min: 0.5, max: 0.5}\n"
      "        - {node: a, channel: near, min: 0, op: \">\", value: 1}\n"
      "        - {node: a, channel: near, when: [{channel: far, max: 1}]}\n"
      "        - {node: a, when: [{channel: nearr, max: 1}, {channel: cel, index: 0, max: 1}]}\n"
      "        - {node: a, when: []}\n"));
  INFO(s);
  CHECK_THAT(s, Contains("bad.yaml:11:41: modules[1].params.detectors[0].is: 'fod' is not a category of channel "
                         "'front' (did you mean 'food'?; its categories: food, wall, empty)"));
  CHECK_THAT(s, Contains("bad.yaml:12:43: modules[1].params.detectors[1].index: index 9 is out of range: channel "
                         "family 'cell' has cell[0] to cell[8]"));
  CHECK_THAT(s, Contains("bad.yaml:13:40: modules[1].params.detectors[2].is: channel 'near' is numeric (it has no "
                         "categories): test it with op and value, or min/max"));
  CHECK_THAT(s, Contains("bad.yaml:14:51: modules[1].params.detectors[3].max: the range is empty: max must be above "
                         "min (min <= x < max)"));
  CHECK_THAT(s, !Contains("unknown key"));  // the keys of a condition with several tests are known ones
  CHECK_THAT(s, Contains("bad.yaml:15:11: modules[1].params.detectors[4]: a condition has one test: op and value, "
                         "min and/or max, or is; not several"));
  CHECK_THAT(s, Contains("bad.yaml:16:30: modules[1].params.detectors[5].channel: a detector with `when` takes its "
                         "conditions from that list: move 'channel' into one of them"));
  CHECK_THAT(s, Contains("bad.yaml:17:38: modules[1].params.detectors[6].when[0].channel: sensory memory 'sm' has no "
                         "channel 'nearr'"));
  CHECK_THAT(s, Contains("bad.yaml:17:64: modules[1].params.detectors[6].when[1].channel: 'cel' is not an indexed "
                         "channel family (there is no channel 'cel[0]')"));
  CHECK_THAT(s, Contains("bad.yaml:18:27: modules[1].params.detectors[7].when: expected a non-empty list of "
                         "conditions {channel, index, op, value, min, max, is}"));
}

TEST_CASE("PAM parameter errors: propagation mode and learning map", "[pam][config]") {
  const std::string mode = config_error(pam_agent("      nodes: [{label: a}]\n      propagation_mode: java\n"));
  CHECK_THAT(mode, Contains("bad.yaml:10:25: modules[1].params.propagation_mode: expected one of passing, lida, got "
                            "\"java\""));
  const std::string learning =
      config_error(pam_agent("      nodes: [{label: a}]\n      learning: {reinforcement: 0.1, excite: sigmod}\n"));
  CHECK_THAT(learning, Contains("bad.yaml:10:46: modules[1].params.learning.excite: unknown excite strategy 'sigmod' "
                                "(expected linear or sigmoid)"));
}

namespace {
// PAM listens to the global workspace's broadcasts; its nodes a and b, a with a base level.
std::string learning_agent(const std::string& learning) {
  return "world: {type: test.grid}\n"
         "modules:\n"
         "  - name: sm\n"
         "    type: lida.sensory_memory\n"
         "  - name: pam\n"
         "    type: lida.pam\n"
         "    params:\n"
         "      nodes: [{label: a, base_level: 0.2}, {label: b, base_level: 0.5}, {label: c}]\n"
         "      learning: " +
         learning +
         "\n"
         "    connections: {sensory_memory: sm, percept_listeners: [rec]}\n"
         "  - name: rec\n"
         "    type: test.percepts\n"
         "  - name: gw\n"
         "    type: lida.global_workspace\n"
         "    params: {coalition_decay_rate: 0.0, refractory_ticks: 1, no_coalition_ticks: 100000, "
         "no_broadcast_ticks: 100000, individual_threshold: 0.1}\n"
         "    connections: {listeners: [pam]}\n";
}

lida::Coalition coalition(std::initializer_list<const char*> labels) {
  lida::Coalition c;
  for (const char* l : labels) c.content.add_node(l, 1.0);
  c.content.add_node("not-in-pam", 1.0);
  c.activation = 0.9;
  c.codelet = "test";
  return c;
}
}  // namespace

TEST_CASE("PAM learning: each broadcast reinforces the base levels of its PAM nodes (linear)", "[pam][learning]") {
  Rig rig(learning_agent("{reinforcement: 0.1}"));
  auto& gw = rig.get<lida::GlobalWorkspaceModule>("gw");
  // 0.2 → 0.3 → … : one step of 0.1 per broadcast containing a, clamped at 1 after eight.
  const double expected[] = {0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0, 1.0, 1.0};
  for (double e : expected) {
    gw.add_coalition(coalition({"a"}));
    rig.agent->run_ticks(2);
    CHECK(rig.base("a") == Approx(e));
  }
  CHECK(rig.base("b") == Approx(0.5));  // never broadcast
  CHECK(rig.base("c") == 0.0);
  // Learned base levels are long-term: a new trial keeps them.
  rig.agent->reset_trial({});
  CHECK(rig.base("a") == Approx(1.0));
  CHECK_THAT(rig.get<lida::PerceptualAssociativeMemory>("pam").summary(),
             Contains("; base levels: a=1, b=0.5, c=0 (learning: reinforcement 0.1, excite linear, decay none)"));
}

TEST_CASE("PAM learning: sigmoid reinforcement and decay of the base levels every tick", "[pam][learning]") {
  Rig rig(learning_agent("{reinforcement: 0.5, excite: sigmoid, slope: 1, decay: linear, decay_rate: 0.001}"));
  auto& pam = rig.get<lida::PerceptualAssociativeMemory>("pam");
  // By hand, without the global workspace: b at 0.5 → σ(σ⁻¹(0.5) + 0.5) = σ(0.5) = 0.6224593,
  // then σ(1.0) = 0.7310586, σ(1.5) = 0.8175745.
  pam.receive_broadcast(coalition({"b"}));
  CHECK(rig.base("b") == Approx(0.6224593));
  pam.receive_broadcast(coalition({"b"}));
  CHECK(rig.base("b") == Approx(0.7310586));
  pam.receive_broadcast(coalition({"b", "a"}));
  CHECK(rig.base("b") == Approx(0.8175745));
  // a at 0.2: σ(ln(0.2/0.8) + 0.5) = σ(−1.3862944 + 0.5) = σ(−0.8862944) = 0.2918751
  CHECK(rig.base("a") == Approx(0.2918751));
  // 100 ticks of linear decay 0.001: −0.1 each.
  rig.agent->run_ticks(100);
  CHECK(rig.base("b") == Approx(0.7175745));
  CHECK(rig.base("a") == Approx(0.1918751));
  CHECK(rig.base("c") == 0.0);
}

TEST_CASE("PAM without learning ignores broadcasts", "[pam][learning]") {
  Rig rig(learning_agent("null"));
  auto& pam = rig.get<lida::PerceptualAssociativeMemory>("pam");
  pam.receive_broadcast(coalition({"a", "b"}));
  rig.agent->run_ticks(50);
  CHECK(rig.base("a") == Approx(0.2));
  CHECK(rig.base("b") == Approx(0.5));
  CHECK(pam.summary().find("base levels") == std::string::npos);
}
