// `lida world probe` end to end, and `lida validate` / `lida run` on the world file.

#include <filesystem>
#include <fstream>
#include <string>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "world_test_support.hpp"

using lida::youbot::test::read_text;
using lida::youbot::test::run_lida;
using lida::youbot::test::temp_dir;

namespace {

bool has_matplotlib() { return std::system("/usr/bin/python3 -c 'import matplotlib' > /dev/null 2>&1") == 0; }

}  // namespace

TEST_CASE("lida world probe runs the reach, grasp and lift for 0.1, 0.2, 0.3 kg", "[youbot][world][cli][slow]") {
  const std::string out = temp_dir() + "/probe-default";
  const auto r = run_lida("world probe config/worlds/youbot.yaml --out '" + out + "'");
  INFO(r.out << r.err);
  REQUIRE(r.exit_code == 0);
  CHECK(r.out.find("mass_kg   obj_lift_mm    obj_z_mm   tip_z_mm   slip_mm    max_tau_Nm  steps_per_s") !=
        std::string::npos);
  CHECK(r.out.find("\n   0.100 ") != std::string::npos);
  CHECK(r.out.find("\n   0.200 ") != std::string::npos);
  CHECK(r.out.find("\n   0.300 ") != std::string::npos);
  CHECK(r.out.find("wrote " + out + "/probe.json") != std::string::npos);

  const nlohmann::json j = nlohmann::json::parse(read_text(out + "/probe.json"));
  const auto& results = j.at("results");
  REQUIRE(results.size() == 3);
  CHECK(results[0].at("mass_kg").get<double>() == 0.1);
  CHECK(results[1].at("mass_kg").get<double>() == 0.2);
  CHECK(results[2].at("mass_kg").get<double>() == 0.3);
  const double h1 = results[0].at("object_height_m"), h2 = results[1].at("object_height_m"),
               h3 = results[2].at("object_height_m");
  CHECK(h1 > h2);
  CHECK(h2 > h3);
  for (const auto& res : results) {
    CHECK(res.at("object_lift_m").get<double>() > 0.05);
    CHECK(res.at("slip_m").get<double>() < 0.002);
    CHECK(res.at("steps_per_second").get<double>() > 0.0);
  }
  CHECK(j.at("arm_joint_names").size() == 5);
  for (const auto& e : std::filesystem::directory_iterator(out))  // no temporary left behind
    CHECK(e.path().extension() != ".part");
  if (has_matplotlib()) {
    CHECK(std::filesystem::file_size(out + "/pose.png") > 1000);
    CHECK(r.out.find("wrote " + out + "/pose.png") != std::string::npos);
  }
}

TEST_CASE("lida world probe: given masses, no plotting without Python, no files without --out", "[youbot][world][cli][slow]") {
  const std::string out = temp_dir() + "/probe-nopython";
  const auto r = run_lida("world probe config/worlds/youbot.yaml --mass 0.25 --out '" + out + "'",
                          "LIDA_PYTHON=/nonexistent/python3 ");
  INFO(r.out << r.err);
  REQUIRE(r.exit_code == 0);
  CHECK(r.out.find("\n   0.250 ") != std::string::npos);
  CHECK(r.err.find("pose.png not written: /nonexistent/python3 not found") != std::string::npos);
  const nlohmann::json j = nlohmann::json::parse(read_text(out + "/probe.json"));
  REQUIRE(j.at("results").size() == 1);
  CHECK(j.at("results")[0].at("mass_kg").get<double>() == 0.25);
  CHECK_FALSE(std::filesystem::exists(out + "/pose.png"));

  // A second probe into the same directory needs --overwrite.
  const auto again = run_lida("world probe config/worlds/youbot.yaml --mass 0.2 --out '" + out + "'");
  CHECK(again.exit_code == 2);
  CHECK(again.err == "lida: configuration error:\n  --out " + out +
                         ": this output directory already holds files of another run (probe.json); pass --overwrite to "
                         "replace them\n");
  CHECK(nlohmann::json::parse(read_text(out + "/probe.json")).at("results")[0].at("mass_kg").get<double>() == 0.25);
  const auto over = run_lida("world probe config/worlds/youbot.yaml --mass 0.2 --overwrite --out '" + out + "'",
                             "LIDA_PYTHON=/nonexistent/python3 ");
  CHECK(over.exit_code == 0);
  CHECK(nlohmann::json::parse(read_text(out + "/probe.json")).at("results")[0].at("mass_kg").get<double>() == 0.2);

  const auto plain = run_lida("world probe config/worlds/youbot.yaml --mass 0.1 --set world.params.solver_iterations=20");
  INFO(plain.out << plain.err);
  CHECK(plain.exit_code == 0);
  CHECK(plain.out.find("20 solver iterations") != std::string::npos);
  CHECK(plain.out.find("wrote") == std::string::npos);
}

TEST_CASE("lida world probe exit codes: 2 for bad configuration or usage, 1 for a simulation fault", "[youbot][world][cli]") {
  SECTION("a physics step above 1/240 s") {
    const auto r = run_lida("world probe config/worlds/youbot.yaml --set world.params.dt=0.01");
    CHECK(r.exit_code == 2);
    CHECK(r.err.find("world.params.dt: expected a number in [0, 0.00416666666667], got 0.01") != std::string::npos);
  }
  SECTION("a structured value, checked by the world, with its file position") {
    const auto r = run_lida("world probe config/worlds/youbot.yaml --set world.params.gripper.force=20");
    CHECK(r.exit_code == 2);
    CHECK(r.err.find("world.params.gripper.force: must not exceed the finger effort limit 10 N, got 20") !=
          std::string::npos);
  }
  SECTION("bad masses, a missing file, another world type, no subcommand") {
    CHECK(run_lida("world probe config/worlds/youbot.yaml --mass -0.1").exit_code == 2);
    CHECK(run_lida("world probe config/worlds/youbot.yaml --mass heavy").exit_code == 2);
    CHECK(run_lida("world probe config/worlds/none.yaml").exit_code == 2);
    const std::string track = temp_dir() + "/track.yaml";
    std::ofstream(track) << "world:\n  type: demo.track\n";
    const auto demo = run_lida("world probe '" + track + "'");
    CHECK(demo.exit_code == 2);
    CHECK(demo.err.find("runs the youbot world, got world type 'demo.track'") != std::string::npos);
    CHECK(run_lida("world").exit_code == 2);
  }
  SECTION("an unstable servo stops the probe with the mass and the tick") {
    const auto r = run_lida(
        "world probe config/worlds/youbot.yaml --mass 0.2 --set 'world.params.servo.kp=[25, 25, 15, 8, 500]' "
        "--set 'world.params.servo.kd=[2, 2, 0.8, 0.25, 5]'");
    CHECK(r.exit_code == 1);
    CHECK(r.err.find("lida: error: probe of object.mass 0.2 kg: simulation fault at tick ") != std::string::npos);
    CHECK(r.err.find("joint 'arm_joint_5' moves at") != std::string::npos);
  }
}

TEST_CASE("lida validate and lida run take the world file", "[youbot][world][cli]") {
  const auto v = run_lida("validate config/worlds/youbot.yaml");
  INFO(v.out << v.err);
  CHECK(v.exit_code == 0);
  CHECK(v.out.find("valid world (youbot)") != std::string::npos);
  const auto run = run_lida("run config/worlds/youbot.yaml --ticks 10");
  CHECK(run.exit_code == 0);
  const auto fault = run_lida(
      "run config/worlds/youbot.yaml --ticks 10 --set 'world.params.object.pose.xyz=[0.22, 0, -0.01]'");
  CHECK(fault.exit_code == 1);
  CHECK(fault.err.find("youbot world (trial seed 0, object.mass 0.2 kg): simulation fault at tick 1:") != std::string::npos);
}
