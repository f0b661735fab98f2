#include <catch2/catch.hpp>

#include <lida/agent.hpp>
#include <lida/config.hpp>

#include "support.hpp"

using Catch::Matchers::Contains;
using lida::ConfigError;
using lida::Diagnostic;

namespace {

const char* kGood = R"(name: t
seed: 3
world:
  type: demo.track
  params:
    length: 5
modules:
  - name: senses
    type: demo.senses
  - name: pilot
    type: demo.pilot
    connections:
      senses: senses
  - name: motor
    type: demo.motor
    connections:
      intent: pilot
tasks:
  - type: demo.sample
    module: senses
    ticks_per_run: 5
)";

std::vector<Diagnostic> errors_of(const std::string& text, const std::vector<lida::Override>& ovs = {}) {
  auto reg = lida::test::demo_registry();
  try {
    lida::parse_agent_config(text, "agent.yaml", ovs, reg);
  } catch (const ConfigError& e) {
    return e.diagnostics();
  }
  return {};
}

std::string all(const std::vector<Diagnostic>& ds) {
  std::string s;
  for (const auto& d : ds) s += d.format() + "\n";
  return s;
}

}  // namespace

TEST_CASE("a valid agent file parses, with defaults filled in", "[config]") {
  auto reg = lida::test::demo_registry();
  auto cfg = lida::parse_agent_config(kGood, "agent.yaml", {}, reg);
  CHECK(cfg.seed == 3);
  REQUIRE(cfg.modules.size() == 3);
  CHECK(cfg.modules[1].params.get_double("gain") == 0.8);
  CHECK(cfg.world.params.get_double("length") == 5.0);
  CHECK(cfg.world.params.was_given("length"));
  CHECK_FALSE(cfg.world.params.was_given("max_speed"));
  REQUIRE(cfg.tasks.size() == 1);
  CHECK(cfg.tasks[0].name == "senses/demo.sample");
  CHECK(cfg.tasks[0].phase == 50);
}

TEST_CASE("an unknown key is reported at its line and column with a suggestion", "[config]") {
  std::string text = kGood;
  text.replace(text.find("    length: 5"), 13, "    lenght: 5");
  auto ds = errors_of(text);
  REQUIRE(ds.size() == 1);
  CHECK(ds[0].line == 6);
  CHECK(ds[0].column == 5);
  CHECK(ds[0].path == "world.params.lenght");
  CHECK(ds[0].format() == "agent.yaml:6:5: world.params.lenght: unknown key 'lenght' (did you mean 'length'?)");
}

TEST_CASE("wrong types, values out of range and missing keys are all reported together", "[config]") {
  const char* text = R"(seed: -4
world:
  type: demo.track
  params:
    length: "long"
    max_speed: 500
modules:
  - name: senses
    type: demo.senses
  - type: demo.motor
    params:
      gain: [1, 2]
tasks:
  - type: demo.sample
    module: senses
    ticks_per_run: 0
)";
  auto ds = errors_of(text);
  const std::string s = all(ds);
  INFO(s);
  CHECK_THAT(s, Contains("agent.yaml:1:7: seed: expected an integer in [0, 9223372036854775807], got -4"));
  CHECK_THAT(s, Contains("agent.yaml:5:13: world.params.length: expected a number in [1, 1000], got \"long\""));
  CHECK_THAT(s, Contains("agent.yaml:6:16: world.params.max_speed: expected a number in [0.01, 100], got 500"));
  CHECK_THAT(s, Contains("agent.yaml:10:5: modules[1]: missing required key 'name'"));
  CHECK_THAT(s, Contains("agent.yaml:12:13: modules[1].params.gain: expected a number in [0, 10], got a list"));
  CHECK_THAT(s, Contains("modules[1]: module '' (demo.motor) is missing its required connection 'intent'"));
  CHECK_THAT(s, Contains("agent.yaml:16:20: tasks[0].ticks_per_run: expected an integer in [1, 1000000000], got 0"));
  CHECK(ds.size() == 7);
}

TEST_CASE("unknown types, duplicate names and dangling or mistyped connections are errors", "[config]") {
  const char* text = R"(modules:
  - name: bad
    type: demo.sensse
  - name: senses
    type: demo.senses
  - name: senses
    type: demo.senses
  - name: pilot
    type: demo.pilot
    connections:
      sensess: senses
  - name: motor
    type: demo.motor
    connections:
      intent: senses
  - name: motor2
    type: demo.motor
    connections:
      intent: pilto
tasks:
  - type: demo.drive
    module: senses
  - type: demo.track
    module: motor
)";
  const auto ds = errors_of(text);
  const std::string s = all(ds);
  INFO(s);
  CHECK_THAT(s, Contains("agent.yaml:3:11: modules[0].type: unknown module type 'demo.sensse' (did you mean 'demo.senses'?)"));
  CHECK_THAT(s, Contains("agent.yaml:6:11: modules[2].name: duplicate module name 'senses' (also modules[1])"));
  CHECK_THAT(s, Contains("agent.yaml:11:7: modules[3].connections.sensess: module type 'demo.pilot' has no connection "
                         "'sensess' (did you mean 'senses'?)"));
  CHECK_THAT(s, Contains("modules[3]: module 'pilot' (demo.pilot) is missing its required connection 'senses'"));
  CHECK_THAT(s, Contains("agent.yaml:15:15: modules[4].connections.intent: connection 'intent' needs a module providing "
                         "'demo.intent', but 'senses' is a 'demo.senses', which provides demo.senses"));
  CHECK_THAT(s, Contains("agent.yaml:19:15: modules[5].connections.intent: connection 'intent' names module 'pilto', "
                         "which is not defined (did you mean 'pilot'?)"));
  CHECK_THAT(s, Contains("agent.yaml:22:13: tasks[0].module: task type 'demo.drive' runs on a module providing "
                         "'demo.motor', but 'senses' is a 'demo.senses', which provides demo.senses"));
  CHECK_THAT(s, Contains("agent.yaml:23:11: tasks[1].type: 'demo.track' is a world type, not a task type"));
  CHECK(ds.size() == 8);
}

TEST_CASE("invalid YAML is reported with its position", "[config]") {
  auto ds = errors_of("modules:\n  - name: [unclosed\n");
  REQUIRE(ds.size() == 1);
  CHECK(ds[0].line == 3);
  CHECK_THAT(ds[0].message, Contains("invalid YAML"));
}

TEST_CASE("an unknown top-level key lists the known ones when nothing is close", "[config]") {
  auto ds = errors_of("zzzzzz: 1\nmodules: []\n");
  REQUIRE(ds.size() == 1);
  CHECK_THAT(ds[0].format(), Contains("agent.yaml:1:1: zzzzzz: unknown key 'zzzzzz'; expected one of: name description seed"));
}

TEST_CASE("overrides from --set reach any parameter and is validated the same way", "[config][overrides]") {
  auto reg = lida::test::demo_registry();
  auto cfg = lida::parse_agent_config(
      kGood, "agent.yaml",
      {lida::parse_override("modules.pilot.params.gain=2.5"), lida::parse_override("world.params.max_speed=3"),
       lida::parse_override("tasks[0].ticks_per_run=7"), lida::parse_override("seed=11")},
      reg);
  CHECK(cfg.find_module("pilot")->params.get_double("gain") == 2.5);
  CHECK(cfg.world.params.get_double("max_speed") == 3.0);
  CHECK(cfg.tasks[0].ticks_per_run == 7);
  CHECK(cfg.seed == 11);

  auto ds = errors_of(kGood, {lida::parse_override("modules.pilot.params.gain=-1"),
                              lida::parse_override("modules.pilot.params.gian=1"),
                              lida::parse_override("modules.nobody.params.x=1")});
  const std::string s = all(ds);
  INFO(s);
  CHECK_THAT(s, Contains("--set modules.pilot.params.gain=-1: modules[1].params.gain: expected a number in [0, 100], got -1"));
  CHECK_THAT(s, Contains("--set modules.pilot.params.gian=1: modules[1].params.gian: unknown key 'gian' (did you mean 'gain'?)"));
  CHECK_THAT(s, Contains("--set modules.nobody.params.x=1: modules.nobody.params.x: 'modules' has no element named 'nobody'"));
  CHECK_THROWS_WITH(lida::parse_override("novalue"), Contains("expected key.path=value"));
}

TEST_CASE("the effective configuration round-trips through --print-config", "[config][overrides]") {
  auto reg = lida::test::demo_registry();
  auto cfg = lida::parse_agent_config(kGood, "agent.yaml", {lida::parse_override("modules.pilot.params.gain=1.5")}, reg);
  YAML::Emitter e;
  e << cfg.to_yaml();
  const std::string printed = e.c_str();
  CHECK_THAT(printed, Contains("gain: 1.5"));
  CHECK_THAT(printed, Contains("max_speed: 1"));
  auto again = lida::parse_agent_config(printed, "printed.yaml", {}, reg);
  CHECK(again.find_module("pilot")->params.get_double("gain") == 1.5);
  CHECK(again.tasks[0].ticks_per_run == 5);
}

TEST_CASE("every agent file in config/agents validates", "[config]") {
  for (const char* f : {"config/agents/demo.yaml", "config/agents/plugin_demo.yaml"}) {
    auto r = lida::test::run_lida(std::string("validate ") + f);
    INFO(r.err);
    CHECK(r.exit_code == 0);
    CHECK_THAT(r.out, Contains("valid"));
  }
}

TEST_CASE("parameter values print with 12 significant digits, lists too", "[config][params]") {
  CHECK(lida::value_to_text(lida::ParamValue{0.1}) == "0.1");
  CHECK(lida::value_to_text(lida::ParamValue{std::vector<double>{0.0, 0.1, 25.0, 0.3, 0.092}}) ==
        "[0, 0.1, 25, 0.3, 0.092]");
  CHECK(lida::value_to_text(lida::ParamValue{std::vector<double>{}}) == "[]");
  CHECK(lida::value_to_text(lida::ParamValue{std::vector<std::string>{"a", "b"}}) == "[a, b]");
  const lida::Manifest m = lida::ManifestBuilder("t", lida::TypeKind::Module, "doc")
                               .param_doubles("xyz", std::vector<double>{0.22, 0.0, 0.025}, -1.0, 1.0, "where", "m")
                               .build();
  CHECK(m.find_param("xyz")->default_text() == "[0.22, 0, 0.025]");
}

TEST_CASE("the values of --log lay levels over an agent's own: a default, per logger, the later one winning", "[config][logging]") {
  lida::LogLevels levels;
  levels.per_logger["lida.pam"] = spdlog::level::warn;
  lida::parse_log_options({"debug", "lida.sms=trace", "lida.sms=error"}).apply_to(levels);
  CHECK(levels.default_level == spdlog::level::debug);
  CHECK(levels.level_for("lida.sms") == spdlog::level::err);
  CHECK(levels.level_for("lida.pam") == spdlog::level::warn);
  CHECK(lida::parse_log_options({}).empty());
  try {
    lida::parse_log_options({"info", "lida.sms=loud"});
    FAIL("no error");
  } catch (const ConfigError& e) {
    REQUIRE(e.diagnostics().size() == 1);
    CHECK(e.diagnostics()[0].format() ==
          "--log lida.sms=loud: unknown level 'loud' (expected one of trace, debug, info, warn, error, critical, off)");
  }
}
