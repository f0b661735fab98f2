#include "lida/youbot/urdf_lookup.hpp"

#include <algorithm>
#include <filesystem>
#include <system_error>

namespace lida::youbot {

namespace fs = std::filesystem;

std::string find_urdf(const std::string& ref, const std::string& base_dir, const std::vector<std::string>& bundled_dirs,
                      std::vector<std::string>& tried) {
  std::vector<fs::path> candidates;
  if (ref.empty()) {
    for (const std::string& dir : bundled_dirs) candidates.push_back(fs::path(dir) / kBundledUrdfName);
  } else if (fs::path(ref).is_absolute()) {
    candidates.emplace_back(ref);
  } else {
    if (!base_dir.empty()) candidates.push_back(fs::path(base_dir) / ref);
    candidates.emplace_back(ref);
    for (const std::string& dir : bundled_dirs) candidates.push_back(fs::path(dir) / ref);
  }
  for (const fs::path& c : candidates) {
    if (std::find(tried.begin(), tried.end(), c.string()) != tried.end()) continue;
    tried.push_back(c.string());
    std::error_code ec;
    if (fs::is_regular_file(c, ec)) return c.lexically_normal().string();
  }
  return {};
}

}  // namespace lida::youbot
