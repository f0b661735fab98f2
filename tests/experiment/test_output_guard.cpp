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

#include <lida/experiment/output_lock.hpp>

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
                           ": --overwrite removes only lida's own files, and this directory also holds files that are not "
                           "lida's: extra/, notes.txt; nothing was removed: move them away or choose another directory\n");
  CHECK(exists(out + "/effective_config.yaml"));
  CHECK(exists(out + "/notes.txt"));

  // A directory that is no lida output directory is never cleared.
  const std::string other = dir + "/other";
  std::filesystem::create_directories(other);
  write_file(other + "/data.csv", "x\n1\n");
  const Run stranger = run_cli(file + " --out " + other + " --no-plots --overwrite");
  CHECK(stranger.code == 2);
  CHECK(stranger.err == "lida: configuration error:\n  --out " + other +
                            ": --overwrite clears only a lida output directory, and this one holds no effective_config.yaml; "
                            "it holds files that are not lida's: data.csv; empty it yourself or choose another directory\n");
  CHECK(read_file(other + "/data.csv") == "x\n1\n");
}

TEST_CASE("a user's notes.md in a finished --out survives --overwrite byte for byte, and the errors name it as not lida's",
          "[experiment][cli][output_dir]") {
  const std::string dir = fresh_dir("foreign");
  const std::string file = write_experiment(dir, "movements: 60, units: 2");
  const std::string out = dir + "/out";
  REQUIRE(run_cli(file + " --out " + out + " --no-plots").code == 0);
  const std::vector<std::string> files = files_in(out);
  REQUIRE(files == std::vector<std::string>{"bias_variance.csv", "bias_variance_by_eta.csv", "effective_config.yaml",
                                            "report.md", "summary.json", "trials.csv"});
  // A Markdown file and a file without an extension of the user's, with bytes no run writes.
  const std::string notes = "# my notes\r\n\tseed 3 looks right \xc3\xa9\n";
  write_file(out + "/notes.md", notes);
  write_file(out + "/log", "");
  std::vector<std::string> before;
  for (const auto& f : files) before.push_back(read_file(out + "/" + f));
  auto unchanged = [&] {
    CHECK(read_file(out + "/notes.md") == notes);
    CHECK(read_file(out + "/log").empty());
    for (std::size_t i = 0; i < files.size(); ++i) CHECK(read_file(out + "/" + files[i]) == before[i]);
  };

  const Run again = run_cli(file + " --out " + out + " --no-plots");
  CHECK(again.code == 2);
  CHECK(again.err == "lida: configuration error:\n  --out " + out +
                         ": this output directory already holds files of another run (bias_variance.csv, "
                         "bias_variance_by_eta.csv, effective_config.yaml, …) and files that are not lida's: log, notes.md; "
                         "pass --resume to continue that run, or move them away and pass --overwrite to replace it\n");
  unchanged();

  // --overwrite refuses too: it would leave the user's files beside another run's.
  const Run over = run_cli(file + " --out " + out + " --no-plots --seed 4 --overwrite");
  CHECK(over.code == 2);
  CHECK(over.err == "lida: configuration error:\n  --out " + out +
                        ": --overwrite removes only lida's own files, and this directory also holds files that are not "
                        "lida's: log, notes.md; nothing was removed: move them away or choose another directory\n");
  CHECK(over.out.empty());
  unchanged();

  // lida's files are known by their exact names: those of any protocol (fig2.png is dong2015's),
  // the runner's, and the unfinished temporary files of those names; a temporary file of
  // another name is not lida's.
  std::filesystem::rename(out + "/notes.md", dir + "/notes.md");
  std::filesystem::rename(out + "/log", dir + "/log");
  write_file(out + "/fig2.png", "old plot");
  write_file(out + "/faults.json", "[]\n");
  write_file(out + "/.probe.json.77.part", "half");
  write_file(out + "/summary.json.part.123", "half");
  write_file(out + "/draft.md.part.5", "half");
  const Run temp = run_cli(file + " --out " + out + " --no-plots --seed 4 --overwrite");
  CHECK(temp.code == 2);
  CHECK(temp.err == "lida: configuration error:\n  --out " + out +
                        ": --overwrite removes only lida's own files, and this directory also holds files that are not "
                        "lida's: .probe.json.77.part, draft.md.part.5; nothing was removed: move them away or choose "
                        "another directory\n");
  CHECK(exists(out + "/fig2.png"));
  std::filesystem::remove(out + "/.probe.json.77.part");
  std::filesystem::remove(out + "/draft.md.part.5");
  const Run replaced = run_cli(file + " --out " + out + " --no-plots --seed 4 --overwrite");
  INFO(replaced.err);
  CHECK(replaced.code == 0);
  CHECK(files_in(out) == files);
  CHECK_THAT(read_file(out + "/effective_config.yaml"), Contains("\nseed: 4\n"));
  CHECK(read_file(dir + "/notes.md") == notes);
}

TEST_CASE("a --out holding only files that are not lida's is refused naming them, with or without --overwrite",
          "[experiment][cli][output_dir]") {
  const std::string dir = fresh_dir("foreign-only");
  const std::string file = write_experiment(dir, "movements: 60, units: 2");
  const std::string out = dir + "/out";
  std::filesystem::create_directories(out + "/plots");
  write_file(out + "/log", "started\n");
  // Named like lida's files, but there is no effective_config.yaml: not a lida output directory.
  write_file(out + "/trials.csv", "a\n1\n");
  const Run plain = run_cli(file + " --out " + out + " --no-plots");
  CHECK(plain.code == 2);
  CHECK(plain.err == "lida: configuration error:\n  --out " + out +
                         ": this output directory holds files that are not lida's: log, plots/, trials.csv; move them "
                         "away or choose another directory\n");
  const Run over = run_cli(file + " --out " + out + " --no-plots --overwrite");
  CHECK(over.code == 2);
  CHECK(over.err == "lida: configuration error:\n  --out " + out +
                        ": --overwrite clears only a lida output directory, and this one holds no effective_config.yaml; "
                        "it holds files that are not lida's: log, plots/, trials.csv; empty it yourself or choose another "
                        "directory\n");
  CHECK(read_file(out + "/log") == "started\n");
  CHECK(read_file(out + "/trials.csv") == "a\n1\n");
  CHECK(files_in(out) == std::vector<std::string>{"log", "plots", "trials.csv"});
}

TEST_CASE("temporary_of: the file a temporary file is written for", "[experiment][output_dir]") {
  CHECK(temporary_of("trials.csv.part.4711") == "trials.csv");
  CHECK(temporary_of("fig2.png.part") == "fig2.png");
  CHECK(temporary_of(".probe.json.123.part") == "probe.json");
  CHECK(temporary_of("notes.md") == "");
  CHECK(temporary_of("notes.md.part.x1") == "");
  CHECK(temporary_of("a.part.") == "");
  CHECK(temporary_of(".part") == "");
  CHECK(temporary_of(".hidden.part") == ".hidden");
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
