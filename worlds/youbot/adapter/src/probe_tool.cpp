#include "lida/youbot/probe_tool.hpp"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <limits>
#include <memory>
#include <ostream>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

#include <lida/world_tool.hpp>

#include "lida/youbot/probe.hpp"
#include "lida/youbot/world_adapter.hpp"

extern char** environ;

namespace lida::youbot {
namespace {

namespace fs = std::filesystem;

struct ChildResult {
  bool started = false;
  int exit_code = -1;
  std::string output;  // stdout and stderr together
  std::string error;   // why it could not be started
};

// Runs `argv` without a shell, collecting what it prints.
ChildResult run_child(const std::vector<std::string>& argv) {
  ChildResult r;
  int fds[2];
  if (pipe(fds) != 0) {
    r.error = std::strerror(errno);
    return r;
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addclose(&actions, fds[0]);
  posix_spawn_file_actions_adddup2(&actions, fds[1], STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&actions, fds[1], STDERR_FILENO);
  posix_spawn_file_actions_addclose(&actions, fds[1]);
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  close(fds[1]);
  if (rc != 0) {
    close(fds[0]);
    r.error = std::strerror(rc);
    return r;
  }
  r.started = true;
  char buf[4096];
  for (;;) {
    const ssize_t n = read(fds[0], buf, sizeof buf);
    if (n > 0) {
      r.output.append(buf, static_cast<std::size_t>(n));
    } else if (n < 0 && errno == EINTR) {
      continue;
    } else {
      break;
    }
  }
  close(fds[0]);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
  return r;
}

std::string trimmed(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  return s;
}

// Draws a PNG from DIR/probe.json with one of the youBot plot scripts (plot_pose.py,
// plot_lift_response.py); explains on `err` when it cannot. The scripts run through
// run_child above, the spawner this command has had since it lived in cli/.
void plot_probe(const std::string& script_name, const std::vector<std::string>& script_args, const std::string& png,
                std::ostream& out, std::ostream& err) {
  const std::string name = fs::path(png).filename().string();
  const char* env = std::getenv("LIDA_PYTHON");
  const std::string python = env != nullptr && *env != '\0' ? env : "/usr/bin/python3";
  const std::string script = find_youbot_data_file(script_name);
  if (script.empty()) {
    err << "lida world probe: " << name << " not written: " << script_name << " not found (looked in worlds/youbot/scripts and "
           "share/lida/youbot)\n";
    return;
  }
  if (access(python.c_str(), X_OK) != 0) {
    err << "lida world probe: " << name << " not written: " << python
        << " not found; install Python 3 with matplotlib (Debian: python3-matplotlib) and run " << script;
    for (const std::string& a : script_args) err << " " << a;
    err << "\n";
    return;
  }
  const ChildResult check = run_child({python, "-c", "import matplotlib"});
  if (!check.started || check.exit_code != 0) {
    err << "lida world probe: " << name << " not written: " << python
        << " cannot import matplotlib (Debian: apt-get install python3-matplotlib)"
        << (check.started ? "" : ": " + check.error) << "\n";
    return;
  }
  std::vector<std::string> argv = {python, script};
  argv.insert(argv.end(), script_args.begin(), script_args.end());
  const ChildResult r = run_child(argv);
  if (!r.started || r.exit_code != 0) {
    err << "lida world probe: " << name << " not written: " << script << " failed"
        << (r.started ? " with exit code " + std::to_string(r.exit_code) : ": " + r.error) << "\n"
        << trimmed(r.output) << "\n";
    return;
  }
  out << "wrote " << png << "\n";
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
        throw ConfigError(r.file + ": " + e.what());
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

    out << "probe of " << r.file << " (" << config.urdf_path << "), dt " << config.physics.dt << " s x "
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
    plot_probe("plot_pose.py", {json.string(), pose_png}, pose_png, out, r.err);
    plot_probe("plot_lift_response.py", {response_png, json.string()}, response_png, out, r.err);
    return 0;
  }
};

}  // namespace

void add_probe_tool(Registry& registry) {
  registry.add_extension<WorldTool>(ProbeTool::manifest(),
                                    [](const ExtensionArgs&) { return std::make_unique<ProbeTool>(); });
}

}  // namespace lida::youbot
