#include <filesystem>

#include <catch2/catch.hpp>

#include <lida/plugin.hpp>

#include "support.hpp"

using Catch::Matchers::Contains;

namespace {
std::string fixture(const std::string& name) { return std::string(LIDA_FIXTURE_DIR) + "/" + name; }
}  // namespace

TEST_CASE("a plugin registers its types with their origin", "[plugins]") {
  lida::Registry reg;
  lida::register_builtins(reg);
  const std::string path = std::string(LIDA_PLUGIN_DIR) + "/libdemo_pilot.so";
  auto lib = lida::load_plugin(reg, path);
  REQUIRE(lib != nullptr);
  CHECK(lib->info().api_version == LIDA_PLUGIN_API_VERSION);
  const auto* t = reg.find("demo.pilot");
  REQUIRE(t != nullptr);
  CHECK_THAT(t->origin, Contains("libdemo_pilot.so"));
  CHECK(t->library == lib);
  CHECK(reg.find("demo.senses")->origin == "built-in");
  CHECK(lida::load_plugin(reg, path) == nullptr);  // once per path
}

TEST_CASE("a plugin stays loaded while an agent made from it lives", "[plugins]") {
  std::unique_ptr<lida::Agent> agent;
  std::weak_ptr<lida::PluginLibrary> weak;
  {
    lida::Registry reg = lida::test::demo_registry();
    weak = reg.find("demo.pilot")->library;
    auto cfg = lida::load_agent_config(lida::test::source_path("config/agents/plugin_demo.yaml"), {}, reg);
    agent = std::make_unique<lida::Agent>(cfg, reg);
  }
  CHECK_FALSE(weak.expired());  // the registry is gone; the agent holds the library
  agent->run_ticks(50);
  CHECK(agent->module_summary("pilot").find("decisions") != std::string::npos);
  agent.reset();
  CHECK(weak.expired());
}

TEST_CASE("each plugin error names the file and what it offered", "[plugins]") {
  lida::Registry reg;
  lida::register_builtins(reg);
  CHECK_THROWS_WITH(lida::load_plugin(reg, "/nonexistent/libx.so"), Contains("plugin '/nonexistent/libx.so': file not found"));
  const std::string text = lida::test::temp_dir() + "/libtext.so";
  lida::test::write_file(text, "not a library\n");
  CHECK_THROWS_WITH(lida::load_plugin(reg, text), Contains("libtext.so': not a shared library (no ELF header)"));
  CHECK_THROWS_WITH(lida::load_plugin(reg, fixture("liblida_fixture_no_entry.so")),
                    Contains("liblida_fixture_no_entry.so': no entry point 'lida_plugin_entry'"));
  CHECK_THROWS_WITH(lida::load_plugin(reg, fixture("liblida_fixture_bad_version.so")),
                    Contains("(fixture_bad_version): built for plugin API version 99, this lida 0.1.0 needs version 1"));
  CHECK_THROWS_WITH(lida::load_plugin(reg, fixture("liblida_fixture_duplicate.so")),
                    Contains("(fixture_duplicate): offers module type 'demo.senses', which is already registered by built-in"));
  CHECK(reg.find("fixture.unique") == nullptr);  // all or nothing
}

TEST_CASE("plugins are found by name in the agent's folder and in LIDA_PLUGIN_PATH", "[plugins]") {
  CHECK_THROWS_WITH(lida::resolve_plugin("no_such_plugin", "/tmp"),
                    Contains("plugin 'no_such_plugin' not found; tried:\n    /tmp/libno_such_plugin.so"));
  ::setenv("LIDA_PLUGIN_PATH", LIDA_FIXTURE_DIR, 1);
  CHECK_THAT(lida::resolve_plugin("lida_fixture_no_entry", "/tmp"), Contains("fixtures/liblida_fixture_no_entry.so"));
  ::unsetenv("LIDA_PLUGIN_PATH");
  auto r = lida::test::run_lida("validate config/agents/plugin_demo.yaml --set plugins[0]=nope");
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.err, Contains("--set[0] plugins[0]=nope: plugins[0]: plugin 'nope' not found; tried:"));
}

TEST_CASE("lida list shows plugin types with their parameters", "[plugins][cli]") {
  auto r = lida::test::run_lida("list --kind module");
  CHECK(r.exit_code == 0);
  CHECK_THAT(r.out, Contains("demo.senses  [built-in]"));
  auto p = lida::test::run_lida(std::string("list --plugin ") + LIDA_PLUGIN_DIR + "/libdemo_pilot.so --kind module");
  CHECK(p.exit_code == 0);
  CHECK_THAT(p.out, Contains("demo.pilot  [plugin "));
  CHECK_THAT(p.out, Contains("gain (number) = 0.8  [0, 100]  [1/s]  velocity = gain × sensed beacon offset"));
  auto bad = lida::test::run_lida(std::string("list --plugin ") + LIDA_FIXTURE_DIR + "/liblida_fixture_duplicate.so");
  CHECK(bad.exit_code == 2);
  CHECK_THAT(bad.err, Contains("already registered by built-in"));
}
