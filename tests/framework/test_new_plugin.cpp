#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "support.hpp"

using Catch::Matchers::Contains;
using lida::test::read_file;
using lida::test::run_lida;
using lida::test::temp_dir;
using lida::test::write_file;

namespace fs = std::filesystem;

namespace {

std::vector<std::string> names_in(const std::string& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

}  // namespace

TEST_CASE("lida new-plugin writes a project whose agent file validates and runs with the plugin built from it",
          "[cli][new-plugin]") {
  const std::string dir = temp_dir() + "/new-plugin";
  const std::string project = dir + "/newplugin_sample";
  const auto r = run_lida("new-plugin newplugin_sample --dir " + dir);
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  CHECK_THAT(r.out, Contains("wrote the plugin newplugin_sample to " + project + ":\n  " + project + "/CMakeLists.txt\n  " +
                             project + "/newplugin_sample.cpp\n  " + project + "/newplugin_sample.yaml\n  " + project +
                             "/README.md\nbuild and run it (" + project + "/README.md):\n  cd " + project +
                             "\n  cmake -S . -B build -DCMAKE_PREFIX_PATH="));
  const std::vector<std::string> files = {"CMakeLists.txt", "README.md", "newplugin_sample.cpp", "newplugin_sample.yaml"};
  CHECK(names_in(project) == files);
  // The bytes the build configured from the same templates and compiled as a plugin
  // (tests/framework/CMakeLists.txt); CI builds a written project against the installed lida.
  for (const auto& f : files) {
    INFO(f);
    CHECK(read_file(project + "/" + f) == read_file(std::string(LIDA_NEW_PLUGIN_DIR) + "/" + f));
  }
  CHECK_THAT(read_file(project + "/CMakeLists.txt"), Contains("find_package(lida REQUIRED)"));

  const std::string lib = " --set plugins[0]=" LIDA_NEW_PLUGIN_LIB;
  const auto v = run_lida("validate " + project + "/newplugin_sample.yaml" + lib);
  INFO(v.err);
  CHECK(v.exit_code == 0);
  CHECK(v.out == project + "/newplugin_sample.yaml: valid agent (1 module, 1 task)\n");
  const auto run = run_lida("run " + project + "/newplugin_sample.yaml --ticks 30" + lib);
  CHECK(run.exit_code == 0);
  CHECK_THAT(run.err, Contains("[info] [lida.counter] [tick 30 cycle 0] run 3: count 3\n"));
  CHECK(run.out == "ran 30 ticks, 0 cognitive cycles\n");
  const auto list = run_lida("list --kind module --plugin " LIDA_NEW_PLUGIN_LIB);
  CHECK_THAT(list.out, Contains("  newplugin_sample.counter  [plugin"));
  // Without the library the agent file says what it needs.
  const auto missing = run_lida("validate " + project + "/newplugin_sample.yaml");
  CHECK(missing.exit_code == 2);
  CHECK_THAT(missing.err, Contains("plugin 'build/libnewplugin_sample.so'"));
}

TEST_CASE("lida new-plugin refuses a name that cannot name a plugin and a folder that is not empty", "[cli][new-plugin]") {
  const std::string dir = temp_dir() + "/new-plugin-refused";
  fs::create_directories(dir);
  const auto refused = [&](const std::string& name, const std::string& why) {
    INFO(name);
    const auto r = run_lida("new-plugin '" + name + "' --dir " + dir);
    CHECK(r.exit_code == 2);
    CHECK(r.out.empty());
    CHECK(r.err == "lida: new-plugin: '" + name + "' cannot name a plugin: " + why + "\n");
  };
  const std::string identifier =
      "it names the library, its C++ namespace and its types, so it starts with a letter and has only letters, digits "
      "and '_'";
  refused("9lives", identifier);
  refused("my-plugin", identifier);
  refused("_hidden", identifier);
  refused("", identifier);
  refused("a__b", "C++ reserves names with '__'");
  refused("class", "it is a C++ keyword, and the name is the plugin's C++ namespace");
  refused("test", "CMake reserves it as a target name, and the name is the plugin's target");
  refused("lida", "it is the namespace of lida");
  refused(std::string(65, 'x'), "it has more than 64 characters");
  CHECK(names_in(dir).empty());

  fs::create_directories(dir + "/taken");
  write_file(dir + "/taken/notes.txt", "mine\n");
  const auto taken = run_lida("new-plugin taken --dir " + dir);
  CHECK(taken.exit_code == 2);
  CHECK(taken.err == "lida: new-plugin: " + dir + "/taken exists and is not empty; choose another name or --dir (nothing was written)\n");
  CHECK(names_in(dir + "/taken") == std::vector<std::string>{"notes.txt"});
  write_file(dir + "/afile", "");
  const auto file = run_lida("new-plugin afile --dir " + dir);
  CHECK(file.exit_code == 2);
  CHECK(file.err == "lida: new-plugin: " + dir + "/afile exists and is not a directory\n");
  // An empty folder is fine.
  fs::create_directories(dir + "/empty");
  CHECK(run_lida("new-plugin empty --dir " + dir).exit_code == 0);
  CHECK(names_in(dir + "/empty").size() == 4);
}
