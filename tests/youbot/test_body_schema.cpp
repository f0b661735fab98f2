// The body schema an agent believes in (lida/youbot/body_schema.hpp, model library): the
// world's defaults one way, a WorldConfig for kinematics the other.
#include "lida/youbot/body_schema.hpp"

#include <catch2/catch.hpp>

using namespace lida::youbot;

TEST_CASE("the default world's body schema is the youBot's arm base, tip, servo gains and object", "[youbot]") {
  const BodySchema s = body_schema(WorldConfig{});
  CHECK(s.urdf_path == WorldConfig::default_urdf_path());
  CHECK(s.arm_base == Vec3{0.0, 0.0, 0.10});
  CHECK(s.tip_link == "gripper_palm_link");
  CHECK(s.tip_offset == Vec3{0.004, 0.0, 0.092});
  CHECK(s.servo_kp == std::vector<double>{25.0, 25.0, 15.0, 8.0, 0.3});
  CHECK(s.servo_kd == std::vector<double>{3.42, 3.15, 2.57, 0.971, 0.0134});
  CHECK(s.object_xyz == Vec3{0.22, 0.0, 0.025});
  CHECK(s.object_size == Vec3{0.02, 0.02, 0.05});
}

TEST_CASE("world_config puts the schema into the world's defaults, an empty URDF path keeps the bundled arm", "[youbot]") {
  BodySchema s;
  s.arm_base = {0.1, -0.2, 0.3};
  s.tip_link = "arm_link_5";
  s.tip_offset = {0.0, 0.01, 0.05};
  s.servo_kp = {1.0, 2.0};
  s.servo_kd = {0.5};
  s.object_xyz = {0.25, 0.05, 0.03};
  s.object_size = {0.03, 0.04, 0.06};
  const WorldConfig c = world_config(s);
  CHECK(c.urdf_path == WorldConfig::default_urdf_path());
  CHECK(c.arm_base.xyz == s.arm_base);
  CHECK(c.arm_base.rpy == Vec3{0.0, 0.0, 0.0});
  CHECK(c.tip_link == "arm_link_5");
  CHECK(c.tip_offset == s.tip_offset);
  CHECK(c.servo.kp == std::vector<double>{1.0, 2.0});
  CHECK(c.servo.kd == std::vector<double>{0.5});
  CHECK(c.object.pose.xyz == s.object_xyz);
  CHECK(c.object.size == s.object_size);
  // Everything the schema does not hold stays at the world's default.
  CHECK(c.object.mass == 0.2);
  CHECK(c.initial_joint_positions == WorldConfig{}.initial_joint_positions);
  CHECK(c.physics.substeps_per_tick == 4);
  s.urdf_path = "/robots/arm.urdf";
  CHECK(world_config(s).urdf_path == "/robots/arm.urdf");
  CHECK(body_schema(world_config(s)).servo_kd == std::vector<double>{0.5});
}
