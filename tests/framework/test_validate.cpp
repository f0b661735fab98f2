#include <catch2/catch.hpp>

#include <string>

#include "support.hpp"

using Catch::Matchers::Contains;
using lida::test::run_lida;
using lida::test::temp_dir;
using lida::test::write_file;

namespace {

const std::string kNeeds =
    "an agent file has modules, a world file a world and no modules, an experiment file agent and protocol, a sweep "
    "file experiment and grid or points; give --kind agent|experiment|sweep|world to check it as one";

void refused(const std::string& args, const std::string& err) {
  INFO(args);
  const auto r = run_lida(args);
  CHECK(r.exit_code == 2);
  CHECK(r.out.empty());
  CHECK(r.err == err);
}

}  // namespace

TEST_CASE("lida validate tells agent, world, experiment and sweep files apart by their keys", "[cli][validate]") {
  const auto valid = [](const std::string& file, const std::string& verdict) {
    INFO(file);
    const auto r = run_lida("validate " + file);
    INFO(r.err);
    CHECK(r.exit_code == 0);
    CHECK(r.out == file + ": " + verdict + "\n");
  };
  valid("config/agents/plugin_demo.yaml", "valid agent (3 modules, 3 tasks, world demo.track)");
  valid("config/agents/wolpert_hand.yaml", "valid agent (2 modules, 1 task, world hand1d)");
  valid("config/worlds/youbot.yaml", "valid world (youbot)");
  valid("config/experiments/wolpert1995.yaml", "valid experiment (protocol wolpert1995, 3 conditions, 24 units, 7200 trials)");
  valid("config/experiments/paper.yaml", "valid experiment (protocol dong2015, 3 conditions, 290 units, 10150 trials)");
  valid("config/sweeps/wolpert_mass.yaml",
        "valid sweep (experiment config/experiments/wolpert1995.yaml, 6 points over agent.modules.sms.params.believed_mass)");
  valid("config/sweeps/paper_sensitivity.yaml", "valid sweep (experiment config/experiments/paper.yaml, 17 points over 9 keys)");

  // --set as the file's own command takes it: the experiment's `agent.` and `protocol.` keys.
  const auto set = run_lida("validate config/experiments/wolpert1995.yaml --set 'protocol.params.etas=[1.0]' --set protocol.params.movements=80");
  CHECK(set.exit_code == 0);
  CHECK(set.out == "config/experiments/wolpert1995.yaml: valid experiment (protocol wolpert1995, 1 condition, 8 units, 80 trials)\n");
  // --kind forces the kind: an agent file's world alone.
  const auto world = run_lida("validate config/agents/plugin_demo.yaml --kind world");
  CHECK(world.exit_code == 0);
  CHECK(world.out == "config/agents/plugin_demo.yaml: valid world (demo.track)\n");
}

TEST_CASE("lida validate names what each kind of file needs when it cannot tell the kind", "[cli][validate]") {
  const std::string dir = temp_dir();
  write_file(dir + "/empty.yaml", "");
  write_file(dir + "/plain.yaml", "name: x\nseed: 1\n");
  write_file(dir + "/list.yaml", "- a\n- b\n");
  write_file(dir + "/both.yaml", "protocol: {type: wolpert1995}\ngrid: {seed: [1, 2]}\n");
  const std::string head = "lida: configuration error:\n  ";
  const std::string cannot = ": cannot tell which kind of file this is: ";
  refused("validate " + dir + "/empty.yaml", head + dir + "/empty.yaml" + cannot + "it is empty; " + kNeeds + "\n");
  refused("validate " + dir + "/plain.yaml", head + dir + "/plain.yaml" + cannot + kNeeds + "\n");
  refused("validate " + dir + "/list.yaml", head + dir + "/list.yaml" + cannot + "it is a list, not a map; " + kNeeds + "\n");
  refused("validate " + dir + "/both.yaml",
          head + dir + "/both.yaml" + cannot +
              "'protocol' is a key of an experiment file, 'grid' of a sweep file; give --kind agent|experiment|sweep|world "
              "to check it as one\n");
  // Forced, it is checked as that kind.
  const auto forced = run_lida("validate " + dir + "/plain.yaml --kind experiment");
  CHECK(forced.exit_code == 2);
  CHECK_THAT(forced.err, Contains(dir + "/plain.yaml:1:1: missing required key 'agent' (the agent file, relative to this file)"));
  refused("validate " + dir + "/plain.yaml --kind frob",
          "--kind: frob not in {agent,experiment,sweep,world}\nRun with --help for more information.\n");
}

TEST_CASE("lida validate runs the checks of the command that runs the file", "[cli][validate]") {
  const std::string dir = temp_dir();
  const std::string head = "lida: configuration error:\n  ";
  // An experiment: every condition's agent, with the experiment's overrides.
  refused("validate config/experiments/wolpert1995.yaml --set agent.modules.sms.params.believed_mass=-1",
          head + "--set[0] agent.modules.sms.params.believed_mass=-1: modules[1].params.believed_mass: expected a number in "
                 "[0.001, 1000], got -1\n");
  refused("validate config/experiments/wolpert1995.yaml --set 'protocol.params.etas=[1.0, -2]'",
          head + "--set[0] protocol.params.etas=[1.0, -2]: protocol.params.etas[1]: expected a number in [1e-06, 2], got -2\n");
  // A sweep: every point, the point named.
  write_file(dir + "/sweep.yaml", "experiment: " + lida::test::source_path("config/experiments/wolpert1995.yaml") +
                                      "\ngrid:\n  agent.modules.sms.params.believed_mass: [1.0, -1]\n");
  refused("validate " + dir + "/sweep.yaml",
          head + dir + "/sweep.yaml:3:49: grid.agent.modules.sms.params.believed_mass[1]: modules[1].params.believed_mass: "
                 "expected a number in [0.001, 1000], got -1 (point 1: agent.modules.sms.params.believed_mass=-1)\n");
  // A world: its reader and its URDF.
  write_file(dir + "/cut.urdf", lida::test::read_file(lida::test::source_path("worlds/youbot/urdf/youbot_arm.urdf")).substr(0, 3000));
  const auto urdf = run_lida("validate config/worlds/youbot.yaml --set world.params.urdf=" + dir + "/cut.urdf");
  CHECK(urdf.exit_code == 2);
  CHECK_THAT(urdf.err, Contains(head + "--set[0] world.params.urdf=" + dir + "/cut.urdf: world.params.urdf: " + dir +
                                "/cut.urdf: not a valid URDF document: Error reading end tag.\n"));
  write_file(dir + "/noworld.yaml", "modules:\n  - name: ws\n    type: lida.workspace\n");
  refused("validate " + dir + "/noworld.yaml --kind world",
          head + dir + "/noworld.yaml: no world section; a world file has one (world: {type: …, params: …})\n");
}
