#pragma once

// What the files of the `lida._lida` extension share: JSON to Python, the exceptions, and a
// way to run long C++ work with the GIL released while Ctrl-C still stops it.

#include <atomic>
#include <cstdint>
#include <exception>
#include <functional>

#include <pybind11/pybind11.h>

#include <lida/events.hpp>
#include <lida/registry.hpp>

namespace lida::python {

namespace py = pybind11;

// A JSON value as the Python value json.loads would give (dict, list, str, int, float, bool, None).
py::object to_python(const Json& j);

// The built-in types and the plugins of LIDA_PLUGIN_PATH: what the `lida` command loads.
Registry make_registry();

// Runs `work` on the calling thread with the GIL released. `poll` must be called by `work`
// often (it is cheap); every 50 ms of wall time it takes the GIL and runs the Python signal
// handlers (PyErr_CheckSignals). When one raises (Ctrl-C: KeyboardInterrupt) `stop` is set,
// `work` is expected to wind down, and the Python exception is raised once it returned.
class Interruptible {
 public:
  // Whether a signal handler raised; call from `work` (any thread) as often as convenient.
  bool poll();
  const std::atomic<bool>* stop_flag() const { return &stop_; }
  bool stopped() const { return stop_; }
  // Runs `work` without the GIL (on the calling thread), then raises what a signal handler raised.
  void run(const std::function<void()>& work);
  // Runs `work` on a second thread without the GIL, the calling thread checking the signal
  // handlers every 50 ms; for work that takes a stop flag but cannot call poll().
  void run_watched(const std::function<void()>& work);

 private:
  void check_signals();
  void finish(const std::exception_ptr& error);
  std::atomic<bool> stop_{false};
  std::int64_t next_check_ns_ = 0;
  PyObject* type_ = nullptr;
  PyObject* value_ = nullptr;
  PyObject* traceback_ = nullptr;
};

void bind_agent(py::module_& m);
void bind_runs(py::module_& m);

}  // namespace lida::python
