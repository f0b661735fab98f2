// Files the configuration loaders must refuse, each with what it is and where.

#include <catch2/catch.hpp>

#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>

#include <lida/config.hpp>
#include <lida/plugin.hpp>
#include <lida/registry.hpp>

#include "support.hpp"

using lida::ConfigError;
using lida::test::temp_dir;

namespace {

// The formatted diagnostics of loading `path`, or "" when it loads.
std::string load_errors(const std::string& path) {
  try {
    lida::load_yaml_file(path);
  } catch (const ConfigError& e) {
    std::string s;
    for (const auto& d : e.diagnostics()) s += d.format() + "\n";
    return s;
  }
  return "";
}

}  // namespace

TEST_CASE("a configuration path that is not a regular file is refused as what it is", "[config][inputs]") {
  const std::string dir = temp_dir() + "/inputs-dir";
  std::filesystem::create_directories(dir);
  CHECK(load_errors(dir) == dir + ": is a directory, not a file\n");
  CHECK(load_errors("/dev/zero") == "/dev/zero: not a regular file (a character device)\n");

  const std::string fifo = temp_dir() + "/inputs-fifo";
  ::unlink(fifo.c_str());
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  CHECK(load_errors(fifo) == fifo + ": not a regular file (a FIFO)\n");  // returns at once, no writer needed
}

TEST_CASE("a configuration file over 64 MiB is refused with its size", "[config][inputs]") {
  const std::string big = temp_dir() + "/big.yaml";
  lida::test::write_file(big, "name: big\n");
  std::filesystem::resize_file(big, std::uintmax_t{70} << 20);  // sparse: no 70 MiB written
  CHECK(load_errors(big) == big + ": 70.0 MiB, more than the 64 MiB a configuration file may have\n");
}

TEST_CASE("a symlink to a regular configuration file is read through", "[config][inputs]") {
  const std::string target = temp_dir() + "/inputs-target.yaml";
  const std::string link = temp_dir() + "/inputs-link.yaml";
  lida::test::write_file(target, "name: linked\n");
  std::filesystem::remove(link);
  std::filesystem::create_symlink(target, link);
  CHECK(load_errors(link).empty());
  CHECK(lida::load_yaml_file(link)["name"].Scalar() == "linked");
}

namespace {

std::string text_errors(const std::string& text) {
  try {
    lida::load_yaml_text(text, "agent.yaml");
  } catch (const ConfigError& e) {
    std::string s;
    for (const auto& d : e.diagnostics()) s += d.format() + "\n";
    return s;
  }
  return "";
}

}  // namespace

TEST_CASE("a duplicate key is an error at the second, naming the first", "[config][inputs]") {
  CHECK(text_errors("seed: 7\nname: a\nseed: 8\n") == "agent.yaml:3:1: seed: duplicate key (first at agent.yaml:1:1)\n");
  CHECK(text_errors("modules:\n  - name: m\n    params:\n      gain: 1\n      gain: 2\n") ==
        "agent.yaml:5:7: modules[0].params.gain: duplicate key (first at agent.yaml:4:7)\n");
  CHECK(text_errors("world: {type: a, type: b}\n") == "agent.yaml:1:18: world.type: duplicate key (first at agent.yaml:1:9)\n");
  CHECK(text_errors("\"seed\": 1\nseed: 2\n") == "agent.yaml:2:1: seed: duplicate key (first at agent.yaml:1:1)\n");
  CHECK(text_errors("a: {x: 1}\nb: {x: 1}\nc: [{x: 1}, {x: 2}]\n").empty());
}

TEST_CASE("a second YAML document is an error", "[config][inputs]") {
  CHECK(text_errors("name: a\n---\nname: b\n") ==
        "agent.yaml:2:1: a second YAML document: a configuration file holds one (remove the '---' line or split the "
        "file)\n");
  CHECK(text_errors("---\nname: a\n...\n").empty());
}

TEST_CASE("a custom YAML tag is an error, YAML's own tags are not", "[config][inputs]") {
  CHECK(text_errors("seed: !foo 7\n") ==
        "agent.yaml:1:7: seed: unsupported YAML tag '!foo' (a configuration file uses plain values)\n");
  CHECK(text_errors("world: !thing\n  type: a\n") ==
        "agent.yaml:1:8: world: unsupported YAML tag '!thing' (a configuration file uses plain values)\n");
  CHECK(text_errors("name: !!str 7\ntags: !!seq [a]\n").empty());
}

TEST_CASE("invalid UTF-8 is an error at its line, column and byte offset", "[config][inputs]") {
  CHECK(text_errors("name: a\ndescription: caf\xc3\xa9 \xff\n") ==
        "agent.yaml:2:19: invalid UTF-8 (byte 0xFF at offset 27)\n");
  CHECK(text_errors("name: \xc0\xaf\n") == "agent.yaml:1:7: invalid UTF-8 (byte 0xC0 at offset 6)\n");  // overlong '/'
  CHECK(text_errors("name: \xed\xa0\x80\n") == "agent.yaml:1:7: invalid UTF-8 (byte 0xED at offset 6)\n");  // surrogate
  CHECK(text_errors("\xef\xbb\xbfname: caf\xc3\xa9 \xe2\x82\xac \xf0\x9f\x98\x80\n").empty());
}

TEST_CASE("a plugin path that is a directory or a device is reported as what it is", "[plugins][inputs]") {
  const std::string dir = temp_dir() + "/plugin-dir.so";
  std::filesystem::create_directories(dir);
  CHECK_THROWS_WITH(lida::resolve_plugin(dir, "/tmp"),
                    "plugin '" + dir + "': " + dir + ": is a directory, not a plugin library");
  CHECK_THROWS_WITH(lida::resolve_plugin("/dev/zero", "/tmp"),
                    "plugin '/dev/zero': /dev/zero: is a character device, not a plugin library");
  CHECK_THROWS_WITH(lida::resolve_plugin("plugin-dir", temp_dir()),
                    Catch::Matchers::Contains("\n    " + dir + " (a directory, not a plugin library)"));
  lida::Registry reg;
  CHECK_THROWS_WITH(lida::load_plugin(reg, dir), "plugin '" + dir + "': is a directory, not a plugin library");
  CHECK_THROWS_WITH(lida::load_plugin(reg, "/dev/zero"), "plugin '/dev/zero': is a character device, not a plugin library");
}
