#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include "lida/config.hpp"
#include "lida/params.hpp"

namespace lida {

// A figure a tool asks for: the command line runs `python SCRIPT ARGS...` once run() returned 0
// (the kernel and the worlds start no processes) and says whether `output` was written.
struct WorldToolPlot {
  std::string script;  // the path of an existing plot script
  std::vector<std::string> args;
  std::string output;  // the file the script writes
};

// What `lida world <command> FILE` hands a world tool: the file as given, its validated world
// section (overrides applied) and the command's options, validated against the tool's manifest.
struct WorldToolRun {
  const std::string& file;
  const WorldSpec& world;
  const Params& options;
  std::ostream& out;
  std::ostream& err;
  std::vector<WorldToolPlot>& plots;  // figures to draw after a successful run, in order
};

// A command a world type offers for its worlds on their own, without an agent:
//   lida world <command> FILE [--<option> VALUE]... [--set key.path=value]...
// registered as an extension of this interface named "<world type>.<command>" (e.g.
// "youbot.probe"). The manifest's doc is the command's help and its parameters are the
// command's options (a list parameter is a repeatable option, a bool one a flag).
class WorldTool {
 public:
  static constexpr const char* kExtensionInterface = "lida.world_tool";
  virtual ~WorldTool() = default;
  // Runs the command and returns its exit code; throws ConfigError for bad input (exit 2)
  // and RuntimeError for a failure (exit 1).
  virtual int run(const WorldToolRun& run) = 0;
  // The files the tool writes into the directory of its `out` option, if it has one, the
  // first one in every such directory: what `--overwrite` may remove.
  virtual std::vector<std::string> output_files() const { return {}; }
};

}  // namespace lida
