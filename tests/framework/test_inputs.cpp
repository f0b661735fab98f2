// Files the configuration loaders must refuse, each with what it is and where.

#include <catch2/catch.hpp>

#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>

#include <lida/config.hpp>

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
