#pragma once

#include <map>
#include <string>
#include <vector>

#include <lida/experiment/experiment_file.hpp>
#include <lida/experiment/output_dir.hpp>
#include <lida/experiment/plot_scripts.hpp>
#include <lida/experiment/runner.hpp>
#include <lida/format.hpp>
#include <lida/registry.hpp>

namespace lida::test {

std::string read_file(const std::string& path);
void write_file(const std::string& path, const std::string& text);
bool exists(const std::string& path);
// A fresh directory under the test run's temporary directory.
std::string fresh_dir(const std::string& name);
// The names of the files in `dir`, sorted.
std::vector<std::string> files_in(const std::string& dir);

// The agent file of the tests: the hand1d world and the fixture's wrong-mass estimator
// (module `sms`) and trial counter (module `memory`). `extra` is appended to the sms params.
std::string agent_yaml(const std::string& sms_params = "");
// Writes DIR/agent.yaml and DIR/experiment.yaml (protocol wolpert1995 with `params`, plots
// off unless `plots`); returns the experiment file's path.
std::string write_experiment(const std::string& dir, const std::string& params, const std::string& sms_params = "",
                             bool plots = false);

// A registry with the built-in types (the fixture plugin is loaded by the agent file).
Registry experiment_registry();

struct Run {
  int code = -1;
  std::string out;
  std::string err;
};
// experiment_main in this process with lines progress.
Run run_in_process(ExperimentRequest req, Registry& registry);
Run run_in_process(ExperimentRequest req);

// The experiment command as a child process; `env` is prepended (e.g. "LIDA_PYTHON=/x").
Run run_cli(const std::string& args, const std::string& env = "");

// Splits CSV text into rows of fields (no quoting in the tests' files).
std::vector<std::vector<std::string>> parse_csv(const std::string& text);

}  // namespace lida::test
