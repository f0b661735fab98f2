#include "lida/youbot/body_schema.hpp"

namespace lida::youbot {

BodySchema body_schema(const WorldConfig& world) {
  BodySchema s;
  s.urdf_path = world.urdf_path;
  s.arm_base = world.arm_base.xyz;
  s.tip_link = world.tip_link;
  s.tip_offset = world.tip_offset;
  s.servo_kp = world.servo.kp;
  s.servo_kd = world.servo.kd;
  s.object_xyz = world.object.pose.xyz;
  s.object_size = world.object.size;
  return s;
}

WorldConfig world_config(const BodySchema& schema) {
  WorldConfig c;
  if (!schema.urdf_path.empty()) c.urdf_path = schema.urdf_path;
  c.arm_base.xyz = schema.arm_base;
  c.tip_link = schema.tip_link;
  c.tip_offset = schema.tip_offset;
  c.object.pose.xyz = schema.object_xyz;
  c.object.size = schema.object_size;
  c.servo.kp = schema.servo_kp;
  c.servo.kd = schema.servo_kd;
  return c;
}

}  // namespace lida::youbot
