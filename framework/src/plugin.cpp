#include "lida/plugin.hpp"

#include "lida/bundled_files.hpp"
#include "lida/files.hpp"

#include <dlfcn.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>

namespace fs = std::filesystem;

namespace lida {

PluginLibrary::PluginLibrary(std::string path, void* handle, const PluginInfo* info)
    : path_(std::move(path)), handle_(handle), info_(info) {}

PluginLibrary::~PluginLibrary() {
  if (handle_ != nullptr) dlclose(handle_);
}

namespace {

bool is_elf(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char magic[4] = {};
  in.read(magic, 4);
  return in.gcount() == 4 && magic[0] == 0x7f && magic[1] == 'E' && magic[2] == 'L' && magic[3] == 'F';
}

}  // namespace

std::vector<std::string> plugin_search_dirs() {
  std::vector<std::string> dirs;
  if (const char* env = std::getenv("LIDA_PLUGIN_PATH")) {
    std::string s = env;
    std::size_t start = 0;
    while (start <= s.size()) {
      std::size_t end = s.find(':', start);
      if (end == std::string::npos) end = s.size();
      if (end > start) dirs.push_back(s.substr(start, end - start));
      start = end + 1;
    }
  }
  // The built plugins beside the framework library: <build>/lib/lida/plugins in a build tree,
  // <prefix>/<libdir>/lida/plugins installed (for the lida command and the Python package alike).
  const std::string lib = framework_library_dir();
  if (!lib.empty()) dirs.push_back((fs::path(lib) / "lida" / "plugins").lexically_normal().string());
  return dirs;
}

std::string resolve_plugin(const std::string& ref, const std::string& base_dir) {
  std::vector<std::string> tried;
  auto exists = [&](const fs::path& p) {
    std::error_code ec;
    const fs::file_type type = fs::status(p, ec).type();
    if (type == fs::file_type::regular) return true;
    // Something that is there but cannot be a library is named as what it is.
    const bool absent = type == fs::file_type::not_found || type == fs::file_type::none;
    tried.push_back(p.lexically_normal().string() + (absent ? "" : " (" + describe_file_type(type) + ", not a plugin library)"));
    return false;
  };
  const bool looks_like_path = ref.find('/') != std::string::npos || fs::path(ref).extension() == ".so";
  if (looks_like_path) {
    fs::path p = fs::path(ref).is_absolute() ? fs::path(ref) : fs::path(base_dir) / ref;
    if (exists(p)) return fs::weakly_canonical(p).string();
    std::error_code ec;
    const fs::file_type type = fs::status(p, ec).type();
    if (type != fs::file_type::not_found && type != fs::file_type::none)
      throw PluginError("plugin '" + ref + "': " + p.lexically_normal().string() + ": is " + describe_file_type(type) +
                        ", not a plugin library");
  } else {
    std::vector<std::string> dirs{base_dir};
    for (const auto& d : plugin_search_dirs()) dirs.push_back(d);
    for (const auto& d : dirs)
      for (const auto& file : {"lib" + ref + ".so", ref + ".so"})
        if (exists(fs::path(d) / file)) return fs::weakly_canonical(fs::path(d) / file).string();
  }
  std::string msg = "plugin '" + ref + "' not found; tried:";
  for (const auto& t : tried) msg += "\n    " + t;
  throw PluginError(msg);
}

std::shared_ptr<PluginLibrary> load_plugin(Registry& registry, const std::string& given) {
  const std::string path = fs::path(given).lexically_normal().string();
  if (registry.has_library(path)) return nullptr;
  std::error_code ec;
  const fs::file_type type = fs::status(path, ec).type();
  if (type == fs::file_type::not_found || type == fs::file_type::none)
    throw PluginError("plugin '" + path + "': file not found");
  if (type != fs::file_type::regular)
    throw PluginError("plugin '" + path + "': is " + describe_file_type(type) + ", not a plugin library");
  if (!is_elf(path)) throw PluginError("plugin '" + path + "': not a shared library (no ELF header)");
  void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr) {
    const char* err = dlerror();
    throw PluginError("plugin '" + path + "': cannot be loaded as a shared library: " + (err ? err : "unknown error"));
  }
  using EntryFn = const PluginInfo* (*)();
  auto entry = reinterpret_cast<EntryFn>(dlsym(handle, "lida_plugin_entry"));
  if (entry == nullptr) {
    dlclose(handle);
    throw PluginError("plugin '" + path +
                      "': no entry point 'lida_plugin_entry' (define it with LIDA_PLUGIN(...) and build the "
                      "library with lida_add_plugin())");
  }
  const PluginInfo* info = entry();
  if (info == nullptr || info->api_version != kPluginApiVersion) {
    const int v = info ? info->api_version : -1;
    const std::string name = info && info->name ? info->name : "?";
    dlclose(handle);
    throw PluginError("plugin '" + path + "' (" + name + "): built for plugin API version " + std::to_string(v) +
                      ", this lida " + kVersion + " needs version " + std::to_string(kPluginApiVersion) +
                      "; rebuild the plugin against this lida");
  }
  auto lib = std::make_shared<PluginLibrary>(path, handle, info);
  Registry staged;
  staged.begin_origin("plugin " + path + " (" + info->name + ")", lib);
  info->register_types(staged);
  staged.end_origin();
  registry.absorb(staged);
  return lib;
}

std::vector<std::string> load_plugin_path(Registry& registry) {
  std::vector<std::string> skipped;
  const char* env = std::getenv("LIDA_PLUGIN_PATH");
  if (env == nullptr) return skipped;
  const auto dirs = plugin_search_dirs();
  const std::size_t n_env = dirs.size() - (framework_library_dir().empty() ? 0 : 1);
  for (std::size_t i = 0; i < n_env; ++i) {
    std::error_code ec;
    if (!fs::is_directory(dirs[i], ec)) continue;
    std::vector<std::string> files;
    for (const auto& e : fs::directory_iterator(dirs[i], ec))
      if (e.is_regular_file() && e.path().extension() == ".so") files.push_back(fs::weakly_canonical(e.path()).string());
    std::sort(files.begin(), files.end());
    // A library that cannot be loaded is skipped: a command that needs it names it in an
    // agent file's `plugins:` and fails there.
    for (const auto& f : files) {
      try {
        load_plugin(registry, f);
      } catch (const PluginError& e) {
        skipped.push_back(e.what());
      }
    }
  }
  return skipped;
}

}  // namespace lida
