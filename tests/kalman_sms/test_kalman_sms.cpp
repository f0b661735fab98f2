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
