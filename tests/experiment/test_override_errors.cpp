// `lida experiment` and `lida sweep`: an error in a command-line --set names the override by
// its place among the --set options and its text; one in a file keeps the file's position.

#include <catch2/catch.hpp>

#include <sys/wait.h>

#include <cstdlib>
#include <string>

#include "support.hpp"

using lida::test::fresh_dir;
using lida::test::read_file;

namespace {

// The lida command from the source directory (the files' relative paths as a user types them).
lida::test::Run run_lida(const std::string& args, const std::string& base) {
  const std::string cmd = "cd '" LIDA_SOURCE_DIR "' && '" LIDA_EXPERIMENT_CLI "' " + args + " < /dev/null > '" + base +
                          ".out' 2> '" + base + ".err'";
  const int status = std::system(cmd.c_str());
  lida::test::Run r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = read_file(base + ".out");
  r.err = read_file(base + ".err");
  return r;
}

}  // namespace

TEST_CASE("experiment and sweep --set errors name the override, file errors their position", "[experiment][sweep][overrides][inputs]") {
  const std::string out = fresh_dir("override_errors");
  const auto refused = [&](const std::string& args, const std::string& error) {
    INFO(args);
    const auto r = run_lida(args + " --out '" + out + "/x'", out + "/run");
    CHECK(r.code == 2);
    CHECK(r.err == "lida: configuration error:\n  " + error + "\n");
  };
  const std::string experiment = "experiment config/experiments/wolpert1995.yaml ";
  refused(experiment + "--set protocol.params.movements=0",
          "--set[0] protocol.params.movements=0: protocol.params.movements: expected an integer in [1, 100000000], got 0");
  refused(experiment + "--set plots=true --set nosuch.key=1",
          "--set[1] nosuch.key=1: nosuch: unknown key 'nosuch'; expected one of: name agent seed protocol plots on_fault");
  refused(experiment + "--set seed=2 --set agent.modules.sms.params.believed_mass=-1",
          "--set[1] agent.modules.sms.params.believed_mass=-1: modules[1].params.believed_mass: expected a number in "
          "[0.001, 1000], got -1");
  refused(experiment + "--set agent.nosuch=1",
          "--set[0] agent.nosuch=1: nosuch: unknown key 'nosuch'; expected one of: name description seed ticks logging "
          "plugins world modules tasks");

  // The sweep file sets protocol.params.movements=240 itself (its set[0], line 8): the
  // command line's value is the one checked, and blamed.
  const std::string sweep = "sweep config/sweeps/wolpert_mass.yaml ";
  refused(sweep + "--set protocol.params.movements=0",
          "--set[0] protocol.params.movements=0: protocol.params.movements: expected an integer in [1, 100000000], got 0");
  refused(sweep + "--set plots=true --set nosuch.key=1",
          "--set[1] nosuch.key=1: nosuch: unknown key 'nosuch'; expected one of: name agent seed protocol plots on_fault");
  refused(sweep + "--set seed=3 --set agent.modules.sms.params.believed_mass=2",
          "--set[1] agent.modules.sms.params.believed_mass=2: agent.modules.sms.params.believed_mass: "
          "'agent.modules.sms.params.believed_mass' is swept by config/sweeps/wolpert_mass.yaml; fix it or sweep it, not both");
}
