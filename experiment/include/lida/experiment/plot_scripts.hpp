#pragma once

// The Python plot scripts that draw an output directory's figures (tools/plots): where they are
// looked for and how one is run. A missing interpreter or matplotlib is a warning, not a failure:
// the data files are complete without the figures.

#include <string>
#include <vector>

namespace lida {

// Where plot scripts are looked for: the request's plot_dirs, $LIDA_PLOTS_DIR, then the bundled
// scripts: the source tree's tools/plots in a build tree, <prefix>/share/lida/plots for an
// installed lida (lida::bundled_path).
std::vector<std::string> plot_script_dirs(const std::vector<std::string>& extra);

// The interpreter for plot scripts: `requested` if given, else $LIDA_PYTHON, else /usr/bin/python3.
std::string plot_python(const std::string& requested);

// One run of a plot script.
struct PlotScript {
  std::string name;               // the script's file name, looked for in plot_script_dirs(dirs)
  std::vector<std::string> args;  // after the output directory
  std::string not_drawn;          // what a warning says was not drawn, e.g. "no plots were drawn"
  std::string complete;           // what a failure says is complete, e.g. "the data files in DIR are complete"
};

// The exit code the scripts of tools/plots use when matplotlib cannot be imported.
constexpr int kPlotMissingMatplotlib = 3;

// Runs `python SCRIPT DIR ARGS...`. Returns "" when it drew, or a warning (script not found, no
// interpreter, matplotlib missing, could not start); throws RuntimeError when the script failed.
std::string run_plot_script(const PlotScript& script, const std::string& dir, const std::string& python,
                            const std::vector<std::string>& dirs);

}  // namespace lida
