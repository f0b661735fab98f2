// Agent files and overrides the loader must refuse, each with its exact message and exit code.

#include <catch2/catch.hpp>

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
  return run_lida("validate '" + path + "'");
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

TEST_CASE("an agent with neither modules nor a world is an error unless it says `modules: {}`", "[config][inputs]") {
  const std::string dir = temp_dir();
  const auto bare = validate_text("bare.yaml", "# a test agent\nname: bare\nseed: 3\n");
  CHECK(bare.exit_code == 2);
  CHECK(bare.err == "lida: configuration error:\n  " + dir +
                        "/bare.yaml:2:1: the agent has no modules and no world (write `modules: {}` for an agent of none)\n");

  const auto none = validate_text("none.yaml", "name: none\nmodules: {}\n");
  CHECK(none.exit_code == 0);
  CHECK(none.out == dir + "/none.yaml: valid (0 modules, 0 tasks)\n");
  const auto empty_list = validate_text("empty_list.yaml", "name: none\nmodules: []\n");
  CHECK(empty_list.exit_code == 0);

  // A map that is not empty is still not a list of modules.
  const auto map = validate_text("map.yaml", "name: m\nmodules: {a: 1}\n");
  CHECK(map.exit_code == 2);
  CHECK(map.err == "lida: configuration error:\n  " + dir + "/map.yaml:2:10: modules: expected a list of modules, got a map\n");
}
