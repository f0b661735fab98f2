#include <catch2/catch.hpp>

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "support.hpp"

using Catch::Matchers::Contains;
using namespace lida;
using namespace lida::test;

extern char** environ;

namespace {

// `lida ARGS…` as a child process, its output in LOGS.out and LOGS.err.
struct Child {
  pid_t pid = 0;
  std::string out_file;
  std::string err_file;
};

Child spawn_lida(const std::vector<std::string>& args, const std::string& logs) {
  Child c;
  c.out_file = logs + ".out";
  c.err_file = logs + ".err";
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 1, c.out_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&fa, 2, c.err_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  std::vector<std::string> all{LIDA_EXPERIMENT_CLI};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  REQUIRE(posix_spawn(&c.pid, argv[0], &fa, nullptr, argv.data(), environ) == 0);
  posix_spawn_file_actions_destroy(&fa);
  return c;
}

// Waits until `file` holds `text` (60 s at most).
void wait_for_text(const std::string& file, const std::string& text) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (read_file(file).find(text) == std::string::npos && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  REQUIRE_THAT(read_file(file), Contains(text));
}

// The exit code, or 128 + the signal that ended the child.
int wait_child(const Child& c) {
  int status = 0;
  REQUIRE(::waitpid(c.pid, &status, 0) == c.pid);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

}  // namespace

TEST_CASE("two runs into one --out: the second refuses at once naming the holder's pid, the first keeps its own files",
          "[experiment][cli][output_dir]") {
  const std::string dir = fresh_dir("two-runs");
  const std::string file = write_experiment(dir, "movements: 20000, units: 2");
  const std::string out = dir + "/same";
  const Child first = spawn_lida({"experiment", file, "--out", out, "--no-plots"}, dir + "/first");
  wait_for_text(first.err_file, "experiment tiny:");
  const auto before = std::chrono::steady_clock::now();
  const Run second = run_cli(file + " --out " + out + " --no-plots --seed 4");
  CHECK(std::chrono::steady_clock::now() - before < std::chrono::seconds(5));
  CHECK(second.code == 2);
  CHECK(second.err == "lida: configuration error:\n  --out " + out + ": another lida run (pid " + std::to_string(first.pid) +
                          ") is writing into this directory; wait for it to end or choose another directory\n");
  CHECK(second.out.empty());
  INFO(read_file(first.err_file));
  REQUIRE(wait_child(first) == 0);
  // Exactly the files the first run lists, none of the second's, no lock and no temporary file.
  std::vector<std::string> listed;
  const std::string listing = read_file(first.out_file);
  for (const std::string& f : files_in(out)) {
    CHECK(f.find(".part") == std::string::npos);
    CHECK_THAT(listing, Contains("  " + out + "/" + f + "\n"));
  }
  CHECK(files_in(out) == std::vector<std::string>{"bias_variance.csv", "bias_variance_by_eta.csv", "effective_config.yaml",
                                                  "report.md", "summary.json", "trials.csv"});
  CHECK_THAT(read_file(out + "/effective_config.yaml"), Contains("\nseed: 3\n"));
}

TEST_CASE("SIGTERM mid-run of a reduced paper experiment: exit 143, the finished trials kept, the summary interrupted",
          "[experiment][cli][interrupt][slow]") {
  const std::string dir = fresh_dir("sigterm");
  const std::string out = dir + "/paper";
  const Child c = spawn_lida({"experiment", std::string(LIDA_SOURCE_DIR) + "/config/experiments/paper.yaml", "--out", out, "--no-plots",
                              "--progress", "lines", "--set", "protocol.params.blocks=2", "--set",
                              "protocol.params.sequences=2", "--set", "protocol.params.experiments=[exp1, exp2]"},
                             dir + "/run");
  wait_for_text(c.err_file, "progress: ");
  REQUIRE(::kill(c.pid, SIGTERM) == 0);
  const int code = wait_child(c);
  const std::string err = read_file(c.err_file), listing = read_file(c.out_file);
  INFO(err);
  CHECK(code == 143);
  CHECK_THAT(listing, Contains("(interrupted: the completed trials are kept)"));
  CHECK_THAT(read_file(out + "/summary.json"), Contains("\"interrupted\": true"));
  const auto rows = parse_csv(read_file(out + "/trials.csv"));
  CHECK(rows.size() >= 2);
  for (const auto& r : rows) CHECK(r.size() == rows.front().size());
  for (const auto& f : files_in(out)) CHECK(f.find(".part") == std::string::npos);
}

TEST_CASE("a rerun into a finished --out is refused and changes nothing, --overwrite replaces lida's files only",
          "[experiment][cli][output_dir]") {
  const std::string dir = fresh_dir("rerun");
  const std::string file = write_experiment(dir, "movements: 60, units: 2");
  const std::string out = dir + "/out";
  REQUIRE(run_cli(file + " --out " + out + " --no-plots").code == 0);
  const std::vector<std::string> files = files_in(out);
  std::vector<std::string> before;
  for (const auto& f : files) before.push_back(read_file(out + "/" + f));

  const Run again = run_cli(file + " --out " + out + " --no-plots --seed 4");
  CHECK(again.code == 2);
  CHECK(again.err == "lida: configuration error:\n  --out " + out +
                         ": this output directory already holds files of another run (bias_variance.csv, "
                         "bias_variance_by_eta.csv, effective_config.yaml, …); pass --overwrite to replace them or --resume "
                         "to continue that run\n");
  REQUIRE(files_in(out) == files);
  for (std::size_t i = 0; i < files.size(); ++i) CHECK(read_file(out + "/" + files[i]) == before[i]);

  // --overwrite: the new run's files only (an old file the new run does not write is gone too).
  write_file(out + "/faults.json", "[]\n");
  write_file(out + "/trials.csv.part.99999", "half");
  const Run over = run_cli(file + " --out " + out + " --no-plots --seed 4 --overwrite");
  CHECK(over.code == 0);
  CHECK(files_in(out) == files);
  CHECK_THAT(read_file(out + "/effective_config.yaml"), Contains("\nseed: 4\n"));

  // Never what lida did not write: refused, nothing removed.
  write_file(out + "/notes.txt", "mine\n");
  std::filesystem::create_directories(out + "/extra");
  const Run foreign = run_cli(file + " --out " + out + " --no-plots --overwrite");
  CHECK(foreign.code == 2);
  CHECK(foreign.err == "lida: configuration error:\n  --out " + out +
                           ": --overwrite clears only the files lida writes, and this directory also holds extra/, notes.txt "
                           "(not written by lida); move them away or choose another directory\n");
  CHECK(exists(out + "/effective_config.yaml"));
  CHECK(exists(out + "/notes.txt"));

  // A directory that is no lida output directory is never cleared.
  const std::string other = dir + "/other";
  std::filesystem::create_directories(other);
  write_file(other + "/data.csv", "x\n1\n");
  const Run stranger = run_cli(file + " --out " + other + " --no-plots --overwrite");
  CHECK(stranger.code == 2);
  CHECK(stranger.err == "lida: configuration error:\n  --out " + other +
                            ": --overwrite clears only a lida output directory, and this one holds no effective_config.yaml "
                            "(it holds data.csv); empty it yourself or choose another directory\n");
  CHECK(read_file(other + "/data.csv") == "x\n1\n");
}

TEST_CASE("a rerun with --overwrite killed with SIGKILL leaves no old file beside its effective_config.yaml",
          "[experiment][cli][output_dir]") {
  const std::string dir = fresh_dir("killed-rerun");
  const std::string old_file = write_experiment(dir, "movements: 60, units: 2");
  const std::string out = dir + "/out";
  REQUIRE(run_cli(old_file + " --out " + out + " --no-plots").code == 0);
  const std::string file = dir + "/long.yaml";
  write_file(file, "name: long\nagent: agent.yaml\nseed: 3\nplots: false\nprotocol:\n  type: wolpert1995\n"
                   "  params: {movements: 400000, units: 2}\n");
  const Child c = spawn_lida({"experiment", file, "--out", out, "--no-plots", "--overwrite"}, dir + "/rerun");
  wait_for_text(c.err_file, "experiment long:");
  REQUIRE(::kill(c.pid, SIGKILL) == 0);
  CHECK(wait_child(c) == 128 + SIGKILL);
  // The new run's effective configuration, its lock file (its process died with the lock) and
  // its folder of finished units for --resume (none finished), nothing else.
  CHECK(files_in(out) == std::vector<std::string>{".lida.lock", ".units", "effective_config.yaml"});
  CHECK(files_in(out + "/.units").empty());
  CHECK_THAT(read_file(out + "/effective_config.yaml"), Contains("name: long"));
  // The next run takes the dead run's lock over.
  CHECK(run_cli(old_file + " --out " + out + " --no-plots --overwrite").code == 0);
  CHECK_FALSE(exists(out + "/.lida.lock"));
}
