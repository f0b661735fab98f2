#include "plugin_path.hpp"

#include <iostream>
#include <mutex>
#include <set>
#include <string>

#include <lida/experiment/distributed.hpp>
#include <lida/plugin.hpp>

namespace lida::cli {

void load_path_plugins(Registry& registry) {
  static std::mutex mutex;
  static std::set<std::string> told;
  for (const std::string& why : load_plugin_path(registry)) {
    const std::lock_guard<std::mutex> lock(mutex);
    if (told.insert(why).second && launcher_rank() <= 0) std::cerr << "lida: warning: skipped " << why << "\n";
  }
}

}  // namespace lida::cli
