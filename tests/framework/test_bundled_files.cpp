// Where a build tree finds the files lida ships (lida/bundled_files.hpp): its own source tree,
// never an installed lida's share/lida. The installed case is tested on a real installation
// (tests/package: cmake --install into a temporary prefix, run from elsewhere, moved).

#include <filesystem>
#include <string>

#include <catch2/catch.hpp>

#include <lida/bundled_files.hpp>
#include <lida/plugin.hpp>

namespace fs = std::filesystem;

namespace {
bool same_dir(const std::string& a, const std::string& b) {
  std::error_code ec;
  return fs::equivalent(a, b, ec);
}
}  // namespace

TEST_CASE("a build tree finds the bundled files in its source tree and its plugins beside its library", "[bundled]") {
  const std::string lib = lida::framework_library_dir();
  REQUIRE_FALSE(lib.empty());
  CHECK(same_dir(lib, LIDA_LIBRARY_DIR));
  CHECK(fs::is_regular_file(fs::path(lib) / "liblida.so"));

  CHECK(lida::installed_data_dir().empty());
  CHECK(same_dir(lida::build_source_dir(), LIDA_SOURCE_DIR));
  CHECK(same_dir(lida::bundled_path("plots", "tools/plots"), std::string(LIDA_SOURCE_DIR) + "/tools/plots"));
  CHECK(same_dir(lida::bundled_path("config", "config"), std::string(LIDA_SOURCE_DIR) + "/config"));
  // The path is given whether or not it exists.
  CHECK(lida::bundled_path("x", "no/such/folder") == (fs::path(LIDA_SOURCE_DIR) / "no/such/folder").lexically_normal().string());

  const auto dirs = lida::plugin_search_dirs();
  REQUIRE_FALSE(dirs.empty());
  CHECK(same_dir(dirs.back(), LIDA_PLUGIN_DIR));
}
