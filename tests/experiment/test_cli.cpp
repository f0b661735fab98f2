#include <catch2/catch.hpp>

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <thread>

#include <lida/protocols/wolpert1995.hpp>

#include "support.hpp"

using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;
using namespace lida;
using namespace lida::test;

extern char** environ;

namespace {

bool python_has_matplotlib() { return std::system("/usr/bin/python3 -c 'import matplotlib' > /dev/null 2>&1") == 0; }

// Every line of a CSV file has the header's number of fields, and the file ends with a newline.
void check_complete_csv(const std::string& path, std::size_t min_rows) {
  const std::string text = read_file(path);
  REQUIRE(!text.empty());
  CHECK(text.back() == '\n');
  const auto rows = parse_csv(text);
  CHECK(rows.size() >= min_rows + 1);
  for (const auto& r : rows) REQUIRE(r.size() == rows.front().size());
}

}  // namespace

TEST_CASE("lida experiment: exit codes for bad files and bad usage", "[experiment][cli]") {
  const std::string dir = fresh_dir("cli-errors");
  write_file(dir + "/bad.yaml", "agent: agent.yaml\nprotocol: {type: wolpert1995, params: {movments: 3}}\n");
  write_file(dir + "/agent.yaml", agent_yaml());
  Run r = run_cli("'" + dir + "/bad.yaml' --out '" + dir + "/out'");
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Contains("bad.yaml:2:40: protocol.params.movments: unknown key 'movments' (did you mean 'movements'?)"));
  r = run_cli("'" + dir + "/bad.yaml'");
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Contains("--out is required"));
  r = run_cli("'" + dir + "/bad.yaml' --out x --threads 0");
  CHECK(r.code == 2);
  CHECK_THAT(r.err, StartsWith("--threads: expected an integer from 1 to 1024, got 0\n"));
  r = run_cli("'" + dir + "/bad.yaml' --out ''");
  CHECK(r.code == 2);
  CHECK_THAT(r.err, StartsWith("--out: expected a path, got an empty string\n"));
  r = run_cli("'" + dir + "/bad.yaml' --out x --seed 99999999999999999999");
  CHECK(r.code == 2);
  CHECK_THAT(r.err, StartsWith("--seed: expected an integer from 0 to 9223372036854775807, got 99999999999999999999\n"));
  r = run_cli("'" + dir + "/none.yaml' --out '" + dir + "/out'");
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Contains("none.yaml: cannot read the file"));
}

TEST_CASE("lida experiment without a terminal prints plain progress lines", "[experiment][cli][progress]") {
  const std::string dir = fresh_dir("cli-progress");
  const std::string file = write_experiment(dir, "movements: 10, units: 2, etas: [1.0], max_duration_s: 0.3");
  const Run r = run_cli("'" + file + "' --out '" + dir + "/out' --threads 2 --no-plots");
  INFO(r.err);
  REQUIRE(r.code == 0);
  CHECK_THAT(r.err, Contains("experiment tiny: 10 trials in 2 units (1 condition) on 2 threads"));
  CHECK_THAT(r.err, Contains("progress: 50% (5/10 trials)"));
  CHECK_THAT(r.err, Contains("progress: 100% (10/10 trials)"));
  CHECK_THAT(r.err, Contains("finished: 10/10 trials"));
  CHECK(r.err.find('\r') == std::string::npos);
  CHECK_THAT(r.out, Contains("experiment tiny: 10/10 trials"));
  check_complete_csv(dir + "/out/trials.csv", 10);
}

TEST_CASE("plots: a missing Python is a warning, the data are kept, exit 0, and with matplotlib a PNG is drawn",
          "[experiment][cli][plots]") {
  const std::string dir = fresh_dir("cli-plots");
  const std::string file = write_experiment(dir, "movements: 12, units: 2, etas: [1.0, 0.6], max_duration_s: 0.5", "", true);
  Run r = run_cli("'" + file + "' --out '" + dir + "/nopy'", "LIDA_PYTHON=/nonexistent/python3");
  CHECK(r.code == 0);
  CHECK_THAT(r.err, Contains("lida: warning: no Python interpreter at /nonexistent/python3, so no plots were drawn"));
  CHECK(files_in(dir + "/nopy") == std::vector<std::string>{"bias_variance.csv", "bias_variance_by_eta.csv",
                                                             "effective_config.yaml", "report.md", "summary.json",
                                                             "trials.csv"});
  if (!python_has_matplotlib()) {
    WARN("/usr/bin/python3 cannot import matplotlib: the PNG is not checked");
    return;
  }
  r = run_cli("'" + file + "' --out '" + dir + "/plots'");
  INFO(r.err);
  REQUIRE(r.code == 0);
  CHECK(r.err.find("warning") == std::string::npos);
  const std::string png = read_file(dir + "/plots/bias_variance.png");
  REQUIRE(png.size() > 1000);
  CHECK(png.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0);
  for (const auto& f : files_in(dir + "/plots")) CHECK(f.find(".part") == std::string::npos);
  // Exactly the files the protocol says it writes (what --overwrite removes) and the runner's.
  std::vector<std::string> declared = wolpert1995::Wolpert1995Protocol().output_files();
  declared.emplace_back("effective_config.yaml");
  std::sort(declared.begin(), declared.end());
  CHECK(files_in(dir + "/plots") == declared);
}

TEST_CASE("Ctrl-C: the child stops after its current trials, writes complete files and exits 130",
          "[experiment][cli][interrupt][slow]") {
  const std::string dir = fresh_dir("cli-sigint");
  const std::string file = write_experiment(dir, "movements: 400000, units: 4");
  const std::string out_file = dir + "/stdout", err_file = dir + "/stderr";
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 1, out_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&fa, 2, err_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  const std::string out_dir = dir + "/out";
  std::vector<std::string> args{LIDA_EXPERIMENT_CLI, "experiment", file, "--out", out_dir, "--threads", "2", "--no-plots"};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  REQUIRE(posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), environ) == 0);
  posix_spawn_file_actions_destroy(&fa);

  // Wait until it runs trials, then let it work a little.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (read_file(err_file).find("experiment tiny:") == std::string::npos && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  std::this_thread::sleep_for(std::chrono::milliseconds(700));
  REQUIRE(::kill(pid, SIGINT) == 0);
  int status = 0;
  REQUIRE(::waitpid(pid, &status, 0) == pid);
  REQUIRE(WIFEXITED(status));
  const std::string err = read_file(err_file), out = read_file(out_file);
  INFO(err);
  CHECK(WEXITSTATUS(status) == 130);
  CHECK_THAT(out, Contains("(interrupted: the completed trials are kept)"));
  CHECK_THAT(err, Contains("interrupted: "));
  check_complete_csv(out_dir + "/trials.csv", 1);
  check_complete_csv(out_dir + "/bias_variance.csv", 1);
  for (const auto& f : files_in(out_dir)) CHECK(f.find(".part") == std::string::npos);
  CHECK_THAT(read_file(out_dir + "/summary.json"), Contains("\"interrupted\": true"));
}

TEST_CASE("lida experiment --strict: exit 3 when a check fails, 0 when all pass, a plain run is not affected",
          "[experiment][cli][strict]") {
  const std::string dir = fresh_dir("cli-strict");
  // The default protocol with the fixture's wrong-mass estimator: every check passes (7200
  // movements, under a second).
  const std::string file = write_experiment(dir, "");
  Run r = run_cli("'" + file + "' --out '" + dir + "/pass' --strict --no-plots");
  INFO(r.err);
  CHECK(r.code == 0);
  CHECK_THAT(r.out, Contains("passed: true"));
  CHECK(r.err.find("--strict") == std::string::npos);

  // A peak window the bias cannot meet: interior_peak_then_decline fails.
  const std::string failing = " --set 'protocol.params.peak_window_s=[2.5, 3.0]' --no-plots";
  r = run_cli("'" + file + "' --out '" + dir + "/fail' --strict" + failing);
  CHECK(r.code == 3);
  CHECK_THAT(r.err, Contains("lida: --strict: not passed: interior_peak_then_decline"));
  CHECK(exists(dir + "/fail/summary.json"));  // the outputs are written all the same
  CHECK_THAT(read_file(dir + "/fail/summary.json"), Contains("\"passed\": false"));

  r = run_cli("'" + file + "' --out '" + dir + "/plain'" + failing);
  CHECK(r.code == 0);  // without --strict a failed check is a result, not an error

  // Usage and configuration errors stay 2 with --strict.
  r = run_cli("'" + file + "' --out '" + dir + "/bad' --strict --set protocol.params.movements=abc");
  CHECK(r.code == 2);
}
