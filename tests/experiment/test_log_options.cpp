// `--log` on lida experiment and lida sweep: levels for every unit's agent that change what the
// agents print and no byte of any result file.
#include <catch2/catch.hpp>

#include <sys/wait.h>

#include <cstdlib>
#include <string>

#include "support.hpp"

using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;
using namespace lida::test;

namespace {

const std::string kExperiment = std::string(LIDA_SOURCE_DIR) + "/config/experiments/wolpert1995.yaml";
const std::string kReduced =
    " --set 'protocol.params.etas=[1.0]' --set protocol.params.movements=8 --set protocol.params.units=2 --no-plots "
    "--progress none";

// Every file of `a` is in `b` with the same bytes, and no other.
void same_files(const std::string& a, const std::string& b) {
  const auto files = files_in(a);
  REQUIRE(!files.empty());
  CHECK(files == files_in(b));
  for (const auto& f : files) {
    INFO(f);
    CHECK(read_file(a + "/" + f) == read_file(b + "/" + f));
  }
}

// `text` with every `from` replaced by `to`.
std::string replaced(std::string text, const std::string& from, const std::string& to) {
  for (std::size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size()))
    text.replace(at, from.size(), to);
  return text;
}

// `lida sweep ARGS` as a child process.
Run run_sweep_cli(const std::string& args) {
  const std::string base = fresh_dir("sweep-log-run");
  const std::string cmd = "'" LIDA_EXPERIMENT_CLI "' sweep " + args + " < /dev/null > '" + base + "/out' 2> '" + base + "/err'";
  const int status = std::system(cmd.c_str());
  return Run{WIFEXITED(status) ? WEXITSTATUS(status) : -1, read_file(base + "/out"), read_file(base + "/err")};
}

}  // namespace

TEST_CASE("lida experiment --log lida.sms=debug prints that logger's debug lines and changes no result byte",
          "[experiment][cli][logging]") {
  const std::string quiet = fresh_dir("log-quiet");
  const std::string loud = fresh_dir("log-loud");
  const Run q = run_cli(kExperiment + " --out '" + quiet + "'" + kReduced);
  const Run l = run_cli(kExperiment + " --out '" + loud + "'" + kReduced + " --log lida.sms=debug");
  INFO(l.err);
  REQUIRE(q.code == 0);
  REQUIRE(l.code == 0);
  CHECK_THAT(q.err, !Contains("[debug]"));
  CHECK_THAT(l.err, Contains("[debug] [lida.sms] [tick 0 cycle 0] trial start: fixed → η=1.0000"));
  CHECK_THAT(l.err, Contains("[debug] [lida.sms] [tick 1 cycle 0] MKF step 1:"));
  CHECK_THAT(l.err, !Contains("[debug] [lida.sensory_memory]"));
  same_files(quiet, loud);
  CHECK(replaced(q.out, quiet, loud) == l.out);

  // --log LEVEL is every logger's default; a logger's own level wins over it.
  const std::string all = fresh_dir("log-all");
  const Run a = run_cli(kExperiment + " --out '" + all + "'" + kReduced + " --log debug");
  REQUIRE(a.code == 0);
  CHECK_THAT(a.err, Contains("[debug] [lida.sms] [tick 0 cycle 0] trial start: fixed → η=1.0000"));
  same_files(quiet, all);
  const Run b = run_cli(kExperiment + " --out '" + fresh_dir("log-but") + "'" + kReduced + " --log debug --log lida.sms=info");
  REQUIRE(b.code == 0);
  CHECK_THAT(b.err, !Contains("[debug] [lida.sms]"));

  const Run bad = run_cli(kExperiment + " --out '" + fresh_dir("log-bad") + "'" + kReduced + " --log lida.sms=loud");
  CHECK(bad.code == 2);
  CHECK_THAT(bad.err, StartsWith("--log: lida.sms=loud: unknown level 'loud' (expected one of trace, debug, info, warn, "
                                 "error, critical, off)\n"));
  const Run unnamed = run_cli(kExperiment + " --out '" + fresh_dir("log-unnamed") + "'" + kReduced + " --log =debug");
  CHECK(unnamed.code == 2);
  CHECK_THAT(unnamed.err, StartsWith("--log: =debug: no logger name before '=' (lida.<module>=LEVEL)\n"));
}

TEST_CASE("the --set of docs/experiments.md sets a logger whose name has dots", "[experiment][cli][logging]") {
  const std::string dir = fresh_dir("log-set");
  const Run r = run_cli(kExperiment + " --out '" + dir + "'" + kReduced + " --set 'agent.logging.loggers={lida.sms: debug}'");
  INFO(r.err);
  REQUIRE(r.code == 0);
  CHECK_THAT(r.err, Contains("[debug] [lida.sms] [tick 0 cycle 0] trial start: fixed → η=1.0000"));
  // Unlike --log, an override is part of the experiment as run.
  CHECK_THAT(read_file(dir + "/effective_config.yaml"), Contains("lida.sms: debug"));
}

TEST_CASE("lida sweep --log applies to every point's agents and changes no result byte", "[experiment][sweep][cli][logging]") {
  const std::string sweep = std::string(LIDA_SOURCE_DIR) + "/config/sweeps/wolpert_mass.yaml";
  const std::string reduced = " --set protocol.params.movements=4 --set protocol.params.units=1 --no-plots --progress none";
  const std::string quiet = fresh_dir("sweep-log-quiet");
  const std::string loud = fresh_dir("sweep-log-loud");
  const Run q = run_sweep_cli(sweep + " --out '" + quiet + "'" + reduced);
  // The sweep file sets agent.logging.level=warn; a logger's own level wins over it.
  const Run l = run_sweep_cli(sweep + " --out '" + loud + "'" + reduced + " --log lida.sms=debug");
  INFO(l.err);
  REQUIRE(q.code == 0);
  REQUIRE(l.code == 0);
  CHECK_THAT(q.err, !Contains("[debug]"));
  CHECK_THAT(l.err, Contains("[debug] [lida.sms] [tick 0 cycle 0] trial start: fixed → η=1.0000"));
  CHECK(read_file(quiet + "/sweep.csv") == read_file(loud + "/sweep.csv"));
  for (const auto& point : {"point-000", "point-005"}) same_files(quiet + "/" + point, loud + "/" + point);
  const Run bad = run_sweep_cli(sweep + " --out '" + fresh_dir("sweep-log-bad") + "'" + reduced + " --log loud");
  CHECK(bad.code == 2);
  CHECK_THAT(bad.err, StartsWith("--log: loud: unknown level 'loud' (expected one of trace, debug, info, warn, error, "
                                 "critical, off)\n"));
}
