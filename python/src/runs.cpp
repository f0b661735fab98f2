// lida._lida.run_experiment and run_sweep: the runner of `lida experiment` and `lida sweep`
// with the GIL released, Ctrl-C setting the runner's stop flag (the trials under way finish,
// the completed ones are written, as the command keeps them) and then KeyboardInterrupt.

#include <unistd.h>

#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <pybind11/stl.h>

#include <lida/experiment/runner.hpp>
#include <lida/experiment/sweep.hpp>

#include "binding.hpp"

namespace lida::python {
namespace {

struct RunArgs {
  std::string path;
  std::string out;
  std::vector<std::string> sets;
  std::optional<std::uint64_t> seed;
  unsigned threads = 1;
  bool progress = false;
  bool plots = true;
  bool overwrite = false;
  bool resume = false;
};

template <class Request>
void fill(Request& req, const RunArgs& a, const Interruptible& in) {
  req.file = a.path;
  req.out_dir = a.out;
  req.seed = a.seed;
  req.sets = a.sets;
  req.threads = a.threads;
  req.plots = a.plots;
  req.overwrite = a.overwrite;
  req.resume = a.resume;
  // Like --progress auto when asked for: a bar on a terminal, lines otherwise.
  req.progress = !a.progress ? ProgressMode::kNone : ::isatty(STDERR_FILENO) ? ProgressMode::kBar : ProgressMode::kLines;
  req.stop = in.stop_flag();
}

RunArgs run_args(const std::string& path, const std::string& out, const std::vector<std::string>& sets,
                 std::optional<std::uint64_t> seed, unsigned threads, bool progress, bool plots, bool overwrite,
                 bool resume) {
  if (threads < 1 || threads > 1024) throw py::value_error("threads must be 1 … 1024, not " + std::to_string(threads));
  return RunArgs{path, out, sets, seed, threads, progress, plots, overwrite, resume};
}

py::dict experiment(const std::string& path, const std::string& out_dir, const std::vector<std::string>& sets,
                    std::optional<std::uint64_t> seed, unsigned threads, bool progress, bool plots, bool overwrite,
                    bool resume) {
  const RunArgs a = run_args(path, out_dir, sets, seed, threads, progress, plots, overwrite, resume);
  Registry registry = make_registry();
  Interruptible in;
  ExperimentRequest req;
  fill(req, a, in);
  ExperimentOutcome r;
  std::ostringstream out;
  in.run_watched([&] { r = run_experiment(req, registry, out, std::cerr); });
  py::dict d;
  d["name"] = r.name;
  d["trials_done"] = r.trials_done;
  d["trials_total"] = r.trials_total;
  d["interrupted"] = r.interrupted;
  d["summary"] = to_python(r.summary);
  d["files"] = r.files;
  d["seconds"] = r.seconds;
  d["plot_warning"] = r.plot_warning;
  d["already_complete"] = r.already_complete;
  d["output"] = out.str();
  return d;
}

py::dict sweep(const std::string& path, const std::string& out_dir, const std::vector<std::string>& sets,
               std::optional<std::uint64_t> seed, unsigned threads, bool progress, bool plots, bool overwrite,
               bool resume) {
  const RunArgs a = run_args(path, out_dir, sets, seed, threads, progress, plots, overwrite, resume);
  Registry registry = make_registry();
  Interruptible in;
  SweepRequest req;
  fill(req, a, in);
  SweepOutcome r;
  std::ostringstream out;
  in.run_watched([&] { r = run_sweep(req, registry, out, std::cerr); });
  py::dict d;
  d["name"] = r.name;
  d["points_total"] = r.points_total;
  d["points_done"] = r.points_done;
  d["interrupted"] = r.interrupted;
  d["columns"] = r.columns;
  py::list rows;
  for (const Json& row : r.rows) rows.append(to_python(row));
  d["rows"] = rows;
  d["files"] = r.files;
  d["plot_warning"] = r.plot_warning;
  d["output"] = out.str();
  return d;
}

}  // namespace

void bind_runs(py::module_& m) {
  const char* doc = "The compiled runner; use lida.run_experiment / lida.run_sweep.";
  for (auto [name, f] : {std::pair{"run_experiment", &experiment}, std::pair{"run_sweep", &sweep}})
    m.def(name, f, py::arg("path"), py::arg("out"), py::arg("sets"), py::arg("seed"), py::arg("threads"),
          py::arg("progress"), py::arg("plots"), py::arg("overwrite"), py::arg("resume"), doc);
}

}  // namespace lida::python
