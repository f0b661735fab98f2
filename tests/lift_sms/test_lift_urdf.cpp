// The body schema's URDF (lida.lift_sms `urdf`): "" is the bundled arm, a relative path is looked
// up against the agent file's folder, the current directory, then the bundled files, and a
// missing file is a configuration error that lists what was tried.
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <catch2/catch.hpp>
#include <spdlog/sinks/null_sink.h>

#include <lida/agent.hpp>
#include <lida/error.hpp>
#include <lida/lift_sms.hpp>

namespace fs = std::filesystem;
using Catch::Matchers::Contains;

namespace {

const std::string kAgentFile = std::string(LIDA_SOURCE_DIR) + "/config/agents/lifting.yaml";

// A copy of the lifting agent in a fresh folder, with the bundled URDF copied to robots/arm.urdf.
std::string agent_copy() {
  const fs::path dir = fs::temp_directory_path() / ("lida_lift_urdf_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "robots");
  fs::copy_file(kAgentFile, dir / "lifting.yaml");
  fs::copy_file(std::string(LIDA_SOURCE_DIR) + "/worlds/youbot/urdf/youbot_arm.urdf", dir / "robots" / "arm.urdf");
  return (dir / "lifting.yaml").string();
}

// Builds the agent of `file` with the sms's urdf set; returns "" or the configuration error.
std::string build_with_urdf(const std::string& file, const std::string& urdf) {
  lida::Registry reg;
  lida::register_builtins(reg);
  const std::vector<lida::Override> ovs{lida::parse_override("modules.sms.params.urdf=" + urdf)};
  try {
    const lida::AgentConfig cfg = lida::load_agent_config(file, ovs, reg);
    lida::Agent agent(cfg, reg, std::make_shared<spdlog::sinks::null_sink_mt>());
  } catch (const lida::ConfigError& e) {
    return e.what();
  }
  return {};
}

}  // namespace

TEST_CASE("the lift SMS finds its URDF next to the agent file, by the bundled name, or says what it tried", "[lift_sms][urdf]") {
  const std::string file = agent_copy();
  const std::string dir = fs::path(file).parent_path().string();
  CHECK(build_with_urdf(file, "robots/arm.urdf").empty());
  CHECK(build_with_urdf(file, "youbot_arm.urdf").empty());  // the bundled folder, by name
  CHECK(build_with_urdf(file, "''").empty());               // the bundled arm
  const std::string missing = build_with_urdf(file, "robots/none.urdf");
  // An override's relative path is looked up against the file being loaded.
  const std::string tried = dir + "/robots/none.urdf, robots/none.urdf, " + LIDA_SOURCE_DIR +
                            "/worlds/youbot/urdf/robots/none.urdf";
  CHECK_THAT(missing, Contains("--set modules.sms.params.urdf=robots/none.urdf: ") &&
                          Contains(".params.urdf: no URDF file 'robots/none.urdf' (tried " + tried + ")"));
  fs::remove_all(dir);
}
