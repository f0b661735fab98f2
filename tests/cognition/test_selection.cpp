// Tests of the optional parts of attention, procedural memory and action selection:
// stochastic selection, neighbourhood and default attention codelets, base-level learning of
// codelets and schemes. Each agent is built from YAML text; expected values are computed by
// hand in the comments.
#include <cmath>
#include <map>

#include <catch2/catch.hpp>

#include <lida/action_selection.hpp>
#include <lida/agent.hpp>
#include <lida/attention.hpp>
#include <lida/global_workspace.hpp>
#include <lida/node_structure.hpp>
#include <lida/procedural_memory.hpp>
#include <lida/workspace.hpp>

using Catch::Matchers::Contains;

namespace {

// Records broadcasts, behaviours and actions.
class Recorder final : public lida::Module,
                       public lida::BroadcastListener,
                       public lida::BehaviourListener,
                       public lida::ActionListener {
 public:
  void receive_broadcast(const lida::Coalition& c) override { broadcasts.push_back({ctx().tick(), c}); }
  void receive_behaviour(const lida::Behaviour& b) override { behaviours.push_back(b); }
  void receive_action(const lida::Behaviour& b) override { actions.push_back({ctx().tick(), b}); }
  std::vector<std::pair<std::int64_t, lida::Coalition>> broadcasts;
  std::vector<lida::Behaviour> behaviours;
  std::vector<std::pair<std::int64_t, lida::Behaviour>> actions;
};

lida::Registry registry() {
  lida::Registry reg;
  lida::register_builtins(reg);
  reg.add_module(lida::ManifestBuilder("test.recorder", lida::TypeKind::Module, "records what it receives")
                     .provides(lida::BroadcastListener::kInterface)
                     .provides(lida::BehaviourListener::kInterface)
                     .provides(lida::ActionListener::kInterface),
                 [] { return std::make_unique<Recorder>(); });
  return reg;
}

// Keeps every event as {tick, module, event, data}.
class Collector final : public lida::EventSink {
 public:
  void on_event(const lida::Event& e) override {
    lida::Json j;
    j["tick"] = e.tick;
    j["module"] = e.module;
    j["event"] = e.kind;
    j["data"] = e.data;
    events.push_back(std::move(j));
  }
  std::vector<lida::Json> events;
};

struct Rig {
  lida::Registry reg = registry();
  std::unique_ptr<lida::Agent> agent;
  Collector sink;
  explicit Rig(const std::string& yaml) {
    auto cfg = lida::parse_agent_config(yaml, "rig.yaml", {}, reg);
    agent = std::make_unique<lida::Agent>(cfg, reg);
    agent->add_sink(&sink);
    agent->start();
  }
  ~Rig() {
    if (agent) agent->remove_sink(&sink);
  }
  template <class T>
  T& get(const std::string& name) {
    return *dynamic_cast<T*>(agent->module(name));
  }
  std::vector<lida::Json> of(const std::string& kind) const {
    std::vector<lida::Json> out;
    for (const auto& e : sink.events)
      if (e["event"] == kind) out.push_back(e);
    return out;
  }
};

// The configuration error text of an agent file that must not build.
std::string config_error(const std::string& yaml) {
  lida::Registry reg = registry();
  try {
    auto cfg = lida::parse_agent_config(yaml, "bad.yaml", {}, reg);
    lida::Agent agent(cfg, reg);
  } catch (const lida::ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

lida::Behaviour behaviour(const std::string& scheme, double activation) {
  lida::Behaviour b;
  b.scheme = scheme;
  b.action = scheme;
  b.activation = activation;
  return b;
}

std::string selection_rig(const std::string& params, int seed = 7) {
  return "seed: " + std::to_string(seed) + R"(
modules:
  - name: as
    type: lida.action_selection
    params: {ticks_per_run: 10, candidate_threshold: 0.5, refractory_ticks: 0, behaviour_decay_rate: 0, )" +
         params + R"(}
    connections: {listeners: [rec]}
  - name: rec
    type: test.recorder
)";
}

// Offers the behaviours again and selects once, `n` times; how often each scheme won.
std::map<std::string, int> draw(lida::BasicActionSelection& as, const std::vector<lida::Behaviour>& bs, int n,
                                std::vector<std::string>* sequence = nullptr) {
  std::map<std::string, int> count;
  for (int i = 0; i < n; ++i) {
    for (const auto& b : bs) as.receive_behaviour(b);
    const std::string s = as.select();
    ++count[s];
    if (sequence != nullptr) sequence->push_back(s);
  }
  return count;
}

// |observed frequency − p| within 4.5 standard errors of a binomial proportion over n draws.
void check_frequency(int observed, int n, double p) {
  const double f = static_cast<double>(observed) / n;
  const double se = std::sqrt(p * (1.0 - p) / n);
  INFO("frequency " << f << ", expected " << p << " ± " << 4.5 * se);
  CHECK(std::abs(f - p) <= 4.5 * se);
}

}  // namespace

// ---------------------------------------------------------------- action selection

TEST_CASE("action selection, softmax: frequencies over 20000 seeded draws match exp(a / T) / sum", "[action_selection]") {
  Rig rig(selection_rig("selection: softmax, temperature: 0.1"));
  auto& as = rig.get<lida::BasicActionSelection>("as");
  const std::vector<lida::Behaviour> bs{behaviour("a", 0.6), behaviour("b", 0.7), behaviour("c", 0.9),
                                        behaviour("below", 0.4)};
  const int n = 20000;
  auto count = draw(as, bs, n);
  // Candidates a, b, c (0.4 is below the threshold 0.5). Relative to c, the weights are
  // e^((0.6−0.9)/0.1) = e^−3 = 0.049787, e^−2 = 0.135335, e^0 = 1; sum 1.185122:
  // P(a) = 0.042010, P(b) = 0.114195, P(c) = 0.843795.
  CHECK(count.count("below") == 0);
  CHECK(count["a"] + count["b"] + count["c"] == n);
  check_frequency(count["a"], n, 0.049787 / 1.185122);
  check_frequency(count["b"], n, 0.135335 / 1.185122);
  check_frequency(count["c"], n, 1.0 / 1.185122);
  // Chi-square with 2 degrees of freedom below 13.8 (p = 0.001).
  double chi2 = 0.0;
  for (auto [s, w] : {std::pair{"a", 0.049787}, std::pair{"b", 0.135335}, std::pair{"c", 1.0}}) {
    const double e = n * w / 1.185122;
    chi2 += (count[s] - e) * (count[s] - e) / e;
  }
  INFO("chi-square " << chi2);
  CHECK(chi2 < 13.8);
  // The event carries the chosen one's probability.
  auto sel = rig.of("action_selected");
  REQUIRE(sel.size() == static_cast<std::size_t>(n));
  const double p = sel.back()["data"]["probability"].get<double>();
  const std::string last = sel.back()["data"]["scheme"].get<std::string>();
  CHECK(p == Approx(last == "a" ? 0.042010 : last == "b" ? 0.114195 : 0.843795).epsilon(1e-4));
  CHECK_THAT(as.summary(), Contains("(selection softmax (temperature 0.1), ties first)"));
}

TEST_CASE("action selection, ties: random splits equal best candidates about 50/50, first keeps the first",
          "[action_selection]") {
  const std::vector<lida::Behaviour> bs{behaviour("left", 0.7), behaviour("right", 0.7), behaviour("weak", 0.6)};
  const int n = 20000;
  {
    Rig rig(selection_rig("ties: random"));
    auto count = draw(rig.get<lida::BasicActionSelection>("as"), bs, n);
    CHECK(count["weak"] == 0);
    CHECK(count["left"] + count["right"] == n);
    check_frequency(count["left"], n, 0.5);  // 0.5 ± 4.5 × 0.003536 = ± 0.0159
  }
  {
    // The first in the pool wins: the selected one leaves it and comes back behind the other,
    // so with equal activations the two alternate (today's behaviour).
    Rig rig(selection_rig("ties: first"));
    std::vector<std::string> seq;
    auto count = draw(rig.get<lida::BasicActionSelection>("as"), bs, 100, &seq);
    CHECK(count["left"] == 50);
    CHECK(count["right"] == 50);
    CHECK(seq[0] == "left");
    CHECK(seq[1] == "right");
    CHECK(seq[2] == "left");
  }
}

TEST_CASE("action selection, noise: P(weaker wins) = 1 − Φ(Δ / (sd √2))", "[action_selection]") {
  Rig rig(selection_rig("noise: 0.1"));
  const int n = 20000;
  auto count = draw(rig.get<lida::BasicActionSelection>("as"), {behaviour("a", 0.6), behaviour("b", 0.7)}, n);
  // a wins when 0.6 + e1 > 0.7 + e2, e1 − e2 ~ N(0, 2 × 0.01): P = 1 − Φ(0.1 / 0.141421)
  // = 1 − Φ(0.707107) = 0.239750.
  check_frequency(count["a"], n, 0.239750);
  CHECK(count["a"] + count["b"] == n);
}

TEST_CASE("action selection, stochastic: the same seed gives the same sequence, another seed another one, "
          "the default draws nothing",
          "[action_selection]") {
  const std::vector<lida::Behaviour> bs{behaviour("a", 0.6), behaviour("b", 0.65), behaviour("c", 0.7)};
  std::vector<std::string> s1, s2, s3;
  {
    Rig rig(selection_rig("selection: softmax, temperature: 0.2", 7));
    draw(rig.get<lida::BasicActionSelection>("as"), bs, 200, &s1);
  }
  {
    Rig rig(selection_rig("selection: softmax, temperature: 0.2", 7));
    draw(rig.get<lida::BasicActionSelection>("as"), bs, 200, &s2);
  }
  {
    Rig rig(selection_rig("selection: softmax, temperature: 0.2", 8));
    draw(rig.get<lida::BasicActionSelection>("as"), bs, 200, &s3);
  }
  CHECK(s1 == s2);
  CHECK(s1 != s3);
  // Default selection: always the strongest, and the module's random stream is untouched
  // (its next number is the one a fresh agent with the same seed gives).
  Rig plain(selection_rig("", 7));
  auto& as = plain.get<lida::BasicActionSelection>("as");
  auto count = draw(as, bs, 50);
  CHECK(count["c"] == 50);
  Rig fresh(selection_rig("", 7));
  CHECK(as.ctx().rng().next_u64() == fresh.get<lida::BasicActionSelection>("as").ctx().rng().next_u64());
  CHECK(plain.of("action_selected").back()["data"].dump() ==
        R"({"scheme":"c","action":"c","activation":0.7,"threshold":0.5})");
  CHECK_THAT(as.summary(), !Contains("(selection"));
}

TEST_CASE("action selection: errors in the selection parameters", "[action_selection][config]") {
  CHECK_THAT(config_error(selection_rig("selection: softmax, temperature: 0")),
             Contains("bad.yaml:5:138: modules[0].params.temperature: must be greater than 0 for selection: softmax"));
  CHECK_THAT(config_error(selection_rig("selection: softmax, noise: 0.1")),
             Contains("modules[0].params.noise: is for selection: max; softmax draws its own randomness"));
  CHECK_THAT(config_error(selection_rig("selection: greedy")), Contains("modules[0].params.selection"));
  CHECK_THAT(config_error(selection_rig("ties: last")), Contains("modules[0].params.ties"));
}

// ---------------------------------------------------------------- neighbourhood and attention

namespace {

// x → a → b → c → d, e alone, c → a closes a cycle back.
lida::NodeStructure chain() {
  lida::NodeStructure ns;
  ns.add_node("x", 0.2);
  ns.add_node("a", 0.9);
  ns.add_node("b", 0.8);
  ns.add_node("c", 0.3);
  ns.add_node("d", 0.7);
  ns.add_node("e", 1.0);
  ns.add_link("x", "a", "lateral");
  ns.add_link("a", "b", "lateral");
  ns.add_link("b", "c", "feature-of");
  ns.add_link("c", "d", "lateral");
  ns.add_link("c", "a", "causes");
  return ns;
}

std::vector<std::string> labels(const lida::NodeStructure& ns) {
  std::vector<std::string> out;
  for (const auto& n : ns.nodes()) out.push_back(n.label);
  return out;
}

std::vector<std::string> link_names(const lida::NodeStructure& ns) {
  std::vector<std::string> out;
  for (const auto& l : ns.links()) out.push_back(l.source + ">" + l.sink);
  return out;
}

using Strings = std::vector<std::string>;

}  // namespace

TEST_CASE("node structure: the neighbourhood of nodes, by depth, both link directions, with a threshold",
          "[node_structure]") {
  const lida::NodeStructure ns = chain();
  // depth 0: the origin alone, no link.
  CHECK(labels(ns.neighbourhood({"a"}, 0)) == Strings{"a"});
  CHECK(ns.neighbourhood({"a"}, 0).links().empty());
  // depth 1 from a: x (a's source), b (its sink), c (c → a): the links among them.
  auto d1 = ns.neighbourhood({"a"}, 1);
  CHECK(labels(d1) == Strings{"x", "a", "b", "c"});
  CHECK(link_names(d1) == Strings{"x>a", "a>b", "b>c", "c>a"});
  // depth 2 adds d (through c); e is never reached.
  auto d2 = ns.neighbourhood({"a"}, 2);
  CHECK(labels(d2) == Strings{"x", "a", "b", "c", "d"});
  CHECK(link_names(d2) == Strings{"x>a", "a>b", "b>c", "c>d", "c>a"});
  // Neighbours below 0.5 are neither taken nor followed: x (0.2), c (0.3); so d is not reached.
  auto t = ns.neighbourhood({"a"}, 3, 0.5);
  CHECK(labels(t) == Strings{"a", "b"});
  CHECK(link_names(t) == Strings{"a>b"});
  // An origin below the threshold is still taken (c, 0.3); its neighbours b (0.8) and a (0.9,
  // through c → a) reach 0.75, d (0.7) does not; a missing origin is skipped.
  CHECK(labels(ns.neighbourhood({"c", "nowhere"}, 1, 0.75)) == Strings{"a", "b", "c"});
  // The copies keep activation and salience.
  CHECK(d1.find("b")->act.activation() == Approx(0.8));
  CHECK(ns.neighbourhood({"e"}, 5).size() == 1);
}

namespace {

// A workspace that keeps its CSM (no decay), a global workspace that broadcasts any coalition
// at once, and the attention module with `codelets` (and `extra` parameters).
std::string attention_rig(const std::string& codelets, const std::string& extra = "") {
  return R"(modules:
  - name: ws
    type: lida.workspace
    params: {decay_rate: 0.0}
  - name: gw
    type: lida.global_workspace
    params: {individual_threshold: 0.0, refractory_ticks: 0, coalition_decay_rate: 0, no_coalition_ticks: 100000, no_broadcast_ticks: 100000}
    connections: {listeners: [att, rec]}
  - name: att
    type: lida.attention
    params:
      codelets:
)" + codelets + extra +
         R"(
    connections: {workspace: ws, global_workspace: gw}
  - name: rec
    type: test.recorder
)";
}

}  // namespace

TEST_CASE("attention, neighbourhood codelet: the sought node and its linked neighbours at depth 1 and 2",
          "[attention]") {
  for (int depth : {1, 2}) {
    Rig rig(attention_rig("        - {name: seek-a, kind: neighbourhood, seeks: [a], depth: " + std::to_string(depth) +
                          ", base_level: 0.5, ticks_per_run: 5, refractory: 50}"));
    rig.get<lida::WorkspaceModule>("ws").receive_percept(chain());
    rig.agent->run_ticks(5);  // the CSM update (tick 5, phase 20), then the codelet (phase 30)
    auto& rec = rig.get<Recorder>("rec");
    REQUIRE(rec.broadcasts.size() == 1);
    const lida::Coalition& c = rec.broadcasts[0].second;
    CHECK(c.codelet == "seek-a");
    if (depth == 1) {
      CHECK(labels(c.content) == Strings{"x", "a", "b", "c"});
      CHECK(link_names(c.content) == Strings{"x>a", "a>b", "b>c", "c>a"});
      // 0.5 × mean(0.2, 0.9, 0.8, 0.3) / 2 = 0.5 × 0.55 / 2 = 0.1375
      CHECK(c.activation == Approx(0.1375));
    } else {
      CHECK(labels(c.content) == Strings{"x", "a", "b", "c", "d"});
      CHECK(link_names(c.content) == Strings{"x>a", "a>b", "b>c", "c>d", "c>a"});
      // 0.5 × mean(0.2, 0.9, 0.8, 0.3, 0.7) / 2 = 0.5 × 0.58 / 2 = 0.145
      CHECK(c.activation == Approx(0.145));
    }
    auto ev = rig.of("coalition");
    REQUIRE(ev.size() == 1);
    CHECK(ev[0]["data"]["links"][0].dump() == R"({"source":"x","sink":"a","category":"lateral"})");
    CHECK_THAT(rig.get<lida::AttentionModule>("att").summary(),
               Contains("seek-a (seeks a, neighbourhood depth " + std::to_string(depth)));
  }
}

TEST_CASE("attention, neighbourhood codelet: nothing while a sought node is missing, a basic coalition has no links",
          "[attention]") {
  Rig rig(attention_rig("        - {name: seek-az, kind: neighbourhood, seeks: [a, z], ticks_per_run: 5}\n"
                        "        - {name: seek-b, seeks: [b], ticks_per_run: 5}"));
  rig.get<lida::WorkspaceModule>("ws").receive_percept(chain());
  rig.agent->run_ticks(5);
  auto ev = rig.of("coalition");
  REQUIRE(ev.size() == 1);
  CHECK(ev[0]["data"]["codelet"] == "seek-b");
  CHECK(ev[0]["data"].dump() == R"({"codelet":"seek-b","activation":0.2,"content":{"b":0.8}})");  // 0.5 × 0.8 / 2
}

TEST_CASE("attention, default codelet: the most active CSM node at or above its threshold", "[attention]") {
  SECTION("depth 0: the node alone") {
    Rig rig(attention_rig("        - {name: any, kind: default, base_level: 0.4, ticks_per_run: 5}"));
    lida::NodeStructure ns = chain();
    ns.remove("e");  // e (1.0) would win; without it a (0.9) does
    rig.get<lida::WorkspaceModule>("ws").receive_percept(ns);
    rig.agent->run_ticks(5);
    auto& rec = rig.get<Recorder>("rec");
    REQUIRE(rec.broadcasts.size() == 1);
    CHECK(labels(rec.broadcasts[0].second.content) == Strings{"a"});
    CHECK(rec.broadcasts[0].second.activation == Approx(0.4 * 0.9 / 2));  // 0.18
  }
  SECTION("depth 1: its neighbours at or above the threshold too") {
    Rig rig(attention_rig("        - {name: any, kind: default, depth: 1, attention_threshold: 0.75, ticks_per_run: 5}"));
    lida::NodeStructure ns = chain();
    ns.remove("e");
    rig.get<lida::WorkspaceModule>("ws").receive_percept(ns);
    rig.agent->run_ticks(5);
    auto& rec = rig.get<Recorder>("rec");
    REQUIRE(rec.broadcasts.size() == 1);
    // a (0.9) chosen; of its neighbours x (0.2), b (0.8), c (0.3) only b reaches 0.75.
    CHECK(labels(rec.broadcasts[0].second.content) == Strings{"a", "b"});
    CHECK(link_names(rec.broadcasts[0].second.content) == Strings{"a>b"});
    CHECK(rec.broadcasts[0].second.activation == Approx(0.5 * (0.9 + 0.8) / 2 / 2));  // 0.425
  }
  SECTION("nothing at or above the threshold: no coalition") {
    Rig rig(attention_rig("        - {name: any, kind: default, attention_threshold: 0.95, ticks_per_run: 5}"));
    lida::NodeStructure ns = chain();
    ns.remove("e");
    rig.get<lida::WorkspaceModule>("ws").receive_percept(ns);
    rig.agent->run_ticks(20);
    CHECK(rig.of("coalition").empty());
    CHECK_THAT(rig.get<lida::AttentionModule>("att").summary(), Contains("any (default: most active ≥ 0.95, depth 0"));
  }
}

TEST_CASE("attention, learning: the winning codelet's base level is reinforced, all decay every tick", "[attention]") {
  Rig rig(attention_rig("        - {name: seek-a, seeks: [a], base_level: 0.5, ticks_per_run: 5, refractory: 20}\n"
                        "        - {name: seek-q, seeks: [q], base_level: 0.3, ticks_per_run: 5, refractory: 20}",
                        "\n      learning: {reinforcement: 0.1, decay: linear, decay_rate: 0.001}"));
  lida::NodeStructure ns;
  ns.add_node("a", 1.0);
  rig.get<lida::WorkspaceModule>("ws").receive_percept(ns);
  auto& att = rig.get<lida::AttentionModule>("att");
  rig.agent->run_ticks(150);
  // The base level decays 0.001 per tick from tick 1; seek-a forms a coalition at ticks 5, 25,
  // 45, … (refractory 20), which is broadcast at once and reinforced by +0.1 (clamped at 1):
  //   tick 5:   0.5   − 0.005 = 0.495 → 0.595      tick 85:  0.815 → 0.915
  //   tick 25:  0.595 − 0.020 = 0.575 → 0.675      tick 105: 0.895 → 0.995
  //   tick 45:  0.655 → 0.755                      tick 125: 0.975 → 1.0 (clamped)
  //   tick 65:  0.735 → 0.835                      tick 145: 0.980 → 1.0
  // and by tick 150 it has decayed to 1.0 − 0.005 = 0.995. seek-q never forms (no q):
  // 0.3 − 0.150 = 0.15.
  const std::vector<double> before{0.495, 0.575, 0.655, 0.735, 0.815, 0.895, 0.975, 0.980};
  const std::vector<double> after{0.595, 0.675, 0.755, 0.835, 0.915, 0.995, 1.0, 1.0};
  auto ev = rig.of("codelet_learning");
  REQUIRE(ev.size() == 8);
  auto coalitions = rig.of("coalition");
  REQUIRE(coalitions.size() == 8);
  for (std::size_t i = 0; i < 8; ++i) {
    INFO("learning event " << i);
    CHECK(ev[i]["tick"] == static_cast<std::int64_t>(5 + 20 * i));
    CHECK(ev[i]["data"]["codelet"] == "seek-a");
    CHECK(ev[i]["data"]["before"].get<double>() == Approx(before[i]));
    CHECK(ev[i]["data"]["base_level"].get<double>() == Approx(after[i]));
    // The coalition carries the base level before the reinforcement: 1.0 × base / 2.
    CHECK(coalitions[i]["data"]["activation"].get<double>() == Approx(before[i] / 2));
  }
  CHECK(att.base_levels()[0] == Approx(0.995));
  CHECK(att.base_levels()[1] == Approx(0.15));
  CHECK(att.codelets()[0]->won() == 8);
  CHECK_THAT(att.summary(), Contains("won 8"));
  CHECK_THAT(att.summary(), Contains("learning: reinforcement 0.1"));
  // The learned base levels survive a new trial.
  rig.agent->reset_trial({});
  CHECK(att.codelets()[0]->base_level_activation() == Approx(0.995));
}

TEST_CASE("attention: errors in the codelet kinds and the learning map", "[attention][config]") {
  auto err = [](const std::string& codelet, const std::string& extra = "") {
    return config_error(attention_rig("        - " + codelet, extra));
  };
  CHECK_THAT(err("{kind: nearby, seeks: [a]}"),
             Contains("bad.yaml:13:18: modules[2].params.codelets[0].kind: expected one of basic, neighbourhood, default, got \"nearby\""));
  CHECK_THAT(err("{kind: default, seeks: [a]}"),
             Contains("modules[2].params.codelets[0].seeks: a default codelet seeks nothing: it takes the most active node of the CSM"));
  CHECK_THAT(err("{seeks: [a], depth: 2}"), Contains("modules[2].params.codelets[0].depth: depth is for kind: neighbourhood or default"));
  CHECK_THAT(err("{kind: neighbourhood, seeks: [a], depth: -1}"), Contains("modules[2].params.codelets[0].depth"));
  CHECK_THAT(err("{seeks: [a]}", "\n      learning: {decay: linear}"),
             Contains("modules[2].params.learning: missing required key 'reinforcement'"));
  // Learning credits the winner by name: two codelets of one name are refused, whether the
  // name was given or made (a basic and a neighbourhood codelet seeking a are both attend-a).
  CHECK_THAT(err("{name: x, seeks: [a]}\n        - {name: x, seeks: [b]}"),
             Contains("bad.yaml:14:18: modules[2].params.codelets[1].name: duplicate codelet name 'x'"));
  CHECK_THAT(err("{seeks: [a]}\n        - {kind: neighbourhood, seeks: [a]}"),
             Contains("modules[2].params.codelets[1]: duplicate codelet name 'attend-a' (the name made for it): give it a name"));
}

// ---------------------------------------------------------------- procedural learning

namespace {

std::string procedural_rig(const std::string& params) {
  return R"(modules:
  - name: pm
    type: lida.procedural_memory
    params:
      schemes:
        - {name: eat, context: [foodFront], action: eat, adding: [full], deleting: [foodFront], base_level: 0.5}
        - {name: turn, context: [foodFront], action: turn, result: [wall], base_level: 0.5}
)" + params + R"(
    connections: {action_selection: [rec]}
  - name: rec
    type: test.recorder
)";
}

lida::Coalition broadcast_of(const std::vector<std::string>& nodes) {
  lida::Coalition c;
  for (const auto& n : nodes) c.content.add_node(n, 1.0);
  c.activation = 0.5;
  c.codelet = "test";
  return c;
}

// Runs the agent to `tick` (from where it is).
void to_tick(Rig& rig, std::int64_t tick) { rig.agent->run_ticks(tick - rig.agent->current_tick()); }

}  // namespace

TEST_CASE("procedural memory: adding and deleting lists go into the behaviour, learning off changes nothing",
          "[procedural_memory]") {
  Rig rig(procedural_rig(""));
  auto& pm = rig.get<lida::ProceduralMemoryModule>("pm");
  auto& rec = rig.get<Recorder>("rec");
  to_tick(rig, 10);
  pm.receive_broadcast(broadcast_of({"foodFront"}));
  REQUIRE(rec.behaviours.size() == 2);
  CHECK(rec.behaviours[0].adding == Strings{"full"});
  CHECK(rec.behaviours[0].deleting == Strings{"foodFront"});
  CHECK(rec.behaviours[1].adding.empty());
  pm.receive_action(rec.behaviours[0]);
  CHECK(pm.pending().empty());
  to_tick(rig, 15);
  pm.receive_broadcast(broadcast_of({"full"}));
  CHECK(pm.schemes()[0].base_level == 0.5);
  CHECK(rig.of("scheme_learning").empty());
  CHECK_THAT(pm.summary(), Contains("[eat: foodFront → eat +full -foodFront]"));
}

TEST_CASE("procedural learning: reinforced when the result follows within the window, weakened when it does not",
          "[procedural_memory]") {
  Rig rig(procedural_rig(
      "      learning: {reinforcement: 0.1, decay: linear, decay_rate: 0.001}\n"
      "      learning_window: 10\n"
      "      weakening: 0.5"));
  auto& pm = rig.get<lida::ProceduralMemoryModule>("pm");
  auto eat = [&] {
    lida::Behaviour b;
    b.scheme = "eat";
    b.action = "eat";
    pm.receive_action(b);
  };
  const auto base = [&] { return pm.schemes()[0].base_level; };
  // Base 0.5, decaying 0.001 per tick from tick 1.
  to_tick(rig, 10);
  eat();                                                // selected at tick 10 (base 0.490)
  to_tick(rig, 12);
  pm.receive_broadcast(broadcast_of({"foodFront"}));    // no result yet: still waiting
  CHECK(pm.pending().size() == 1);
  to_tick(rig, 15);
  pm.receive_broadcast(broadcast_of({"full"}));         // full appeared, foodFront gone
  CHECK(base() == Approx(0.485 + 0.1));                 // 0.5 − 15 × 0.001 = 0.485 → 0.585
  CHECK(pm.pending().empty());
  to_tick(rig, 20);
  eat();                                                // selected at tick 20
  to_tick(rig, 25);
  pm.receive_broadcast(broadcast_of({"full", "foodFront"}));  // foodFront still there: no result
  to_tick(rig, 30);
  CHECK(pm.pending().size() == 1);                      // tick 30 − 20 = 10: still in the window
  to_tick(rig, 31);                                     // 11 > 10: the window has passed
  // 0.585 − 16 × 0.001 = 0.569, then excited by −0.5 × 0.1: 0.519.
  CHECK(base() == Approx(0.519));
  CHECK(pm.pending().empty());
  to_tick(rig, 40);
  eat();
  to_tick(rig, 42);
  pm.receive_broadcast(broadcast_of({"full", "tired"}));
  CHECK(base() == Approx(0.519 - 0.011 + 0.1));          // 0.508 → 0.608
  to_tick(rig, 50);
  CHECK(base() == Approx(0.600));
  // The other scheme only decayed: 0.5 − 50 × 0.001.
  CHECK(pm.schemes()[1].base_level == Approx(0.45));

  auto ev = rig.of("scheme_learning");
  REQUIRE(ev.size() == 3);
  CHECK(ev[0]["tick"] == 15);
  CHECK(ev[0]["data"]["outcome"] == "reinforced");
  CHECK(ev[0]["data"]["selected_tick"] == 10);
  CHECK(ev[0]["data"]["before"].get<double>() == Approx(0.485));
  CHECK(ev[1]["tick"] == 31);
  CHECK(ev[1]["data"]["outcome"] == "weakened");
  CHECK(ev[1]["data"]["base_level"].get<double>() == Approx(0.519));
  CHECK(ev[2]["data"]["outcome"] == "reinforced");
  CHECK_THAT(pm.summary(), Contains("window 10 ticks, 0 waiting for their result"));
  CHECK_THAT(pm.summary(), Contains("-foodFront; base 0.6"));
  // The learned base levels survive a new trial; what was waiting does not.
  eat();
  rig.agent->reset_trial({});
  CHECK(pm.pending().empty());
  CHECK(pm.schemes()[0].base_level == Approx(0.600));
}

TEST_CASE("procedural learning: the learning curve over repeated trials with a sigmoid excite", "[procedural_memory]") {
  // The scheme `turn` has no adding list, so its result [wall] is what is expected. Without
  // decay and with a sigmoid excite of slope 1 and reinforcement 0.1, after n successful
  // trials the base level is σ(σ⁻¹(0.5) + 0.1 n) = σ(0.1 n) = 1 / (1 + e^(−0.1 n)):
  // 0.524979, 0.549834, 0.574443, 0.598688, 0.622459, ..., σ(1.0) = 0.731059.
  Rig rig(procedural_rig("      learning: {reinforcement: 0.1, excite: sigmoid}\n      learning_window: 5"));
  auto& pm = rig.get<lida::ProceduralMemoryModule>("pm");
  auto& rec = rig.get<Recorder>("rec");
  std::vector<double> curve;
  for (int trial = 1; trial <= 10; ++trial) {
    rec.behaviours.clear();
    to_tick(rig, 10 * trial);
    pm.receive_broadcast(broadcast_of({"foodFront"}));
    REQUIRE(rec.behaviours.size() == 2);
    // The behaviour's activation is the base level (× the context's activation 1).
    CHECK(rec.behaviours[1].activation == Approx(1.0 / (1.0 + std::exp(-0.1 * (trial - 1)))));
    pm.receive_action(rec.behaviours[1]);
    to_tick(rig, 10 * trial + 3);
    pm.receive_broadcast(broadcast_of({"wall"}));
    curve.push_back(pm.schemes()[1].base_level);
  }
  for (int n = 1; n <= 10; ++n) {
    INFO("trial " << n);
    CHECK(curve[n - 1] == Approx(1.0 / (1.0 + std::exp(-0.1 * n))));
  }
  CHECK(curve[9] == Approx(0.731059).epsilon(1e-5));
  // The eat scheme was never selected: unchanged.
  CHECK(pm.schemes()[0].base_level == 0.5);
  // A broadcast outside the window does not count (window 5: the selection at 110 waits
  // until 115; at 116 it has expired, here without weakening).
  to_tick(rig, 110);
  pm.receive_action(rec.behaviours[1]);
  to_tick(rig, 116);
  pm.receive_broadcast(broadcast_of({"wall"}));
  CHECK(pm.schemes()[1].base_level == Approx(curve[9]));
  auto ev = rig.of("scheme_learning");
  REQUIRE(ev.size() == 11);
  CHECK(ev.back()["data"]["outcome"] == "expired");
  CHECK(ev.back()["tick"] == 116);
}

TEST_CASE("procedural memory: errors in the lists and the learning parameters", "[procedural_memory][config]") {
  auto err = [](const std::string& scheme, const std::string& params) {
    return config_error(R"(modules:
  - name: pm
    type: lida.procedural_memory
    params:
      schemes:
        - )" + scheme + "\n" + params + R"(
    connections: {action_selection: [rec]}
  - name: rec
    type: test.recorder
)");
  };
  CHECK_THAT(err("{name: eat, context: [food], action: eat, adding: [full], deleting: [full]}", ""),
             Contains("bad.yaml:6:79: modules[0].params.schemes[0].deleting: 'full' is in both the adding and the deleting list"));
  CHECK_THAT(err("{name: eat, context: [food], action: eat, adding: {full: 1}}", ""),
             Contains("modules[0].params.schemes[0].adding"));
  CHECK_THAT(err("{name: eat, context: [food], action: eat}", "      weakening: 0.5"),
             Contains("modules[0].params.weakening: needs a learning map (the weakening is a share of its reinforcement)"));
  CHECK_THAT(err("{name: eat, context: [food], action: eat}", "      learning: {reinforcement: 0.1, excite: steep}"),
             Contains("modules[0].params.learning.excite"));
  CHECK_THAT(err("{name: eat, context: [food], action: eat}", "      learning_window: 0"),
             Contains("modules[0].params.learning_window"));
}
