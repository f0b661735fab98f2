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
