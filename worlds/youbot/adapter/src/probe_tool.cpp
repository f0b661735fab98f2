#include "lida/youbot/probe_tool.hpp"

#include <cmath>
#include <filesystem>
#include <limits>
#include <memory>
#include <ostream>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

#include <lida/bundled_files.hpp>
#include <lida/world_tool.hpp>

#include "lida/youbot/probe.hpp"
#include "lida/youbot/urdf_lookup.hpp"
#include "lida/youbot/world_adapter.hpp"

namespace lida::youbot {
namespace {

namespace fs = std::filesystem;

// Asks for a PNG from DIR/probe.json with one of the youBot plot scripts (plot_pose.py,
// plot_lift_response.py), which the command line draws; explains on `err` when the script is
// not installed.
void plot_probe(const std::string& script_name, const std::vector<std::string>& script_args, const std::string& png,
                std::vector<WorldToolPlot>& plots, std::ostream& err) {
  const std::string script = find_youbot_data_file(script_name);
  if (script.empty()) {
    std::string where;
    for (const std::string& dir : youbot_data_dirs()) where += (where.empty() ? "" : ", ") + dir;
    if (where.empty()) where = bundled_path(kInstalledDataFolder, kSourceScriptsFolder) + ", which is missing";
    err << "lida world probe: " << fs::path(png).filename().string() << " not written: " << script_name
        << " not found (looked in " << where << ")\n";
    return;
  }
  plots.push_back(WorldToolPlot{script, script_args, png});
}

// A path as the probe's first line shows it: relative when it lies under the current directory.
std::string shown_path(const std::string& path) {
  std::error_code ec;
  const fs::path cwd = fs::current_path(ec);
  if (ec || cwd.empty()) return path;
  const std::string prefix = (cwd / "").string();
  return path.rfind(prefix, 0) == 0 ? path.substr(prefix.size()) : path;
}

class ProbeTool final : public WorldTool {
 public:
  static Manifest manifest() {
    return ManifestBuilder("youbot.probe", TypeKind::Extension,
                           "Scripted reach, grasp and lift of each object mass in a youbot world file; prints a table, "
                           "writes DIR/probe.json, DIR/pose.png and DIR/lift_response.png with --out")
        .param_string("out", "", "write probe.json, pose.png and lift_response.png into this directory")
        .param_doubles("mass", std::vector<double>{}, -std::numeric_limits<double>::infinity(),
                       std::numeric_limits<double>::infinity(),
                       "object mass in kg (repeatable; default 0.1, 0.2, 0.3)", "kg");
  }

  std::vector<std::string> output_files() const override { return {"probe.json", "pose.png", "lift_response.png"}; }

  int run(const WorldToolRun& r) override {
    std::ostream& out = r.out;
    Diagnostics diag;
    const WorldConfig config = world_config_from_params(r.world.params, diag);
    diag.throw_if_any();

    const std::vector<double>& given = r.options.get_doubles("mass");
    const std::vector<double> masses = given.empty() ? std::vector<double>{0.1, 0.2, 0.3} : given;
    for (double m : masses) {
      if (!std::isfinite(m) || m <= 0.0 || m > 100.0) {
        std::ostringstream os;
        os << "--mass: expected a mass in (0, 100] kg, got " << m;
        throw ConfigError(os.str());
      }
    }

    // One fresh world per mass, so that a fault names the mass it happened with.
    ProbeReport report;
    for (std::size_t i = 0; i < masses.size(); ++i) {
      ProbeReport one;
      try {
        one = run_probe(config, {masses[i]});
      } catch (const SimulationFault& e) {
        std::ostringstream os;
        os << "probe of object.mass " << masses[i] << " kg: " << e.what();
        throw RuntimeError(os.str());
      } catch (const std::invalid_argument& e) {
        throw ConfigError({r.world.params.error("", e.what())});
      } catch (const std::exception& e) {
        std::ostringstream os;
        os << "probe of object.mass " << masses[i] << " kg: " << e.what();
        throw RuntimeError(os.str());
      }
      if (i == 0) {
        report = std::move(one);
      } else {
        report.results.insert(report.results.end(), one.results.begin(), one.results.end());
      }
    }

    out << "probe of " << r.file << " (" << shown_path(config.urdf_path) << "), dt " << config.physics.dt << " s x "
        << config.physics.substeps_per_tick << " per tick, " << config.physics.solver_iterations
        << " solver iterations\n";
    out << format_probe_table(report);

    const std::string& out_dir = r.options.get_string("out");
    if (out_dir.empty()) return 0;
    std::error_code ec;
    fs::create_directories(out_dir, ec);
    if (ec) throw RuntimeError("cannot create directory " + out_dir + ": " + ec.message());
    const fs::path json = fs::path(out_dir) / "probe.json";
    const fs::path part = fs::path(out_dir) / (".probe.json." + std::to_string(getpid()) + ".part");
    try {
      write_probe_json(report, part.string());
    } catch (const std::exception& e) {
      fs::remove(part, ec);
      throw RuntimeError("cannot write " + json.string() + ": " + e.what());
    }
    fs::rename(part, json, ec);
    if (ec) {
      fs::remove(part, ec);
      throw RuntimeError("cannot write " + json.string() + ": " + ec.message());
    }
    out << "wrote " << json.string() << "\n";
    const std::string pose_png = (fs::path(out_dir) / "pose.png").string();
    const std::string response_png = (fs::path(out_dir) / "lift_response.png").string();
    plot_probe("plot_pose.py", {json.string(), pose_png}, pose_png, r.plots, r.err);
    plot_probe("plot_lift_response.py", {response_png, json.string()}, response_png, r.plots, r.err);
    return 0;
  }
};

}  // namespace

void add_probe_tool(Registry& registry) {
  registry.add_extension<WorldTool>(ProbeTool::manifest(),
                                    [](const ExtensionArgs&) { return std::make_unique<ProbeTool>(); });
}

}  // namespace lida::youbot
