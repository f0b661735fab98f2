// The Kalman-filter sensory-motor system: its estimate against an independent filter fed the
// same inputs, η fixed within a trial and computed from n and s, the memory updated from the
// feedback at the trial's end.
#include <cmath>

#include <catch2/catch.hpp>

#include <lida/agent.hpp>
#include <lida/kalman_sms.hpp>

namespace {

// A damped point mass (m = 1 kg, b = 2 N·s/m, dt = 0.01 s, semi-implicit Euler), sensed
// without noise; `feedback` shows the true position too (as vision after a trial would).
class TestHand final : public lida::World {
 public:
  void configure(const lida::Params&, lida::Diagnostics&) override {}
  void reset(const lida::TrialSettings&) override { x_ = v_ = u_ = 0.0; }
  void advance() override {
    v_ += (u_ - 2.0 * v_) / 1.0 * 0.01;
    x_ += v_ * 0.01;
  }
  const std::vector<lida::Channel>& sensors() const override { return sensors_; }
  const std::vector<lida::Channel>& actuators() const override { return actuators_; }
  const std::vector<lida::Channel>& truths() const override { return truths_; }
  void sense(std::vector<double>& out) const override { out = {x_, x_}; }
  void command(std::size_t, double value) override { u_ = value; }
  void truth(std::vector<double>& out) const override { out = {x_}; }
  std::string summary() const override { return "test hand"; }

 private:
  double x_ = 0, v_ = 0, u_ = 0;
  std::vector<lida::Channel> sensors_{{"position", "m", ""}, {"feedback", "m", ""}};
  std::vector<lida::Channel> actuators_{{"force", "N", ""}};
  std::vector<lida::Channel> truths_{{"position", "m", ""}};
};

struct Collect : lida::EventSink {
  std::vector<lida::Event> events;
  void on_event(const lida::Event& e) override { events.push_back(e); }
};

const char* kAgent = R"(world: {type: test.hand}
modules:
  - name: sm
    type: lida.sensory_memory
    params: {ticks_per_run: 1}
  - name: ltm
    type: lida.long_term_memory
    params: {variables: {n: 0, s: 0, c: 0}}
  - name: sms
    type: lida.kalman_sms
    params:
      believed_mass: 0.7
      believed_damping: 2.0
      dt: 0.01
      feedback: feedback
      autostart: move
      templates:
        move:
          layers: [{name: push, start: push, states: {push: {command: {force: 0.3}}}}]
    connections: {sensory_memory: sm, long_term_memory: ltm}
tasks:
  - {type: lida.sms_control, module: sms, ticks_per_run: 1, phase: 70}
)";

struct Rig {
  lida::Registry reg;
  std::unique_ptr<lida::Agent> agent;
  Collect sink;
  Rig() {
    lida::register_builtins(reg);
    reg.add_world(lida::ManifestBuilder("test.hand", lida::TypeKind::World, "test hand"),
                  [] { return std::make_unique<TestHand>(); });
    agent = std::make_unique<lida::Agent>(lida::parse_agent_config(kAgent, "hand.yaml", {}, reg), reg);
    agent->add_sink(&sink);
  }
  lida::KalmanSensoryMotorSystem& sms() { return *dynamic_cast<lida::KalmanSensoryMotorSystem*>(agent->module("sms")); }
  lida::LongTermMemory& ltm() { return *dynamic_cast<lida::LongTermMemory*>(agent->module("ltm")); }
};

}  // namespace

TEST_CASE("the estimate follows x⁻ = A x + B u_{t−1}, x = x⁻ + η K (z − H x⁻) on the sensed frames", "[kalman_sms][mkf]") {
  Rig rig;
  rig.agent->run_ticks(60);
  // An independent filter with the same internal model, fed the sensed positions and the
  // commands the agent sent.
  lida::kalman_sms::InternalModelConfig m;
  m.believed_body = {0.7, 2.0};
  lida::kalman_sms::HandFilter f(lida::kalman_sms::make_filter_model(m, 0.01));
  f.reset(lida::kalman_sms::HandFilter::State::Zero(), lida::kalman_sms::initial_covariance(m));
  double last_u = 0.0, z = 0.0;
  std::vector<double> expected, got;
  for (const auto& e : rig.sink.events) {
    if (e.kind == "sensed") z = e.data["position"];
    if (e.kind == "estimate") {
      lida::kalman_sms::HandFilter::Input u;
      u << last_u;
      f.predict(u);
      lida::kalman_sms::HandFilter::Measurement zm;
      zm << z;
      f.correct(zm, 1.0);
      expected.push_back(f.state()(0));
      got.push_back(e.data["position"]);
      last_u = 0.3;  // the move plan's command, sent from the first step on
    }
  }
  REQUIRE(got.size() == 60);
  for (std::size_t i = 0; i < got.size(); ++i) CHECK(got[i] == Approx(expected[i]).epsilon(1e-12));
  // The internal model believes the hand lighter than it is: the estimate runs ahead.
  CHECK(rig.sms().estimate() > rig.agent->world()->truth_value("position"));
}

TEST_CASE("η comes from n and s in long-term memory at the trial's start and holds for the trial", "[kalman_sms][eta]") {
  Rig rig;
  rig.ltm().set("n", 10);
  rig.ltm().set("s", 1);
  rig.agent->reset_trial(lida::TrialSettings{});
  rig.sink.events.clear();
  rig.agent->run_ticks(30);
  // t = 1 − 2·1/10 = 0.8; η = 1/(1 + e^(−6·0.8)) + 0.5 = 1.4918
  CHECK(rig.sms().eta() == Approx(1.4918).margin(5e-5));
  for (const auto& e : rig.sink.events)
    if (e.kind == "estimate") CHECK(e.data["eta"].get<double>() == rig.sms().eta());
}

TEST_CASE("at the trial's end the memory of errors counts the error and its switches", "[kalman_sms][eta]") {
  Rig rig;
  rig.agent->run_ticks(50);
  const double error = rig.sms().estimate() - rig.agent->world()->truth_value("position");
  REQUIRE(error > 0.0);  // an overestimate
  rig.agent->reset_trial(lida::TrialSettings{});  // ends the trial: n, s, c updated
  CHECK(rig.ltm().get("n") == 1.0);
  CHECK(rig.ltm().get("s") == 0.0);
  CHECK(rig.ltm().get("c") == 1.0);
  rig.ltm().set("c", -1.0);  // pretend the previous error was an underestimate
  rig.agent->run_ticks(50);
  rig.agent->reset_trial(lida::TrialSettings{});
  CHECK(rig.ltm().get("n") == 2.0);
  CHECK(rig.ltm().get("s") == 1.0);  // the sign switched
  // t = 1 − 2·1/2 = 0 → η = 1
  rig.agent->run_ticks(1);
  CHECK(rig.sms().eta() == Approx(1.0));
}

TEST_CASE("the sign-agreement alternative raises η after errors of one sign", "[kalman_sms][eta]") {
  lida::Registry reg;
  lida::register_builtins(reg);
  reg.add_world(lida::ManifestBuilder("test.hand", lida::TypeKind::World, "test hand"),
                [] { return std::make_unique<TestHand>(); });
  auto cfg = lida::parse_agent_config(kAgent, "hand.yaml", {lida::parse_override("modules.sms.params.eta_policy=sign_agreement")}, reg);
  lida::Agent agent(cfg, reg);
  auto& sms = *dynamic_cast<lida::KalmanSensoryMotorSystem*>(agent.module("sms"));
  std::vector<double> etas;
  for (int trial = 0; trial < 4; ++trial) {
    agent.run_ticks(40);
    etas.push_back(sms.eta());
    agent.reset_trial(lida::TrialSettings{});
  }
  CHECK(etas[0] == Approx(1.0));  // no memory yet
  CHECK(etas[1] == Approx(1.0));  // one error: no pair to compare
  CHECK(etas[2] > etas[1]);       // two overestimates in a row: more sensitivity
  CHECK(etas[3] > etas[2]);
}

TEST_CASE("a policy that learns from errors needs a feedback channel", "[kalman_sms][config]") {
  lida::Registry reg;
  lida::register_builtins(reg);
  reg.add_world(lida::ManifestBuilder("test.hand", lida::TypeKind::World, "test hand"),
                [] { return std::make_unique<TestHand>(); });
  auto cfg = lida::parse_agent_config(kAgent, "hand.yaml",
                                      {lida::parse_override("modules.sms.params.eta_policy=fading_memory"),
                                       lida::parse_override("modules.sms.params.feedback=")},
                                      reg);
  CHECK_THROWS_WITH(lida::Agent(cfg, reg), Catch::Matchers::Contains("fading_memory learns from the error after each trial"));
}

namespace {

// The η of each trial (read from the trial_eta events) over `trials` trials with `sets` applied.
std::vector<double> trial_etas(const std::vector<std::string>& sets, int trials) {
  lida::Registry reg;
  lida::register_builtins(reg);
  reg.add_world(lida::ManifestBuilder("test.hand", lida::TypeKind::World, "test hand"),
                [] { return std::make_unique<TestHand>(); });
  std::vector<lida::Override> ovs;
  for (const auto& s : sets) ovs.push_back(lida::parse_override(s));
  lida::Agent agent(lida::parse_agent_config(kAgent, "hand.yaml", ovs, reg), reg);
  Collect sink;
  agent.add_sink(&sink);
  for (int trial = 0; trial < trials; ++trial) {
    agent.run_ticks(40);
    agent.reset_trial(lida::TrialSettings{});
  }
  std::vector<double> etas;
  for (const auto& e : sink.events)
    if (e.kind == "trial_eta") etas.push_back(e.data["eta"].get<double>());
  return etas;
}

}  // namespace

TEST_CASE("η policies selected by name: fixed, standard and sign_agreement give the hand-computed η", "[kalman_sms][eta]") {
  // The reset that ends a trial starts the next one: one η more than trials run. Every
  // trial's error is an overestimate (the believed hand is lighter): the signs agree.
  CHECK(trial_etas({"modules.sms.params.eta_policy=fixed", "modules.sms.params.eta=0.7"}, 3) ==
        std::vector<double>{0.7, 0.7, 0.7, 0.7});
  CHECK(trial_etas({"modules.sms.params.eta_policy=standard"}, 2) == std::vector<double>{1.0, 1.0, 1.0});
  const auto etas = trial_etas({"modules.sms.params.eta_policy=sign_agreement", "modules.sms.params.sign_step=0.25"}, 4);
  REQUIRE(etas.size() == 5);
  // w = 0, 0 (one error, no pair), 0.25, 0.5, 0.75;  η = 1/(1 + e^(−6 w)) + 0.5
  CHECK(etas[0] == 1.0);
  CHECK(etas[1] == 1.0);
  CHECK(etas[2] == Approx(1.3175745).margin(1e-7));
  CHECK(etas[3] == Approx(1.4525741).margin(1e-7));
  CHECK(etas[4] == Approx(1.4890131).margin(1e-7));
}

TEST_CASE("fading_memory takes its parameters from the module's keys: n = 1 + λ after two errors", "[kalman_sms][eta]") {
  // Two overestimates: n = 1, then 0.5·1 + 1 = 1.5; s = 0; t = 1 → η = 1/(1 + e^(−6)) + 0.5.
  const auto etas = trial_etas({"modules.sms.params.eta_policy=fading_memory", "modules.sms.params.forgetting=0.5"}, 2);
  REQUIRE(etas.size() == 3);
  CHECK(etas[0] == 1.0);
  CHECK(etas[1] == Approx(1.4975274).margin(1e-7));
  CHECK(etas[2] == Approx(1.4975274).margin(1e-7));
}

TEST_CASE("an unknown η policy is reported at its key with a suggestion", "[kalman_sms][config]") {
  lida::Registry reg;
  lida::register_builtins(reg);
  reg.add_world(lida::ManifestBuilder("test.hand", lida::TypeKind::World, "test hand"),
                [] { return std::make_unique<TestHand>(); });
  std::string text = kAgent;
  text.replace(text.find("      feedback: feedback\n"), 0, "      eta_policy: memory_of_error\n");
  auto cfg = lida::parse_agent_config(text, "hand.yaml", {}, reg);
  try {
    lida::Agent agent(cfg, reg);
    FAIL("no error");
  } catch (const lida::ConfigError& e) {
    CHECK(std::string(e.what()) ==
          "hand.yaml:15:19: modules[2].params.eta_policy: unknown lida.eta_policy type 'memory_of_error' (did you mean "
          "'memory_of_errors'?)");
  }
  auto far = lida::parse_agent_config(kAgent, "hand.yaml", {lida::parse_override("modules.sms.params.eta_policy=kalman")}, reg);
  CHECK_THROWS_WITH(lida::Agent(far, reg),
                    "--set modules.sms.params.eta_policy=kalman: modules[2].params.eta_policy: unknown lida.eta_policy "
                    "type 'kalman' (run `lida list --kind lida.eta_policy` to see the registered types)");
}

TEST_CASE("a policy's parameters come from eta_params, not from both it and the module's keys", "[kalman_sms][config]") {
  lida::Registry reg;
  lida::register_builtins(reg);
  reg.add_world(lida::ManifestBuilder("test.hand", lida::TypeKind::World, "test hand"),
                [] { return std::make_unique<TestHand>(); });
  auto twice = lida::parse_agent_config(
      kAgent, "hand.yaml", {lida::parse_override("modules.sms.params.eta_params={theta: 2.0}")}, reg);
  CHECK_THROWS_WITH(lida::Agent(twice, reg),
                    "--set modules.sms.params.eta_params={theta: 2.0}: modules[2].params.eta_params.theta: "
                    "'memory_of_errors' takes 'theta' from modules[2].params.theta; set it there");
  auto unknown = lida::parse_agent_config(
      kAgent, "hand.yaml", {lida::parse_override("modules.sms.params.eta_params={gain: 2.0}")}, reg);
  CHECK_THROWS_WITH(lida::Agent(unknown, reg), Catch::Matchers::Contains("modules[2].params.eta_params.gain: unknown key 'gain'"));
}

TEST_CASE("an η policy from a plugin is selected by name and learns from the feedback", "[kalman_sms][eta][plugin]") {
  // agents/demo/eta_plugin: the memory of errors over the last `window` errors. Every error
  // here is an overestimate: n = 1, then 2 (window 2), s = 0, so η = 1/(1 + e^(−6)) + 0.5.
  std::string text = kAgent;
  text.insert(0, std::string("plugins: [") + LIDA_PLUGIN_DIR + "/libdemo_eta.so]\n");
  text.replace(text.find("      feedback: feedback\n"), 0, "      eta_policy: demo.recent_errors\n      eta_params: {window: 2}\n");
  lida::Registry reg;
  lida::register_builtins(reg);
  reg.add_world(lida::ManifestBuilder("test.hand", lida::TypeKind::World, "test hand"),
                [] { return std::make_unique<TestHand>(); });
  lida::Agent agent(lida::parse_agent_config(text, "hand.yaml", {}, reg), reg);
  Collect sink;
  agent.add_sink(&sink);
  for (int trial = 0; trial < 3; ++trial) {
    agent.run_ticks(40);
    agent.reset_trial(lida::TrialSettings{});
  }
  std::vector<double> etas;
  for (const auto& e : sink.events)
    if (e.kind == "trial_eta") etas.push_back(e.data["eta"].get<double>());
  REQUIRE(etas.size() == 4);
  CHECK(etas[0] == 1.0);
  for (std::size_t k = 1; k < etas.size(); ++k) CHECK(etas[k] == Approx(1.4975274).margin(1e-7));
}
