#include "lida/experiment/plot_scripts.hpp"

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <system_error>

#include "lida/bundled_files.hpp"
#include "lida/error.hpp"
#include "lida/experiment/process.hpp"

namespace lida {
namespace fs = std::filesystem;

std::vector<std::string> plot_script_dirs(const std::vector<std::string>& extra) {
  std::vector<std::string> dirs = extra;
  if (const char* env = std::getenv("LIDA_PLOTS_DIR"); env != nullptr && *env != '\0') dirs.emplace_back(env);
  // The bundled scripts: the source tree's tools/plots in a build tree, share/lida/plots installed.
  if (const std::string bundled = bundled_path("plots", "tools/plots"); !bundled.empty()) dirs.push_back(bundled);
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
