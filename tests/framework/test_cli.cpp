#include <catch2/catch.hpp>

#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>

#include "support.hpp"

using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;
using lida::test::run_lida;

TEST_CASE("lida --version and --help exit 0, bad usage exits 2", "[cli]") {
  auto v = run_lida("--version");
  CHECK(v.exit_code == 0);
  CHECK_THAT(v.out, Contains("lida 0.1.0"));
  auto h = run_lida("--help");
  CHECK(h.exit_code == 0);
  CHECK_THAT(h.out, Contains("validate"));
  CHECK(run_lida("").exit_code == 2);
  CHECK(run_lida("frobnicate").exit_code == 2);
  auto missing = run_lida("run");
  CHECK(missing.exit_code == 2);
  CHECK_THAT(missing.err, Contains("agent is required"));
  CHECK(run_lida("run config/agents/plugin_demo.yaml --ticks -3").exit_code == 2);
}

TEST_CASE("numeric options are refused with their bounds, never clamped", "[cli]") {
  const auto refused = [](const std::string& args, const std::string& message) {
    INFO(args);
    auto r = run_lida(args);
    CHECK(r.exit_code == 2);
    CHECK_THAT(r.err, StartsWith(message + "\n"));
  };
  const std::string agent = "run config/agents/plugin_demo.yaml ";
  refused(agent + "--seed 99999999999999999999",
          "--seed: expected an integer from 0 to 9223372036854775807, got 99999999999999999999");
  refused(agent + "--ticks -3", "--ticks: expected an integer from 0 to 9223372036854775807, got -3");
  refused(agent + "--ticks 2.5", "--ticks: expected an integer from 0 to 9223372036854775807, got 2.5");
  refused(agent + "--real-time nan", "--real-time: expected a finite number of at least 0, got nan");
  refused(agent + "--real-time inf", "--real-time: expected a finite number of at least 0, got inf");
  refused(agent + "--real-time -1", "--real-time: expected a finite number of at least 0, got -1");
  refused("bench tick --tasks 0", "--tasks: expected an integer from 1 to 1000000, got 0");
  refused("bench tick --ticks 0", "--ticks: expected an integer from 1 to 9223372036854775807, got 0");
  refused("bench paper --trials 0", "--trials: expected an integer from 1 to 9223372036854775807, got 0");
  refused("bench paper --repeats 0", "--repeats: expected an integer from 1 to 2147483647, got 0");
  refused("bench paper --seed 99999999999999999999",
          "--seed: expected an integer from 0 to 9223372036854775807, got 99999999999999999999");
  CHECK(run_lida(agent + "--ticks 2 --seed 9223372036854775807 --real-time 0").exit_code == 0);
}

TEST_CASE("the rank timeout option of experiment and sweep takes 1 to 86400 seconds and needs --mpi", "[cli][mpi]") {
  for (const std::string command : {"experiment config/experiments/wolpert1995.yaml", "sweep config/sweeps/wolpert_mass.yaml"}) {
    INFO(command);
    for (const char* value : {"0", "86401", "2.5", "x"}) {
      auto r = run_lida(command + " --out unused --mpi --rank-timeout " + value);
      CHECK(r.exit_code == 2);
      CHECK_THAT(r.err, StartsWith(std::string("--rank-timeout: expected an integer from 1 to 86400, got ") + value + "\n"));
    }
    auto alone = run_lida(command + " --out unused --rank-timeout 10");
    CHECK(alone.exit_code == 2);
    CHECK_THAT(alone.err, StartsWith("--rank-timeout requires --mpi\n"));
  }
  CHECK_FALSE(std::filesystem::exists("unused"));
}

TEST_CASE("under a launcher only rank 0 reports a usage error", "[cli][mpi]") {
  // What mpirun and srun put into every rank's environment.
  for (const char* name : {"OMPI_COMM_WORLD_RANK", "SLURM_PROCID"}) {
    INFO(name);
    ::setenv(name, "1", 1);
    auto other = run_lida("experiment --out");
    ::setenv(name, "0", 1);
    auto first = run_lida("experiment --out");
    ::unsetenv(name);
    CHECK(other.exit_code == 2);
    CHECK(other.err.empty());
    CHECK(first.exit_code == 2);
    CHECK_THAT(first.err, Contains("--out"));
  }
  ::setenv("PMI_RANK", "x", 1);  // not a number: as if no launcher
  auto odd = run_lida("experiment --out");
  ::unsetenv("PMI_RANK");
  CHECK(odd.exit_code == 2);
  CHECK_FALSE(odd.err.empty());
}

TEST_CASE("lida validate exits 2 for a stray comma where a value should start, not loop forever", "[cli][config]") {
  // Found by the fuzz targets (tests/fuzz/regressions): yaml-cpp's parser reported a document
  // of null at the comma without end.
  const std::string file = lida::test::temp_dir() + "/stray_comma.yaml";
  lida::test::write_file(file, ", a\n");
  auto r = run_lida("validate " + file);
  CHECK(r.exit_code == 2);
  CHECK(r.err == "lida: configuration error:\n  " + file + ":1:1: invalid YAML: unexpected ',' where a value should start\n");
}

TEST_CASE("lida validate exits 0 for a valid file and 2 with every error listed", "[cli][config]") {
  const std::string bad = lida::test::temp_dir() + "/bad.yaml";
  lida::test::write_file(bad, "seed: x\nmodules:\n  - name: m\n    type: demo.motr\n");
  auto r = run_lida("validate " + bad);
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.err, Contains("lida: configuration errors:"));
  CHECK_THAT(r.err, Contains("bad.yaml:1:7: seed: expected an integer, got \"x\""));
  CHECK_THAT(r.err, Contains("bad.yaml:4:11: modules[0].type: unknown module type 'demo.motr' (did you mean 'demo.motor'?)"));
  auto missing = run_lida("validate /nonexistent.yaml");
  CHECK(missing.exit_code == 2);
  CHECK_THAT(missing.err, Contains("/nonexistent.yaml: cannot read the file"));
}

TEST_CASE("lida validate, experiment and sweep exit 2 for a directory or a device", "[cli][inputs]") {
  const std::string dir = lida::test::temp_dir();
  auto v = run_lida("validate " + dir);
  CHECK(v.exit_code == 2);
  CHECK_THAT(v.err, Contains(dir + ": is a directory, not a file"));
  auto e = run_lida("experiment /dev/zero --out " + dir + "/never");
  CHECK(e.exit_code == 2);
  CHECK_THAT(e.err, Contains("/dev/zero: not a regular file (a character device)"));
  auto s = run_lida("sweep " + dir + " --out " + dir + "/never");
  CHECK(s.exit_code == 2);
  CHECK_THAT(s.err, Contains(dir + ": is a directory, not a file"));
}

TEST_CASE("lida validate exits 2 for a duplicate key, naming both positions", "[cli][inputs]") {
  const std::string dup = lida::test::temp_dir() + "/dup.yaml";
  lida::test::write_file(dup, "seed: 7\nname: d\nseed: 8\n");
  auto r = run_lida("validate " + dup);
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.err, Contains(dup + ":3:1: seed: duplicate key (first at " + dup + ":1:1)"));
}

TEST_CASE("lida validate exits 2 for a plugin path that is a directory, saying so", "[cli][inputs][plugins]") {
  const std::string dir = lida::test::temp_dir() + "/plugdir";
  std::filesystem::create_directories(dir);
  auto r = run_lida("validate config/agents/plugin_demo.yaml --set plugins[0]=" + dir);
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.err, Contains("plugin '" + dir + "': " + dir + ": is a directory, not a plugin library"));
}

TEST_CASE("lida run prints the effective configuration with overrides applied", "[cli][overrides]") {
  auto r = run_lida("run config/agents/plugin_demo.yaml --print-config --seed 9 --set modules.pilot.params.gain=0.5");
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  CHECK_THAT(r.out, Contains("seed: 9"));
  CHECK_THAT(r.out, Contains("gain: 0.5"));
  CHECK_THAT(r.out, Contains("decay_per_tick: 0.02"));
  auto bad = run_lida("run config/agents/plugin_demo.yaml --set modules.pilot.params.gain=fast");
  CHECK(bad.exit_code == 2);
  CHECK_THAT(bad.err, Contains("--set[0] modules.pilot.params.gain=fast: modules[1].params.gain: expected a number in [0, 100], got \"fast\""));
}

TEST_CASE("log lines carry the logger name, the tick and the cycle, levels are per logger", "[cli][logging]") {
  auto r = run_lida("run config/agents/plugin_demo.yaml --ticks 30 --log info --log lida.pilot=debug");
  REQUIRE(r.exit_code == 0);
  CHECK_THAT(r.err, Contains("[debug] [lida.pilot] [tick 10 cycle 1] decision 1: offset"));
  CHECK_THAT(r.err, !Contains("[lida.motor]"));
  CHECK_THAT(r.out, Contains("ran 30 ticks, 3 cognitive cycles"));
  auto all = run_lida("run config/agents/plugin_demo.yaml --ticks 30 --log debug");
  CHECK_THAT(all.err, Contains("[debug] [lida.motor] [tick 10 cycle 1] motor command velocity="));
  CHECK_THAT(all.err, Contains("[debug] [lida.senses] [tick 5 cycle 0] sampled 2 channels"));
  auto bad = run_lida("run config/agents/plugin_demo.yaml --log lida.pilot=loud");
  CHECK(bad.exit_code == 2);
  CHECK_THAT(bad.err, StartsWith("--log: lida.pilot=loud: unknown level 'loud' (expected one of trace, debug, info, warn, "
                                 "error, critical, off)\n"));
}

TEST_CASE("the same seed gives a byte-identical trace, another seed does not", "[cli][determinism]") {
  const std::string dir = lida::test::temp_dir();
  auto a = run_lida("run config/agents/plugin_demo.yaml --ticks 400 --trace " + dir + "/a.jsonl");
  auto b = run_lida("run config/agents/plugin_demo.yaml --ticks 400 --trace " + dir + "/b.jsonl");
  auto c = run_lida("run config/agents/plugin_demo.yaml --ticks 400 --seed 43 --trace " + dir + "/c.jsonl");
  REQUIRE(a.exit_code == 0);
  REQUIRE(b.exit_code == 0);
  REQUIRE(c.exit_code == 0);
  const std::string ta = lida::test::read_file(dir + "/a.jsonl");
  CHECK(ta.size() > 1000);
  CHECK(ta == lida::test::read_file(dir + "/b.jsonl"));
  CHECK(ta != lida::test::read_file(dir + "/c.jsonl"));
  CHECK_THAT(ta, StartsWith(R"({"tick":0,"cycle":0,"module":"agent","event":"trace","data":{"format":"lida-trace","version":2,"agent":"plugin_demo","seed":42}})"
                            "\n"
                            R"({"tick":0,"cycle":0,"module":"agent","event":"start","data":{"agent":"plugin_demo")"));
  CHECK_THAT(ta, Contains(R"({"tick":10,"cycle":1,"module":"pilot","event":"decision","data":{"offset":)"));
  auto tasks = run_lida("run config/agents/plugin_demo.yaml --ticks 5 --set logging.trace_tasks=true --trace " + dir + "/t.jsonl");
  CHECK_THAT(lida::test::read_file(dir + "/t.jsonl"),
             Contains(R"({"tick":1,"cycle":0,"module":"agent","event":"task_run","data":{"task":"motor/demo.drive","id":3,"run":1}})"));
}

TEST_CASE("a trace is written through a symlink, into a FIFO and to stdout, and never replaces a device", "[cli][trace]") {
  namespace fs = std::filesystem;
  const std::string dir = lida::test::temp_dir() + "/trace-targets";
  fs::create_directories(dir);
  const std::string run = "run config/agents/plugin_demo.yaml --ticks 30 --trace ";
  auto plain = run_lida(run + dir + "/plain.jsonl");
  REQUIRE(plain.exit_code == 0);
  const std::string expected = lida::test::read_file(dir + "/plain.jsonl");
  REQUIRE(expected.size() > 100);

  // A symlink stays a symlink; its target gets the trace.
  lida::test::write_file(dir + "/target.jsonl", "old\n");
  fs::create_symlink("target.jsonl", dir + "/link.jsonl");
  REQUIRE(run_lida(run + dir + "/link.jsonl").exit_code == 0);
  CHECK(fs::is_symlink(dir + "/link.jsonl"));
  CHECK(lida::test::read_file(dir + "/target.jsonl") == expected);
  CHECK_FALSE(fs::exists(dir + "/target.jsonl.part"));

  // A FIFO with a reader gets the trace and stays a FIFO.
  const std::string fifo = dir + "/trace.fifo";
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  REQUIRE(std::system(("(cat '" + fifo + "' > '" + dir + "/read.jsonl'; touch '" + dir + "/read.done') &").c_str()) == 0);
  REQUIRE(run_lida(run + fifo).exit_code == 0);
  for (int i = 0; i < 100 && !fs::exists(dir + "/read.done"); ++i) ::usleep(50000);
  CHECK(lida::test::read_file(dir + "/read.jsonl") == expected);
  CHECK(fs::is_fifo(fifo));

  // `-` streams to standard output; the closing line goes to standard error.
  auto dash = run_lida(run + "-");
  REQUIRE(dash.exit_code == 0);
  CHECK(dash.out == expected);
  CHECK_THAT(dash.err, Contains("ran 30 ticks"));
  // So does /dev/stdout, here a regular file: written where it is, never over the closing line.
  auto dev_stdout = run_lida(run + "/dev/stdout");
  REQUIRE(dev_stdout.exit_code == 0);
  CHECK(dev_stdout.out == expected);

  if (fs::exists("/dev/null")) {
    REQUIRE(run_lida(run + "/dev/null").exit_code == 0);
    CHECK(fs::is_character_file("/dev/null"));
  }
  auto directory = run_lida(run + dir);
  CHECK(directory.exit_code == 1);
  CHECK_THAT(directory.err, Contains("lida: error: cannot open trace file '" + dir + "': it is a directory"));
}

TEST_CASE("lida run stops at SIGTERM as at Ctrl-C, with exit 143 and its trace complete", "[cli][interrupt]") {
  const std::string dir = lida::test::temp_dir();
  const std::string script = "cd '" + std::string(LIDA_SOURCE_DIR) + "' && ('" + LIDA_BINARY +
                             "' run config/agents/plugin_demo.yaml --ticks 1000000000 --trace '" + dir +
                             "/term.jsonl' > '" + dir + "/term.out' 2>&1 & p=$!; sleep 1; kill -TERM $p; wait $p; echo $? > '" +
                             dir + "/term.code')";
  REQUIRE(std::system(script.c_str()) == 0);
  CHECK(lida::test::read_file(dir + "/term.code") == "143\n");
  CHECK_THAT(lida::test::read_file(dir + "/term.out"), Contains(" (interrupted)\n"));
  const std::string trace = lida::test::read_file(dir + "/term.jsonl");
  REQUIRE(!trace.empty());
  CHECK(trace.back() == '\n');
  CHECK_THAT(trace, Contains(R"("event":"stop")"));
}

TEST_CASE("stepping is driven through a pipe: cycle, tick, print, continue", "[cli][step]") {
  auto r = run_lida("run config/agents/plugin_demo.yaml --ticks 100 --step", "\n\nt\nt 4\np pilot\np nobody\np world\nc\n");
  INFO(r.out);
  REQUIRE(r.exit_code == 0);
  // Piped commands are echoed after their prompt; Enter prints a digest of the cycle it ran.
  CHECK_THAT(r.out, Contains("lida[tick 0 cycle 0]> \nticks 1 to 10, cycle 1:\n"
                             "  cycle event [decision, tick 10]: offset=0.8411 velocity=0.6729 decisions=1\n"
                             "lida[tick 10 cycle 1]> \nticks 11 to 20, cycle 2:\n"));
  CHECK_THAT(r.out, Contains("lida[tick 20 cycle 2]> t\nlida[tick 21 cycle 2]> t 4\n"
                             "lida[tick 25 cycle 2]> p pilot\npilot: intent velocity="));
  CHECK_THAT(r.out, Contains("no module 'nobody'; modules: senses pilot motor world"));
  CHECK_THAT(r.out, Contains("world: cart at "));
  CHECK_THAT(r.out, Contains("done at tick 100 cycle 10"));
}

TEST_CASE("stepping quits cleanly on q, and runs to the end when the input runs dry", "[cli][step]") {
  auto q = run_lida("run config/agents/plugin_demo.yaml --ticks 100 --step", "\nq\n");
  CHECK(q.exit_code == 0);
  CHECK_THAT(q.out, Contains("quit at tick 10"));
  CHECK_THAT(q.out, Contains("ran 10 ticks, 1 cognitive cycles (quit)"));
  auto dry = run_lida("run config/agents/plugin_demo.yaml --ticks 100 --step", "t\n");
  CHECK(dry.exit_code == 0);
  CHECK_THAT(dry.out, Contains("(end of input: continuing)"));
  CHECK_THAT(dry.out, Contains("ran 100 ticks"));
}

TEST_CASE("lida bench tick prints its figures", "[cli][bench]") {
  auto r = run_lida("bench tick --tasks 12 --ticks 150");
  REQUIRE(r.exit_code == 0);
  CHECK_THAT(r.out, Contains("task_runs=476 "));  // 2 × (150 + 30 + 30 + 15 + 10 + 3)
  CHECK_THAT(r.out, StartsWith("ticks_per_s="));
}

TEST_CASE("docs/configuration.md lists exactly what the manifests declare", "[cli][docs]") {
  auto r = run_lida("list --markdown --plugin demo_pilot");
  REQUIRE(r.exit_code == 0);
  const std::string doc = lida::test::read_file(lida::test::source_path("docs/configuration.md"));
  const std::string begin = "<!-- BEGIN GENERATED: lida list --markdown --plugin demo_pilot -->\n\n";
  const auto b = doc.find(begin);
  const auto e = doc.find("\n<!-- END GENERATED -->");
  REQUIRE(b != std::string::npos);
  REQUIRE(e != std::string::npos);
  std::string body = r.out;
  while (!body.empty() && body.back() == '\n') body.pop_back();
  INFO("regenerate with tools/gen_config_docs.sh");
  CHECK(doc.substr(b + begin.size(), e - b - begin.size()) == body + "\n");
}

TEST_CASE("a factory that throws is a located configuration error with exit code 2", "[cli][config]") {
  const std::string plugin = std::string(LIDA_FIXTURE_DIR) + "/liblida_fixture_throwing.so";
  const std::string cast = lida::test::temp_dir() + "/cast.yaml";
  lida::test::write_file(cast, "plugins: [" + plugin + "]\nmodules:\n  - {name: m, type: fixture.plain}\ntasks:\n  - {type: fixture.cast, module: m}\n");
  auto r = run_lida("run " + cast);
  CHECK(r.exit_code == 2);
  CHECK(r.err == "lida: configuration error:\n  " + cast +
                     ":5:5: tasks[0]: building task 'm/fixture.cast' (type fixture.cast) on module 'm' failed: std::bad_cast\n");
  const std::string broken = lida::test::temp_dir() + "/broken.yaml";
  lida::test::write_file(broken, "plugins: [" + plugin + "]\nmodules:\n  - {name: m, type: fixture.plain}\n  - name: dev\n    type: fixture.broken\n");
  auto b = run_lida("validate " + broken);
  CHECK(b.exit_code == 2);
  CHECK(b.err == "lida: configuration error:\n  " + broken +
                     ":4:5: modules[1]: building module 'dev' (type fixture.broken) failed: no device at /dev/fixture\n");
}

TEST_CASE("lida list shows extension types under their interface, and --kind selects one", "[cli][registry]") {
  auto r = run_lida("list --kind lida.eta_policy");
  CHECK(r.exit_code == 0);
  CHECK_THAT(r.out, StartsWith("lida.eta_policy types (5):\n  fading_memory  [built-in]\n"));
  CHECK_THAT(r.out, Contains("  fixed  [built-in]\n      η held at `eta` for every trial\n      eta (number) = 1  [0.01, 10]  η of every trial\n"));
  auto tools = run_lida("list --kind lida.world_tool");
  CHECK_THAT(tools.out, StartsWith("lida.world_tool types (1):\n  youbot.probe  [built-in]\n"));
  auto bad = run_lida("list --kind lida.eta_polcy");
  CHECK(bad.exit_code == 2);
  CHECK(bad.err == "lida: configuration error:\n  --kind lida.eta_polcy: no such kind of type (did you mean 'lida.eta_policy'?)\n");
}

TEST_CASE("lida world offers the commands of the registered world types, a plugin's too", "[cli][registry]") {
  const std::string flat = lida::test::temp_dir() + "/flat.yaml";
  lida::test::write_file(flat, "world:\n  type: fixture.flat\n  params: {width: 2.5}\n");
  ::setenv("LIDA_PLUGIN_PATH", (std::string(LIDA_FIXTURE_DIR) + "/world_tool").c_str(), 1);
  auto help = run_lida("world --help");
  auto r = run_lida("world describe " + flat + " --greeting hi --loud --repeat 2");
  auto bad = run_lida("world describe " + flat + " --repeat 4");
  auto other = run_lida("world describe config/worlds/youbot.yaml");
  ::unsetenv("LIDA_PLUGIN_PATH");
  CHECK_THAT(help.out, Contains("describe                    Describes a flat world"));
  CHECK_THAT(help.out, Contains("probe "));
  CHECK(r.exit_code == 0);
  CHECK(r.out == "HI from a fixture.flat world 2.5 m wide in " + flat + "\nHI from a fixture.flat world 2.5 m wide in " + flat + "\n");
  CHECK(bad.exit_code == 2);
  CHECK(bad.err == "lida: configuration error:\n  lida world describe: repeat: expected an integer in [1, 3], got 4\n");
  CHECK(other.exit_code == 2);
  CHECK(other.err == "lida: configuration error:\n  config/worlds/youbot.yaml:15:3: world.type: `lida world describe` runs the "
                     "fixture.flat world, got world type 'youbot'\n");
  // Without the plugin there is no such command.
  CHECK(run_lida("world describe " + flat).exit_code == 2);
}
