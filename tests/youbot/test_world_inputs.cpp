// Bad youBot world inputs through the lida command: each an exit code of 2 and one message
// naming the file, the position or the URDF element, and nothing else on stderr.

#include <catch2/catch.hpp>

#include <string>

#include "world_test_support.hpp"

using lida::youbot::test::read_text;
using lida::youbot::test::run_lida;
using lida::youbot::test::source_path;
using lida::youbot::test::temp_dir;

namespace {

void write_text(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  REQUIRE(at != std::string::npos);
  return text.replace(at, from.size(), to);
}

// config/worlds/youbot.yaml with its URDF replaced by the bundled one with `from` replaced by
// `to`; returns the world file's path. `name` names both files.
std::string world_with_urdf(const std::string& name, const std::string& from, const std::string& to) {
  const std::string urdf = temp_dir() + "/" + name + ".urdf";
  write_text(urdf, replaced(read_text(source_path("worlds/youbot/urdf/youbot_arm.urdf")), from, to));
  const std::string world = temp_dir() + "/" + name + ".yaml";
  write_text(world, replaced(read_text(source_path("config/worlds/youbot.yaml")), "urdf: youbot_arm.urdf", "urdf: " + urdf));
  return world;
}

}  // namespace

TEST_CASE("a URDF link with a negative or NaN mass or inertia is an error naming the file and the link", "[youbot][world][config][inputs]") {
  // The base link, arm_link_0, is the fixed mount: nothing else looks at its mass.
  const std::string base_mass = "<mass value=\"0.961\"/>";
  struct Case {
    std::string name, from, to, message;
  };
  const std::string dir = temp_dir();
  const Case cases[] = {
      {"negative_mass", base_mass, "<mass value=\"-1\"/>", "link 'arm_link_0': mass must be a finite number >= 0, got -1"},
      {"nan_mass", base_mass, "<mass value=\"nan\"/>",
       "not a valid URDF document: Inertial: mass [nan] is not a float; Could not parse inertial element for Link [arm_link_0]"},
      {"negative_inertia", "iyy=\"0.0024506\"", "iyy=\"-2\"", "link 'arm_link_0': inertia iyy must be a finite number >= 0, got -2"},
  };
  for (const Case& c : cases) {
    INFO(c.name);
    const std::string world = world_with_urdf(c.name, c.from, c.to);
    const std::string expected = "lida: configuration error:\n  " + world + ":19:11: world.params.urdf: " + dir + "/" +
                                 c.name + ".urdf: " + c.message + "\n";
    for (const std::string command : {"validate", "run --ticks 1"}) {
      INFO(command);
      const auto r = run_lida(command + " '" + world + "'");
      CHECK(r.exit_code == 2);
      CHECK(r.err == expected);  // urdfdom's own "Error:" lines are not printed
    }
  }
}

TEST_CASE("a finger joint listed twice is an error at the list or at the override, not of the kinematics", "[youbot][world][config][inputs]") {
  const std::string world = temp_dir() + "/twice.yaml";
  write_text(world, replaced(read_text(source_path("config/worlds/youbot.yaml")),
                             "finger_joints: [gripper_finger_joint_l, gripper_finger_joint_r]",
                             "finger_joints: [gripper_finger_joint_l, gripper_finger_joint_l]"));
  // the bundled URDF by its absolute path (a copy of the world file elsewhere finds it by name too)
  write_text(world, replaced(read_text(world), "urdf: youbot_arm.urdf", "urdf: " + source_path("worlds/youbot/urdf/youbot_arm.urdf")));
  const std::string in_file = "lida: configuration error:\n  " + world +
                              ":35:47: world.params.gripper.finger_joints[1]: joint 'gripper_finger_joint_l' is listed "
                              "twice (also gripper.finger_joints[0])\n";
  const std::string set = "--set 'world.params.gripper.finger_joints=[gripper_finger_joint_l, gripper_finger_joint_l]'";
  const std::string by_set = "lida: configuration error:\n  --set[0] world.params.gripper.finger_joints=[gripper_finger_joint_l, "
                             "gripper_finger_joint_l]: world.params.gripper.finger_joints[1]: joint 'gripper_finger_joint_l' "
                             "is listed twice (also gripper.finger_joints[0])\n";
  for (const std::string command : {"validate", "world probe"}) {
    INFO(command);
    const auto file_error = run_lida(command + " '" + world + "'");
    CHECK(file_error.exit_code == 2);
    CHECK(file_error.err == in_file);
    const auto set_error = run_lida(command + " config/worlds/youbot.yaml " + set);
    CHECK(set_error.exit_code == 2);
    CHECK(set_error.err == by_set);
  }
}

TEST_CASE("a URDF that is found nowhere is an error listing every path tried, an override's against the world file", "[youbot][world][config][inputs]") {
  // Run from the source tree's root: the world file's folder, the current directory, then the
  // bundled folders.
  const auto r = run_lida("validate config/worlds/youbot.yaml --set world.params.urdf=robots/none.urdf");
  CHECK(r.exit_code == 2);
  CHECK(r.err == "lida: configuration error:\n  --set[0] world.params.urdf=robots/none.urdf: world.params.urdf: no URDF file "
                 "'robots/none.urdf' (tried config/worlds/robots/none.urdf, robots/none.urdf, " +
                     source_path("worlds/youbot/urdf/robots/none.urdf") + ", " +
                     source_path("worlds/youbot/scripts/robots/none.urdf") + ")\n");
  // The shipped world file names the bundled arm, which any copy of it finds.
  const std::string copy = temp_dir() + "/copied_world.yaml";
  write_text(copy, read_text(source_path("config/worlds/youbot.yaml")));
  CHECK(run_lida("validate '" + copy + "'").exit_code == 0);
}
