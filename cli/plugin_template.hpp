#pragma once

#include <string_view>
#include <vector>

namespace lida::cli {

// A file of the project `lida new-plugin NAME` writes: its path in the project and its text,
// both with @NAME@ where the plugin's name goes. The texts are cli/plugin_template/*.in,
// compiled in by cli/CMakeLists.txt (tests/framework builds the same files as a plugin).
struct TemplateFile {
  std::string_view path;
  std::string_view text;
};
const std::vector<TemplateFile>& plugin_template();

}  // namespace lida::cli
