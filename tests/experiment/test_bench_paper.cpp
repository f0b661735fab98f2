// `lida bench paper` and the world tape under it: the tape replayed on a fresh world reaches
// the agent's world state bit for bit; the bench runs the number of trials asked for, both
// ways, and says so; bad usage is exit code 2 with the reason.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <map>
#include <sstream>
#include <sys/wait.h>

#include <lida/agent.hpp>
#include <lida/config.hpp>

#include "support.hpp"

using Catch::Matchers::Contains;

namespace {

lida::test::Run lida_cli(const std::string& args, const std::string& cwd = ".") {
  static int counter = 0;
  const std::string base = lida::test::fresh_dir("bench-cli") + "/run" + std::to_string(++counter);
  const std::string cmd = "cd '" + cwd + "' && '" LIDA_EXPERIMENT_CLI "' " + args + " < /dev/null > '" + base + ".out' 2> '" + base + ".err'";
  const int status = std::system(cmd.c_str());
  lida::test::Run r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = lida::test::read_file(base + ".out");
  r.err = lida::test::read_file(base + ".err");
  return r;
}

// key=value pairs of one output line.
std::map<std::string, std::string> fields(const std::string& line) {
  std::map<std::string, std::string> f;
  std::istringstream in(line);
  std::string kv;
  while (in >> kv) {
    const auto eq = kv.find('=');
    if (eq != std::string::npos) f[kv.substr(0, eq)] = kv.substr(eq + 1);
  }
  return f;
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

}  // namespace

TEST_CASE("world tape: resets, commands and advances replayed on a fresh world reach the same state", "[experiment][bench]") {
  const std::string dir = lida::test::fresh_dir("tape");
  lida::test::write_file(dir + "/agent.yaml", lida::test::agent_yaml());
  lida::Registry reg = lida::test::experiment_registry();
  const lida::AgentConfig cfg = lida::load_agent_config(dir + "/agent.yaml", {}, reg);
  lida::Agent agent(cfg, reg);
  lida::WorldTape tape;
  agent.record_world(&tape);
  std::vector<std::vector<double>> truths;
  for (std::uint64_t trial = 0; trial < 3; ++trial) {
    agent.reset_trial(lida::TrialSettings{100 + trial, {}});
    agent.run_ticks(40);
    truths.emplace_back();
    agent.world()->truth(truths.back());
  }
  agent.record_world(nullptr);
  agent.run_ticks(5);  // not on the tape

  REQUIRE(tape.resets.size() == 3);
  CHECK(tape.resets[1].seed == 101);
  CHECK(tape.advances() == 120);
  std::size_t commands = 0;
  for (const auto& e : tape.entries) commands += e.op == lida::WorldTape::Op::kCommand ? 1 : 0;
  CHECK(commands > 0);

  // Replaying trial by trial: the state after each trial's last advance is the agent's.
  std::unique_ptr<lida::World> world = cfg.world.registered->make_world();
  lida::Diagnostics diag;
  world->configure(cfg.world.params, diag);
  REQUIRE(diag.empty());
  lida::WorldTape part;
  part.resets = tape.resets;
  std::size_t trial = 0;
  for (std::size_t i = 0; i <= tape.entries.size(); ++i) {
    const bool boundary = i == tape.entries.size() || (tape.entries[i].op == lida::WorldTape::Op::kReset && i > 0);
    if (boundary) {
      part.replay(*world);
      part.entries.clear();
      std::vector<double> t;
      world->truth(t);
      CHECK(same_bits(t, truths.at(trial)));
      ++trial;
    }
    if (i < tape.entries.size()) part.entries.push_back(tape.entries[i]);
  }
  CHECK(trial == 3);
}

TEST_CASE("lida bench paper: the same trials through the agent and as bare physics", "[experiment][bench][paper][slow]") {
  const std::string paper = std::string(LIDA_SOURCE_DIR) + "/config/experiments/paper.yaml";
  const lida::test::Run r = lida_cli("bench paper --experiment '" + paper + "' --trials 7 --repeats 2");
  INFO(r.err);
  REQUIRE(r.code == 0);
  auto f = fields(r.out);
  CHECK(f["trials"] == "7");
  CHECK(f["repeats"] == "2");
  CHECK(f["replay_identical"] == "yes");
  CHECK(f["experiment"] == "paper");
  // 7 trials split like the experiment's 2400 : 3875, each at least duration + 6 ticks.
  CHECK(std::stol(f["ticks"]) >= 3 * (6 + 6) + 4 * (65 + 6));
  const double agent = std::stod(f["agent_s"]);
  const double physics = std::stod(f["physics_s"]);
  CHECK(agent > 0.0);
  CHECK(physics > 0.0);
  // The ratio of the unrounded times: within what the 3-decimal rounding of each allows.
  const double ratio = std::stod(f["overhead_ratio"]);
  const double half = 0.0005;
  CHECK(ratio >= (agent - half) / (physics + half) - half);
  CHECK(ratio <= (agent + half) / std::max(physics - half, 1e-9) + half);
}

TEST_CASE("lida bench paper: bad usage and a missing experiment are exit code 2 with the reason", "[experiment][bench]") {
  const lida::test::Run zero = lida_cli("bench paper --trials 0");
  CHECK(zero.code == 2);
  const lida::test::Run missing = lida_cli("bench paper --experiment /nonexistent/paper.yaml");
  CHECK(missing.code == 2);
  CHECK_THAT(missing.err, Contains("/nonexistent/paper.yaml"));
  const std::string dir = lida::test::fresh_dir("bench-nocwd");
  const lida::test::Run nocwd = lida_cli("bench paper", dir);
  CHECK(nocwd.code == 2);
  CHECK_THAT(nocwd.err, Contains("name the experiment with --experiment"));
}
