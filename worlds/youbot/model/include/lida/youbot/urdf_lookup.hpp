#pragma once

// Finding the robot's URDF: the bundled youbot_arm.urdf, or a file an agent or world file names.
// The model has no framework, so the caller says where the bundled files are (lida's
// lida::bundled_path(kInstalledDataFolder, kSourceUrdfFolder): the source tree's
// worlds/youbot/urdf in a build tree, <prefix>/share/lida/youbot for an installed lida).

#include <string>
#include <vector>

namespace lida::youbot {

// The bundled arm's file name.
inline constexpr const char* kBundledUrdfName = "youbot_arm.urdf";
// The folder of the bundled youBot files under an installed lida's share/lida, and where they
// are in the source tree.
inline constexpr const char* kInstalledDataFolder = "youbot";
inline constexpr const char* kSourceUrdfFolder = "worlds/youbot/urdf";
inline constexpr const char* kSourceScriptsFolder = "worlds/youbot/scripts";

// Resolves a URDF reference: empty names the bundled youbot_arm.urdf in `bundled_dirs`; an
// absolute path is used as it is; a relative one is looked up against `base_dir` (the directory
// of the file that set it; none when empty), the current directory, then `bundled_dirs`. Returns
// the first regular file found, or "" with every candidate tried listed in `tried` (each once).
std::string find_urdf(const std::string& ref, const std::string& base_dir, const std::vector<std::string>& bundled_dirs,
                      std::vector<std::string>& tried);

}  // namespace lida::youbot
