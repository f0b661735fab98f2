#include <catch2/catch.hpp>

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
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

