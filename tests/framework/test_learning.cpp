#include <cmath>

#include <catch2/catch.hpp>

#include <lida/agent.hpp>
#include <lida/config.hpp>
#include <lida/learning.hpp>
#include <lida/registry.hpp>

using Catch::Matchers::Contains;

namespace {

// A module whose only parameter is a `learning` map, read as every learning module reads it.
class Learner final : public lida::Module {
 public:
  void configure(const lida::Params& p, lida::Diagnostics& diag) override {
    learning = lida::BaseLevelLearning::read(p, "learning", diag);
  }
  lida::BaseLevelLearning learning;
};

lida::Registry learner_registry() {
  lida::Registry reg;
  reg.add_module(lida::ManifestBuilder("test.learner", lida::TypeKind::Module, "reads a learning map")
                     .param_yaml("learning", false, lida::BaseLevelLearning::kDescription),
                 [] { return std::make_unique<Learner>(); });
  return reg;
}

// The learning read from `params` (the text after "params: "), in an agent of one module.
lida::BaseLevelLearning read_learning(const std::string& params) {
  lida::Registry reg = learner_registry();
  auto cfg = lida::parse_agent_config("modules:\n  - name: l\n    type: test.learner\n    params: " + params + "\n",
                                      "learn.yaml", {}, reg);
  lida::Agent agent(cfg, reg);
  return dynamic_cast<Learner*>(agent.module("l"))->learning;
}

// The text of the configuration error that reading `params` gives.
std::string learning_error(const std::string& params) {
  try {
    (void)read_learning(params);
  } catch (const lida::ConfigError& e) {
    return e.what();
  }
  FAIL("expected a configuration error for " << params);
  return {};
}

}  // namespace

TEST_CASE("base-level learning that is off leaves the base level alone", "[learning]") {
  const lida::BaseLevelLearning off;
  CHECK_FALSE(off.enabled());
  CHECK(off.reinforce(0.3) == 0.3);
  CHECK(off.decay(0.3, 100) == 0.3);
  CHECK(off.describe() == "off");
}

TEST_CASE("base-level learning: an absent or null map reads as off", "[learning]") {
  CHECK_FALSE(read_learning("{}").enabled());
  CHECK_FALSE(read_learning("{learning: null}").enabled());
}

TEST_CASE("base-level learning: linear reinforcement and linear decay", "[learning]") {
  const auto l = read_learning("{learning: {reinforcement: 0.1, excite: linear, decay: linear, decay_rate: 0.01}}");
  REQUIRE(l.enabled());
  CHECK(l.reinforcement() == Approx(0.1));
  CHECK(l.reinforce(0.2) == Approx(0.3));          // 0.2 + 0.1
  CHECK(l.reinforce(0.2, 0.5) == Approx(0.25));    // 0.2 + 0.1 × 0.5
  CHECK(l.reinforce(0.95) == Approx(1.0));         // 1.05 clamped to 1
  CHECK(l.decay(0.5, 10) == Approx(0.4));          // 0.5 − 10 × 0.01
  CHECK(l.decay(0.05, 10) == Approx(0.0));         // 0.05 − 0.1 clamped to 0
  CHECK(l.describe() == "reinforcement 0.1, excite linear, decay linear(0.01)");
}

TEST_CASE("base-level learning: sigmoid reinforcement and exponential decay", "[learning]") {
  const auto l = read_learning(
      "{learning: {reinforcement: 0.25, excite: sigmoid, slope: 2, decay: exponential, decay_rate: 0.1}}");
  REQUIRE(l.enabled());
  // σ(σ⁻¹(0.5) + 2 × 0.25) = σ(0 + 0.5) = 1 / (1 + e^−0.5) = 0.6224593
  CHECK(l.reinforce(0.5) == Approx(0.6224593));
  // σ⁻¹(0.6224593) = 0.5, + 0.5 → σ(1) = 0.7310586
  CHECK(l.reinforce(l.reinforce(0.5)) == Approx(0.7310586));
  CHECK(l.decay(0.5, 10) == Approx(0.5 * std::exp(-1.0)));  // 0.5 · e^(−0.1·10) = 0.1839397
  CHECK(l.describe() == "reinforcement 0.25, excite sigmoid(2), decay exponential(0.1)");
}

TEST_CASE("base-level learning: the defaults are linear excitation and no decay", "[learning]") {
  const auto l = read_learning("{learning: {reinforcement: 0.1}}");
  REQUIRE(l.enabled());
  CHECK(l.reinforce(0.0) == Approx(0.1));
  CHECK(l.decay(0.5, 1000) == 0.5);
  CHECK(l.describe() == "reinforcement 0.1, excite linear, decay none");
}

TEST_CASE("base-level learning: errors in the learning map are located", "[learning][config]") {
  CHECK_THAT(learning_error("{learning: 0.1}"),
             Contains("learn.yaml:4:24: modules[0].params.learning: expected a map {reinforcement, excite, slope, "
                      "decay, decay_rate}"));
  CHECK_THAT(learning_error("{learning: {excite: linear}}"),
             Contains("learn.yaml:4:24: modules[0].params.learning: missing required key 'reinforcement'"));
  CHECK_THAT(learning_error("{learning: {reinforcement: 1.5}}"),
             Contains("learn.yaml:4:40: modules[0].params.learning.reinforcement: expected a number in [0, 1], got 1.5"));
  CHECK_THAT(learning_error("{learning: {reinforcement: 0.1, excite: sigmod}}"),
             Contains("learn.yaml:4:53: modules[0].params.learning.excite: unknown excite strategy 'sigmod' "
                      "(expected linear or sigmoid)"));
  CHECK_THAT(learning_error("{learning: {reinforcement: 0.1, decay: fast}}"),
             Contains("learn.yaml:4:52: modules[0].params.learning.decay: unknown decay strategy 'fast' (expected "
                      "linear, exponential or none)"));
  CHECK_THAT(learning_error("{learning: {reinforcement: 0.1, decay_rat: 0.1}}"),
             Contains("modules[0].params.learning.decay_rat: unknown key 'decay_rat' (did you mean 'decay_rate'?)"));
}
