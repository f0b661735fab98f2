#include "lida/bundled_files.hpp"

#include <dlfcn.h>

#include <filesystem>
#include <system_error>

namespace fs = std::filesystem;

namespace lida {
namespace {

// An object of the framework library, so that dladdr names the library's file.
const char kAnchor = 0;

bool is_dir(const fs::path& p) {
  std::error_code ec;
  return fs::is_directory(p, ec);
}

// Whether the framework library is the one in the build tree's library directory (CMake
// defines LIDA_BUILD_LIBRARY_DIR, its links resolved): a copy installed elsewhere never counts
// as the build tree. Compared as strings, so an installed lida does not touch the build tree.
bool in_build_tree(const std::string& lib_dir) {
  return !lib_dir.empty() && fs::path(lib_dir).lexically_normal() == fs::path(LIDA_BUILD_LIBRARY_DIR).lexically_normal();
}

}  // namespace

std::string framework_library_dir() {
  Dl_info info{};
  if (dladdr(&kAnchor, &info) == 0 || info.dli_fname == nullptr || *info.dli_fname == '\0') return {};
  std::error_code ec;
  const fs::path lib = fs::weakly_canonical(fs::path(info.dli_fname), ec);
  return ec ? std::string() : lib.parent_path().string();
}

std::string installed_data_dir() {
  const std::string lib_dir = framework_library_dir();
  if (lib_dir.empty() || in_build_tree(lib_dir)) return {};
  // LIDA_DATA_DIR_FROM_LIBDIR: the installed data directory relative to the installed library
  // directory (../share/lida for lib and share/lida), whatever prefix the files were put under.
  const fs::path data = (fs::path(lib_dir) / LIDA_DATA_DIR_FROM_LIBDIR).lexically_normal();
  return is_dir(data) ? data.string() : std::string();
}

std::string build_source_dir() {
  if (!in_build_tree(framework_library_dir())) return {};
  return is_dir(LIDA_BUILD_SOURCE_DIR) ? std::string(LIDA_BUILD_SOURCE_DIR) : std::string();
}

std::string bundled_path(const std::string& installed, const std::string& source) {
  const std::string lib_dir = framework_library_dir();
  if (lib_dir.empty()) return {};
  if (in_build_tree(lib_dir)) return (fs::path(LIDA_BUILD_SOURCE_DIR) / source).lexically_normal().string();
  return (fs::path(lib_dir) / LIDA_DATA_DIR_FROM_LIBDIR / installed).lexically_normal().string();
}

}  // namespace lida
