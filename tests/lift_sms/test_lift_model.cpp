// The lifting agent's internal model (lida::ArmLiftModel): the tip height of the commanded
// joint angles, the servo compliance, and the load handed over from the table.
#include <catch2/catch.hpp>

#include <cmath>

#include <lida/lift_sms.hpp>
#include <lida/youbot/probe_plan.hpp>

using Catch::Matchers::Contains;

namespace {

lida::youbot::WorldConfig body() { return lida::youbot::WorldConfig{}; }

lida::ArmLiftModel model(std::vector<double> kp, double load_kg) {
  const auto b = body();
  lida::youbot::ArmKinematics kin(lida::youbot::ArmModel::from_urdf_file(b.urdf_path), b);
  return lida::ArmLiftModel(kin, std::move(kp), load_kg, 9.81);
}

const std::vector<double> kKp{25.0, 25.0, 15.0, 8.0, 0.3};

}  // namespace

TEST_CASE("the compliance is the sum of squared vertical Jacobian entries over the servo stiffness", "[lift_sms]") {
  const auto m = model(kKp, 0.2);
  const auto plan = lida::youbot::make_probe_plan(body());
  const std::vector<double>& q = plan.q_grasp;
  // Central differences, independently of the model's own forward differences.
  double c = 0.0;
  for (std::size_t j = 0; j < q.size(); ++j) {
    auto hi = q, lo = q;
    hi[j] += 1e-5;
    lo[j] -= 1e-5;
    const double jz = (m.tip_height(hi) - m.tip_height(lo)) / 2e-5;
    c += jz * jz / kKp[j];
  }
  CHECK(m.compliance(q) == Approx(c).epsilon(1e-4));
  // At the grasp pose the tip sags about 15 mm per kg (measured in the world: 14.9).
  CHECK(m.compliance(q) * 9.81 * 1000 == Approx(14.87).margin(0.05));
  // Twice as stiff servos, half the compliance.
  std::vector<double> stiff = kKp;
  for (double& k : stiff) k *= 2;
  CHECK(model(stiff, 0.2).compliance(q) == Approx(m.compliance(q) / 2).epsilon(1e-9));
}

TEST_CASE("the table hands the believed load over as the commanded rise takes up the sag", "[lift_sms]") {
  const auto m = model(kKp, 0.2);
  const auto plan = lida::youbot::make_probe_plan(body());
  const std::vector<double>& q0 = plan.q_grasp;
  const double h0 = m.tip_height(q0);
  const double weight = 0.2 * 9.81;
  // No lift yet: nothing carried, the tip where forward kinematics puts it.
  CHECK(m.carried_load(q0, std::nan("")) == 0.0);
  CHECK(m.predicted_height(q0, std::nan("")) == m.tip_height(q0));
  // At the lift's start: nothing carried yet.
  CHECK(m.carried_load(q0, h0) == 0.0);
  // Part of the way towards the lift pose.
  auto at = [&](double s) {
    std::vector<double> q(q0.size());
    for (std::size_t j = 0; j < q.size(); ++j) q[j] = q0[j] + (plan.q_lift[j] - q0[j]) * s;
    return q;
  };
  const auto q_small = at(0.002);  // a commanded rise well below the sag of 0.2 kg (~3 mm)
  const double rise = m.tip_height(q_small) - h0;
  REQUIRE(rise > 0.0);
  REQUIRE(rise < weight * m.compliance(q_small));
  CHECK(m.carried_load(q_small, h0) == Approx(rise / m.compliance(q_small)).epsilon(1e-12));
  // While the sag is being taken up the tip does not move.
  CHECK(m.predicted_height(q_small, h0) == Approx(h0).margin(1e-12));
  // Once lifted: the full weight, the tip lower than forward kinematics by m g C.
  const auto q_up = at(0.5);
  CHECK(m.carried_load(q_up, h0) == weight);
  CHECK(m.predicted_height(q_up, h0) ==
        Approx(m.tip_height(q_up) - weight * m.compliance(q_up)).margin(1e-12));
  // A heavier belief sags more.
  CHECK(model(kKp, 0.3).predicted_height(q_up, h0) < m.predicted_height(q_up, h0));
}

TEST_CASE("the internal model rejects a servo list that does not fit the arm", "[lift_sms]") {
  CHECK_THROWS_WITH(model({25.0, 25.0}, 0.2), Contains("servo_kp needs one stiffness per arm joint (5), got 2"));
  CHECK_THROWS_WITH(model({25.0, 25.0, 15.0, 8.0, 0.0}, 0.2), Contains("every stiffness must be > 0"));
}

namespace {

const std::vector<double> kKd{3.42, 3.15, 2.57, 0.971, 0.0134};

lida::ArmLiftModel dynamic_model(double load_kg) {
  const auto b = body();
  lida::youbot::ArmKinematics kin(lida::youbot::ArmModel::from_urdf_file(b.urdf_path), b);
  return lida::ArmLiftModel(kin, kKp, load_kg, 9.81, kKd);
}

// The static equilibrium under the believed load: Kp (q_c − q) = J_z(q)ᵀ m g, by fixed-point
// iteration with central-difference Jacobians; returns the tip height there.
double static_height(const lida::ArmLiftModel& m, const std::vector<double>& q_c, double load_kg) {
  std::vector<double> q = q_c;
  for (int it = 0; it < 200; ++it) {
    std::vector<double> next = q_c;
    for (std::size_t j = 0; j < q.size(); ++j) {
      auto hi = q, lo = q;
      hi[j] += 1e-6;
      lo[j] -= 1e-6;
      const double jz = (m.tip_height(hi) - m.tip_height(lo)) / 2e-6;
      next[j] -= jz * load_kg * 9.81 / kKp[j];
    }
    q = next;
  }
  return m.tip_height(q);
}

std::vector<double> along(const lida::youbot::ProbePlan& plan, double s) {
  std::vector<double> q(plan.q_grasp.size());
  for (std::size_t j = 0; j < q.size(); ++j) q[j] = plan.q_grasp[j] + (plan.q_lift[j] - plan.q_grasp[j]) * s;
  return q;
}

}  // namespace

TEST_CASE("servo dynamics: the table holds the object until the servos pull it up", "[lift_sms]") {
  const auto m = dynamic_model(0.2);
  REQUIRE(m.has_dynamics());
  const auto plan = lida::youbot::make_probe_plan(body());
  const std::vector<double> zero(plan.q_grasp.size(), 0.0);
  auto motion = m.begin_lift(plan.q_grasp);
  CHECK(motion.z == m.tip_height(plan.q_grasp));
  CHECK(motion.on_table);
  // Commanded to stay: the weight rests on the table, nothing moves.
  for (int k = 0; k < 30; ++k) m.advance(motion, plan.q_grasp, zero, 1.0 / 60.0, 4);
  CHECK(motion.on_table);
  CHECK(motion.z == Approx(motion.rest_z).margin(1e-12));
  // A commanded rise smaller than the sag (0.2 kg: about 3 mm) does not lift it either.
  const auto q_small = along(plan, 0.01);
  REQUIRE(m.tip_height(q_small) - motion.rest_z < 0.2 * 9.81 * m.compliance(q_small));
  for (int k = 0; k < 120; ++k) m.advance(motion, q_small, zero, 1.0 / 60.0, 4);
  CHECK(motion.on_table);
  CHECK(motion.z == Approx(motion.rest_z).margin(1e-7));
}

TEST_CASE("servo dynamics: held at a lifted pose the tip settles at the static sag", "[lift_sms]") {
  const auto plan = lida::youbot::make_probe_plan(body());
  const std::vector<double> zero(plan.q_grasp.size(), 0.0);
  const auto q_up = along(plan, 0.5);
  for (double load : {0.1, 0.2, 0.3}) {
    const auto m = dynamic_model(load);
    auto motion = m.begin_lift(plan.q_grasp);
    for (int k = 0; k < 300; ++k) m.advance(motion, q_up, zero, 1.0 / 60.0, 4);
    CHECK_FALSE(motion.on_table);
    CHECK(motion.z == Approx(static_height(m, q_up, load)).margin(1e-7));
    for (double v : motion.qdot) CHECK(std::abs(v) < 1e-6);
    // The quasi-static model's m g C is that sag to first order: the wrist pitch's deflection
    // (J4 is soft, Kp 8 N·m/rad) makes the true sag grow less than linearly with the load.
    const double linear = m.tip_height(q_up) - load * 9.81 * m.compliance(q_up);
    CHECK(motion.z >= linear);
    CHECK(motion.z - linear < 0.2e-3 * (load / 0.1) * (load / 0.1));
  }
}

TEST_CASE("servo dynamics: a constant-speed lift lags, then tracks the command minus the sag", "[lift_sms]") {
  const auto plan = lida::youbot::make_probe_plan(body());
  const auto m = dynamic_model(0.2);
  const double dt = 1.0 / 60.0;
  const int n = 100;  // the lifting agent's lift_ticks
  auto motion = m.begin_lift(plan.q_grasp);
  double previous = motion.z;
  std::vector<double> qd(plan.q_grasp.size());
  for (std::size_t j = 0; j < qd.size(); ++j) qd[j] = (plan.q_lift[j] - plan.q_grasp[j]) / (n * dt);
  for (int k = 1; k <= 65; ++k) {
    const auto q = along(plan, static_cast<double>(k) / n);
    m.advance(motion, q, qd, dt, 4);
    // The tip never runs ahead of the command and never goes down.
    CHECK(motion.z <= m.tip_height(q) + 1e-9);
    CHECK(motion.z >= previous - 1e-12);
    previous = motion.z;
    if (k == 1) CHECK(motion.z - motion.rest_z < m.tip_height(q) - motion.rest_z);  // it lags at first
  }
  // After 65 ticks: at the static sag under the command, to within one tick of commanded rise
  // (each tick's target is where the tip should be at the tick's end, so on average the servos
  // pull half a tick ahead of the arm).
  const double settled = static_height(m, along(plan, 0.65), 0.2);
  const double tick_rise = m.tip_height(along(plan, 0.65)) - m.tip_height(along(plan, 0.64));
  REQUIRE(tick_rise > 0.0);
  CHECK(std::abs(motion.z - settled) < tick_rise);
}

TEST_CASE("servo dynamics needs one damping per servo", "[lift_sms]") {
  const auto b = body();
  lida::youbot::ArmKinematics kin(lida::youbot::ArmModel::from_urdf_file(b.urdf_path), b);
  CHECK_THROWS_WITH(lida::ArmLiftModel(kin, kKp, 0.2, 9.81, {1.0, 2.0}),
                    Contains("servo_kd needs one damping per arm joint (5), got 2"));
  CHECK_THROWS_WITH(lida::ArmLiftModel(kin, kKp, 0.2, 9.81, {1.0, 2.0, 0.0, 1.0, 1.0}),
                    Contains("servo_kd: every damping must be > 0"));
  const lida::ArmLiftModel quasi(kin, kKp, 0.2, 9.81);
  CHECK_FALSE(quasi.has_dynamics());
  auto motion = quasi.begin_lift(lida::youbot::make_probe_plan(b).q_grasp);
  CHECK_THROWS_WITH(quasi.advance(motion, motion.q, motion.qdot, 1.0 / 60.0, 4), Contains("no servo_kd"));
}
