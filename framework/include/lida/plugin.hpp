#pragma once

#include <memory>
#include <string>
#include <vector>

#include "lida/registry.hpp"
#include "lida/version.hpp"

namespace lida {

// What a plugin library exports under the symbol `lida_plugin_entry`.
struct PluginInfo {
  int api_version;
  const char* name;
  const char* lida_version;
  void (*register_types)(Registry&);
};

// A loaded shared library. Objects created from its types hold a shared_ptr to it, so the
// library stays mapped until the last of them is gone.
class PluginLibrary {
 public:
  PluginLibrary(std::string path, void* handle, const PluginInfo* info);
  ~PluginLibrary();
  PluginLibrary(const PluginLibrary&) = delete;
  PluginLibrary& operator=(const PluginLibrary&) = delete;
  const std::string& path() const { return path_; }
  const PluginInfo& info() const { return *info_; }

 private:
  std::string path_;
  void* handle_;
  const PluginInfo* info_;
};

// Resolves a plugin reference: a path (absolute, or relative to `base_dir`), or a bare name
// looked up as lib<name>.so / <name>.so in base_dir, then in the LIDA_PLUGIN_PATH
// directories, then in the directory of built plugins. Throws PluginError listing what was
// tried.
std::string resolve_plugin(const std::string& ref, const std::string& base_dir);

// Loads a plugin into `registry` (once per path). Throws PluginError for: file not found,
// not a shared library, no entry point, API version mismatch, duplicate type name.
std::shared_ptr<PluginLibrary> load_plugin(Registry& registry, const std::string& path);

// Loads every *.so in the LIDA_PLUGIN_PATH directories. A library that cannot be loaded (not
// a library, no entry point, another API version, a type already registered) is skipped:
// returned is one line for each, naming the file and why.
std::vector<std::string> load_plugin_path(Registry& registry);

// Directories listed in LIDA_PLUGIN_PATH (colon-separated) and the built plugins' directory,
// lida/plugins beside the framework library (framework_library_dir()).
std::vector<std::string> plugin_search_dirs();

}  // namespace lida

#if defined(__GNUC__)
#define LIDA_EXPORT __attribute__((visibility("default")))
#else
#define LIDA_EXPORT
#endif

// Defines a library's registration function. The same source builds into the lida binary
// (static library: `lida_register_<id>` is called by register_builtins) or into a plugin
// (shared library built with LIDA_PLUGIN_SHARED: `lida_plugin_entry` is exported too).
//
//   LIDA_PLUGIN(my_modules, registry) {
//     registry.add_module(MyModule::manifest(), [] { return std::make_unique<MyModule>(); });
//   }
#define LIDA_PLUGIN_REGISTER_FN(id) lida_register_##id
#if defined(LIDA_PLUGIN_SHARED)
#define LIDA_PLUGIN_ENTRY_(id)                                                                 \
  extern "C" LIDA_EXPORT const ::lida::PluginInfo* lida_plugin_entry() {                       \
    static const ::lida::PluginInfo info{LIDA_PLUGIN_API_VERSION, #id, LIDA_VERSION_STRING,    \
                                         &LIDA_PLUGIN_REGISTER_FN(id)};                        \
    return &info;                                                                              \
  }
#else
#define LIDA_PLUGIN_ENTRY_(id)
#endif
#define LIDA_PLUGIN(id, registry_var)                                         \
  extern "C" LIDA_EXPORT void LIDA_PLUGIN_REGISTER_FN(id)(::lida::Registry&); \
  LIDA_PLUGIN_ENTRY_(id)                                                      \
  extern "C" LIDA_EXPORT void LIDA_PLUGIN_REGISTER_FN(id)(::lida::Registry & registry_var)
