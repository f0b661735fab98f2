// The η policies of lida.lift_sms, selected by name in the lifting agent's file: every policy
// kalman_sms offers runs trials here too, learning from the error at the tone.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <catch2/catch.hpp>
#include <spdlog/sinks/null_sink.h>

#include <lida/agent.hpp>
#include <lida/estimation/learning_rate.hpp>
#include <lida/lift_sms.hpp>

namespace {

const std::string kAgentFile = std::string(LIDA_SOURCE_DIR) + "/config/agents/lifting.yaml";

struct Collect : lida::EventSink {
  std::vector<lida::Event> trial_eta, updates;
  std::int64_t lift_ticks = -1;
  bool wants(const std::string& kind) const override {
    return kind == "trial_eta" || kind == "memory_update" || kind == "estimate";
  }
  void on_event(const lida::Event& e) override {
    if (e.kind == "trial_eta") trial_eta.push_back(e);
    if (e.kind == "memory_update") updates.push_back(e);
    if (e.kind == "estimate") lift_ticks = e.data.at("lift_ticks").get<std::int64_t>();
  }
};

// Runs `trials` lifts of 0.2 kg from the post-grasp state as the paper's protocol does: the
// tone at lift tick 30, the actual tip height shown after it, the trial ended by the reset.
Collect run_trials(const std::vector<std::string>& sets, int trials) {
  lida::Registry reg;
  lida::register_builtins(reg);
  std::vector<lida::Override> ovs{lida::parse_override("world.params.tone_tick=0")};
  for (const auto& s : sets) ovs.push_back(lida::parse_override(s));
  const lida::AgentConfig cfg = lida::load_agent_config(kAgentFile, ovs, reg);
  lida::Agent agent(cfg, reg, std::make_shared<spdlog::sinks::null_sink_mt>());
  Collect c;
  agent.add_sink(&c);
  const std::size_t tone = agent.world()->signal_index("tone");
  const std::size_t feedback = agent.world()->signal_index("feedback.tip_z");
  // Not started before the first trial: its first tick starts it (one trial_eta per trial).
  for (int k = 0; k < trials; ++k) {
    lida::TrialSettings settings;
    settings.seed = static_cast<std::uint64_t>(k + 1);
    settings.values = {{"object.mass", 0.2}, {"start.grasped", 1.0}};
    agent.reset_trial(settings);
    agent.world()->signal(tone, 0.0);
    c.lift_ticks = -1;
    agent.run_until([&] { return c.lift_ticks >= 29; }, 400);
    agent.world()->signal(tone, 1.0);
    agent.run_ticks(3);
    agent.world()->signal(feedback, agent.world()->truth_value("tip.z"));
    agent.run_ticks(2);
    agent.world()->signal(tone, 0.0);
    agent.world()->signal(feedback, std::nan(""));
  }
  agent.reset_trial(lida::TrialSettings{});  // ends the last trial
  agent.stop();
  agent.remove_sink(&c);
  return c;
}

double sign(double x) { return (x > 0.0) - (x < 0.0); }

}  // namespace

TEST_CASE("lift_sms with sign_agreement: w moves by sign_step per agreeing or disagreeing pair of errors", "[lift_sms][eta]") {
  const Collect c = run_trials({"modules.sms.params.eta_policy=sign_agreement", "modules.sms.params.eta_params={sign_step: 0.25}"}, 3);
  REQUIRE(c.trial_eta.size() == 4);  // three trials and the one the last reset starts
  REQUIRE(c.updates.size() == 3);
  CHECK(c.trial_eta[0].data["policy"] == "sign_agreement");
  CHECK(c.trial_eta[0].data["eta"].get<double>() == 1.0);  // w = 0
  double w = 0.0, last = 0.0;
  for (std::size_t k = 0; k < c.updates.size(); ++k) {
    const double e = c.updates[k].data["error_m"].get<double>();
    REQUIRE(e != 0.0);
    if (k > 0) w = std::clamp(w + 0.25 * sign(e) * sign(last), -1.0, 1.0);
    last = e;
    INFO("trial " << k << ": error " << e);
    CHECK(c.updates[k].data["w"].get<double>() == Approx(w).margin(1e-12));
    const double eta = lida::estimation::learning_rate_from_status(w, 6.0);
    CHECK(c.updates[k].data["next_eta"].get<double>() == Approx(eta).margin(1e-12));
    CHECK(c.trial_eta[k + 1].data["eta"].get<double>() == Approx(eta).margin(1e-12));
  }
}

TEST_CASE("lift_sms with fading_memory: n and s fade by the forgetting factor per counted error", "[lift_sms][eta]") {
  const Collect c = run_trials({"modules.sms.params.eta_policy=fading_memory", "modules.sms.params.eta_params={forgetting: 0.5}"}, 3);
  REQUIRE(c.updates.size() == 3);
  double n = 0.0, s = 0.0, last = 0.0;
  for (std::size_t k = 0; k < c.updates.size(); ++k) {
    const double e = c.updates[k].data["error_m"].get<double>();
    REQUIRE(e != 0.0);
    s = 0.5 * s + (last != 0.0 && sign(e) != sign(last) ? 1.0 : 0.0);
    n = 0.5 * n + 1.0;
    last = e;
    CHECK(c.updates[k].data["n"].get<double>() == Approx(n).margin(1e-12));
    CHECK(c.updates[k].data["s"].get<double>() == Approx(s).margin(1e-12));
    CHECK(c.trial_eta[k + 1].data["n"].get<double>() == Approx(n).margin(1e-12));
    CHECK(c.trial_eta[k + 1].data["eta"].get<double>() == Approx(lida::estimation::learning_rate(n, s, 6.0)).margin(1e-12));
  }
  // After three errors: n = 1 + 0.5 + 0.25.
  CHECK(n == 1.75);
}

TEST_CASE("lift_sms with fixed η: every trial at eta, nothing learnt", "[lift_sms][eta]") {
  const Collect c = run_trials({"modules.sms.params.eta_policy=fixed", "modules.sms.params.eta=0.8"}, 2);
  REQUIRE(c.trial_eta.size() == 3);
  for (const auto& e : c.trial_eta) {
    CHECK(e.data["eta"].get<double>() == 0.8);
    CHECK(e.data["n"].get<double>() == 0.0);
    CHECK(e.data["s"].get<double>() == 0.0);
  }
  CHECK(c.updates.empty());
}
