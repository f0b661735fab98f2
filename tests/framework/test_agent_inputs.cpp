// Agent files and overrides the loader must refuse, each with its exact message and exit code.

#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "support.hpp"

using lida::test::run_lida;
using lida::test::temp_dir;
using lida::test::write_file;

namespace {

// `lida validate` of a file holding `text`; the file is named `name` in the temporary directory.
lida::test::CommandResult validate_text(const std::string& name, const std::string& text) {
  const std::string path = temp_dir() + "/" + name;
  write_file(path, text);
  return run_lida("validate --kind agent '" + path + "'");
}

}  // namespace

TEST_CASE("an empty, a comment-only and a nameless agent file are errors", "[config][inputs]") {
  const std::string dir = temp_dir();
  for (const auto& [name, text] : {std::pair<std::string, std::string>{"empty.yaml", ""},
                                   {"comments.yaml", "# nothing but a comment\n\n"}}) {
    INFO(name);
    const auto r = validate_text(name, text);
    CHECK(r.exit_code == 2);
    CHECK(r.err == "lida: configuration error:\n  " + dir + "/" + name +
                       ": empty agent file: expected a map with at least 'name' and 'modules'\n");
  }
  const auto nameless = validate_text("nameless.yaml", "name: \"\"\nmodules: {}\n");
  CHECK(nameless.exit_code == 2);
  CHECK(nameless.err == "lida: configuration error:\n  " + dir + "/nameless.yaml:1:7: name: expected a non-empty name, got \"\"\n");
}

TEST_CASE("an agent with neither modules nor a world is an error unless its modules are an empty map", "[config][inputs]") {
  const std::string dir = temp_dir();
  const auto bare = validate_text("bare.yaml", "# a test agent\nname: bare\nseed: 3\n");
  CHECK(bare.exit_code == 2);
  CHECK(bare.err == "lida: configuration error:\n  " + dir +
                        "/bare.yaml:2:1: the agent has no modules and no world (write `modules: {}` for an agent of none)\n");

  const auto none = validate_text("none.yaml", "name: none\nmodules: {}\n");
  CHECK(none.exit_code == 0);
  CHECK(none.out == dir + "/none.yaml: valid agent (0 modules, 0 tasks)\n");
  const auto empty_list = validate_text("empty_list.yaml", "name: none\nmodules: []\n");
  CHECK(empty_list.exit_code == 0);

  // A map that is not empty is still not a list of modules.
  const auto map = validate_text("map.yaml", "name: m\nmodules: {a: 1}\n");
  CHECK(map.exit_code == 2);
  CHECK(map.err == "lida: configuration error:\n  " + dir + "/map.yaml:2:10: modules: expected a list of modules, got a map\n");
}

TEST_CASE("a missing plugin is one error, its path normalised, the types it may provide a note on it", "[plugins][inputs]") {
  const std::string dir = temp_dir();
  const auto r = validate_text("uses_missing.yaml",
                               "name: p\n"
                               "plugins: [./sub/.././libnope.so]\n"
                               "world: {type: demo.track}\n"
                               "modules:\n"
                               "  - {name: senses, type: demo.senses}\n"
                               "  - {name: pilot, type: demo.pilot, connections: {senses: senses}}\n"
                               "  - {name: second, type: demo.pilot}\n"
                               "  - {name: motor, type: demo.motr}\n"
                               "tasks:\n"
                               "  - {type: demo.decide, module: pilot}\n");
  CHECK(r.exit_code == 2);
  CHECK(r.err == "lida: configuration error:\n  " + dir +
                     "/uses_missing.yaml:2:11: plugins[0]: plugin './sub/.././libnope.so' not found; tried:\n"
                     "    " + dir + "/libnope.so\n"
                     "    not checked, as a plugin that failed to load may provide them: demo.pilot (modules[1].type), "
                     "demo.pilot (modules[2].type), demo.motr (modules[3].type), demo.decide (tasks[0].type)\n");
}

TEST_CASE("a broken library in LIDA_PLUGIN_PATH is skipped with a warning until an agent names it", "[plugins][inputs]") {
  // One library without the entry point, one that dlopen refuses (an ELF header and nothing more).
  const std::string dir = temp_dir() + "/broken_plugins";
  std::filesystem::create_directories(dir);
  std::filesystem::copy_file(std::string(LIDA_FIXTURE_DIR) + "/liblida_fixture_no_entry.so", dir + "/liblida_fixture_no_entry.so",
                             std::filesystem::copy_options::overwrite_existing);
  write_file(dir + "/libtruncated.so", lida::test::read_file(std::string(LIDA_FIXTURE_DIR) + "/liblida_fixture_no_entry.so").substr(0, 200));
  const std::string warnings =
      "lida: warning: skipped plugin '" + dir + "/liblida_fixture_no_entry.so': no entry point 'lida_plugin_entry' "
      "(define it with LIDA_PLUGIN(...) and build the library with lida_add_plugin())\n"
      "lida: warning: skipped plugin '" + dir + "/libtruncated.so': cannot be loaded as a shared library: " + dir +
      "/libtruncated.so: cannot read file data\n";
  ::setenv("LIDA_PLUGIN_PATH", (dir + "/./").c_str(), 1);
  const auto list = run_lida("list --kind world");
  const auto run = run_lida("run config/agents/demo.yaml --ticks 2");
  const std::string agent = temp_dir() + "/names_broken.yaml";
  write_file(agent, "name: b\nplugins: [lida_fixture_no_entry]\nmodules: {}\n");
  const auto named = run_lida("validate '" + agent + "'");
  ::unsetenv("LIDA_PLUGIN_PATH");

  CHECK(list.exit_code == 0);
  CHECK(list.err == warnings);
  CHECK(list.out.find("  demo.track  [built-in]") != std::string::npos);
  CHECK(run.exit_code == 0);
  CHECK(run.err == warnings);
  CHECK(run.out == "ran 2 ticks, 1 cognitive cycles\n");
  CHECK(named.exit_code == 2);
  CHECK(named.err == warnings + "lida: configuration error:\n  " + agent + ":2:11: plugins[0]: plugin '" + dir +
                         "/liblida_fixture_no_entry.so': no entry point 'lida_plugin_entry' (define it with LIDA_PLUGIN(...) "
                         "and build the library with lida_add_plugin())\n");
}

TEST_CASE("an error in a --set names the override by its place and text, a file's error its position", "[config][overrides][inputs]") {
  const auto refused = [](const std::string& sets, const std::string& errors) {
    INFO(sets);
    const auto r = run_lida("validate config/agents/plugin_demo.yaml " + sets);
    CHECK(r.exit_code == 2);
    CHECK(r.err == "lida: configuration error" + std::string(errors.find('\n') + 1 < errors.size() ? "s" : "") + ":\n" + errors);
  };
  // The index counts the --set options as typed (--seed is not one); the value of a later
  // override of the same key is the one checked and blamed.
  refused("--set seed=3 --set modules.pilot.params.gain=-5",
          "  --set[1] modules.pilot.params.gain=-5: modules[1].params.gain: expected a number in [0, 100], got -5\n");
  const auto run = run_lida("run config/agents/plugin_demo.yaml --seed 4 --set seed=3 --set modules.pilot.params.gain=-5");
  CHECK(run.exit_code == 2);
  CHECK(run.err ==
        "lida: configuration error:\n  --set[1] modules.pilot.params.gain=-5: modules[1].params.gain: expected a number in "
        "[0, 100], got -5\n");
  refused("--set seed=1 --set seed=x", "  --set[1] seed=x: seed: expected an integer, got \"x\"\n");
  // A structured value is the override's too, not a position inside its text.
  refused("--set 'modules.pilot.params={gain: -5}'",
          "  --set[0] modules.pilot.params={gain: -5}: modules[1].params.gain: expected a number in [0, 100], got -5\n");
  // A key path the file does not have is the override's unknown key.
  refused("--set nosuch.key=1",
          "  --set[0] nosuch.key=1: nosuch: unknown key 'nosuch'; expected one of: name description seed ticks logging "
          "plugins world modules tasks\n");
  refused("--set sed=4", "  --set[0] sed=4: sed: unknown key 'sed' (did you mean 'seed'?)\n");
  refused("--set modules.pilot.params.gian=1",
          "  --set[0] modules.pilot.params.gian=1: modules[1].params.gian: unknown key 'gian' (did you mean 'gain'?)\n");
  refused("--set foo", "  --set[0] foo: expected key.path=value (e.g. modules.pam.params.threshold=0.5)\n");

  const std::string file = temp_dir() + "/overridden.yaml";
  write_file(file, lida::test::read_file(lida::test::source_path("config/agents/plugin_demo.yaml")));
  write_file(file, "seed: -1\n" + lida::test::read_file(file).substr(lida::test::read_file(file).find("seed: 42\n") + 9));
  const auto r = run_lida("validate '" + file + "' --set modules.pilot.params.gain=-5");
  CHECK(r.exit_code == 2);
  CHECK(r.err.find(file + ":1:7: seed: expected an integer in [0, 9223372036854775807], got -1\n") != std::string::npos);
  CHECK(r.err.find("  --set[0] modules.pilot.params.gain=-5: modules[1].params.gain: expected a number in [0, 100], got -5\n") !=
        std::string::npos);
}
