#include "lida/experiment/plot_scripts.hpp"

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <system_error>

#include "lida/error.hpp"
#include "lida/experiment/process.hpp"

namespace lida {
namespace fs = std::filesystem;

std::vector<std::string> plot_script_dirs(const std::vector<std::string>& extra) {
  std::vector<std::string> dirs = extra;
  if (const char* env = std::getenv("LIDA_PLOTS_DIR"); env != nullptr && *env != '\0') dirs.emplace_back(env);
  // The source tree's tools/plots, known when the library is built (CMake defines it).
  dirs.push_back((fs::path(LIDA_SOURCE_DIR) / "tools" / "plots").lexically_normal().string());
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) dirs.push_back((exe.parent_path() / ".." / "share" / "lida" / "plots").lexically_normal().string());
  return dirs;
}

std::string plot_python(const std::string& requested) {
  if (!requested.empty()) return requested;
  const char* env = std::getenv("LIDA_PYTHON");
  return env != nullptr && *env != '\0' ? env : "/usr/bin/python3";
}

std::string run_plot_script(const PlotScript& script, const std::string& dir, const std::string& python,
                            const std::vector<std::string>& plot_dirs) {
  fs::path found;
  const auto dirs = plot_script_dirs(plot_dirs);
  for (const auto& d : dirs) {
    std::error_code ec;
    if (fs::is_regular_file(fs::path(d) / script.name, ec)) {
      found = fs::path(d) / script.name;
      break;
    }
  }
  if (found.empty()) {
    std::string where;
    for (const auto& d : dirs) where += (where.empty() ? "" : ", ") + d;
    return "plot script '" + script.name + "' not found (looked in " + where + "); the data are in " + dir;
  }
  if (::access(python.c_str(), X_OK) != 0)
    return "no Python interpreter at " + python + ", so " + script.not_drawn +
           " (install python3-matplotlib); the data are in " + dir;
  std::vector<std::string> argv{python, found.string(), dir};
  argv.insert(argv.end(), script.args.begin(), script.args.end());
  const ProcessResult r = run_process(argv);
  if (!r.started) return "could not start " + python + ", so " + script.not_drawn + "; the data are in " + dir;
  if (r.exit_code == 0) return {};
  if (r.exit_code == kPlotMissingMatplotlib)
    return python + " cannot import matplotlib, so " + script.not_drawn + " (install python3-matplotlib); the data are in " +
           dir;
  throw RuntimeError("plot script " + found.string() + " failed with exit code " + std::to_string(r.exit_code) + " (" +
                     script.complete + ")");
}

}  // namespace lida
