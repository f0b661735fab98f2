#include <catch2/catch.hpp>

#include "support.hpp"

using Catch::Matchers::Contains;
using namespace lida;
using namespace lida::test;

namespace {
ExperimentRequest request(const std::string& file, const std::string& out) {
  ExperimentRequest r;
  r.file = file;
  r.out_dir = out;
  r.progress = ProgressMode::kNone;
  return r;
}
}  // namespace

TEST_CASE("experiment file errors name the file, line, column and key path, all at once", "[experiment][config]") {
  const std::string dir = fresh_dir("errors");
  write_file(dir + "/agent.yaml", agent_yaml());
  const std::string file = dir + "/bad.yaml";
  write_file(file,
             "name: bad\n"
             "agent: agent.yaml\n"
             "seeed: 4\n"
             "plots: maybe\n"
             "protocol:\n"
             "  type: wolpert1996\n");
  const Run r = run_in_process(request(file, dir + "/out"));
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Contains("lida: configuration errors:"));
  CHECK_THAT(r.err, Contains(file + ":3:1: seeed: unknown key 'seeed' (did you mean 'seed'?)"));
  CHECK_THAT(r.err, Contains(file + ":4:8: plots: expected true or false, got \"maybe\""));
  CHECK_THAT(r.err, Contains(file + ":6:9: protocol.type: unknown protocol type 'wolpert1996' (did you mean 'wolpert1995'?)"));
  CHECK_FALSE(exists(dir + "/out"));
}

TEST_CASE("a missing agent file, a non-protocol type and bad protocol params are reported", "[experiment][config]") {
  const std::string dir = fresh_dir("errors2");
  write_file(dir + "/agent.yaml", agent_yaml());
  const std::string file = dir + "/bad.yaml";
  write_file(file,
             "agent: nowhere.yaml\n"
             "protocol:\n"
             "  type: hand1d\n");
  Run r = run_in_process(request(file, dir + "/out"));
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Contains(file + ":1:8: agent: cannot read the agent file '" + dir + "/nowhere.yaml'"));
  CHECK_THAT(r.err, Contains(file + ":3:9: protocol.type: 'hand1d' is a world type, not a protocol type"));

  write_file(file,
             "agent: agent.yaml\n"
             "protocol:\n"
             "  type: wolpert1995\n"
             "  params:\n"
             "    movements: -5\n"
             "    bins: 3\n");
  r = run_in_process(request(file, dir + "/out"));
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Contains(file + ":5:16: protocol.params.movements: expected an integer in [1, 100000000], got -5"));
  CHECK_THAT(r.err, Contains(file + ":6:5: protocol.params.bins: unknown key 'bins'"));

  write_file(file, "agent: agent.yaml\nprotocol:\n  type: wolpert1995\n  params: {movements: 10, units: 4}\n");
  r = run_in_process(request(file, dir + "/out"));
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Contains("protocol.params.units: movements (10) must be a multiple of units (4)"));

  write_file(file, "protocol: {type: wolpert1995}\n");
  r = run_in_process(request(file, dir + "/out"));
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Contains(file + ":1:1: missing required key 'agent'"));
}

TEST_CASE("overrides: --set goes to the experiment or, with agent., to the agent file, and errors name the override",
          "[experiment][config][overrides]") {
  const std::string dir = fresh_dir("sets");
  const std::string file = write_experiment(dir, "movements: 8, units: 2");
  ExperimentRequest req = request(file, dir + "/out");
  req.sets = {"protocol.params.movements=abc"};
  Run r = run_in_process(req);
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Contains("--set[0] protocol.params.movements=abc: protocol.params.movements: expected an integer"));

  req.sets = {"agent.modules.sms.params.believed_mass=heavy"};
  r = run_in_process(req);
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Contains("--set[0] agent.modules.sms.params.believed_mass=heavy: modules[0].params.believed_mass: "
                             "expected a number in [0.001, 1000], got \"heavy\""));

  req.sets = {"novalue"};
  r = run_in_process(req);
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Contains("--set[0] novalue: expected key.path=value"));

  req.sets = {"protocol.params.eta_key=modules.smz.params.eta"};
  r = run_in_process(req);
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Contains("modules.smz.params.eta=1 (protocol condition 'eta=1')"));
  CHECK_THAT(r.err, Contains("has no element named 'smz'"));

  // A valid override of each kind: the effective configuration shows both.
  req.sets = {"protocol.params.movements=4", "agent.modules.sms.params.believed_mass=0.8"};
  req.seed = 11;
  r = run_in_process(req);
  INFO(r.err);
  REQUIRE(r.code == 0);
  const std::string eff = read_file(dir + "/out/effective_config.yaml");
  CHECK_THAT(eff, Contains("seed: 11"));
  CHECK_THAT(eff, Contains("movements: 4"));
  CHECK_THAT(eff, Contains("believed_mass: 0.8"));
  CHECK_THAT(eff, Contains("label: eta=0.6"));
  CHECK_THAT(eff, Contains("- modules.sms.params.eta=1.4"));
  CHECK_THAT(eff, Contains("max_duration_s: 3"));
}

TEST_CASE("split_experiment_overrides routes agent.* to the agent file and --seed last", "[experiment][overrides]") {
  const SplitOverrides s = split_experiment_overrides({"agent.seed=3", "protocol.params.units=2"}, 9);
  REQUIRE(s.agent.size() == 1);
  CHECK(s.agent[0].path == "seed");
  CHECK(s.agent[0].text == "--set[0] agent.seed=3");
  REQUIRE(s.experiment.size() == 2);
  CHECK(s.experiment[0].path == "protocol.params.units");
  CHECK(s.experiment[1].path == "seed");
  CHECK(s.experiment[1].value == "9");
  CHECK_THROWS_AS(split_experiment_overrides({"agent=other.yaml"}, std::nullopt), ConfigError);
}
