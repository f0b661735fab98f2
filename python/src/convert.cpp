#include "binding.hpp"

#include <chrono>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>

#include <lida/plugin.hpp>

namespace lida::python {

py::object to_python(const Json& j) {
  switch (j.type()) {
    case Json::value_t::null:
    case Json::value_t::discarded:
      return py::none();
    case Json::value_t::boolean:
      return py::bool_(j.get<bool>());
    case Json::value_t::number_integer:
      return py::int_(j.get<std::int64_t>());
    case Json::value_t::number_unsigned:
      return py::int_(j.get<std::uint64_t>());
    case Json::value_t::number_float:
      return py::float_(j.get<double>());
    case Json::value_t::string:
      return py::str(j.get_ref<const std::string&>());
    case Json::value_t::array: {
      py::list out;
      for (const auto& e : j) out.append(to_python(e));
      return out;
    }
    case Json::value_t::object: {
      py::dict out;
      for (const auto& [k, v] : j.items()) out[py::str(k)] = to_python(v);
      return out;
    }
    case Json::value_t::binary:
      break;
  }
  return py::none();
}

Registry make_registry() {
  Registry registry;
  register_builtins(registry);
  // A plugin of LIDA_PLUGIN_PATH that cannot be loaded is skipped, as the command skips it.
  for (const std::string& why : load_plugin_path(registry))
    PyErr_WarnEx(PyExc_RuntimeWarning, ("lida: skipped " + why).c_str(), 1);
  return registry;
}

namespace {
std::int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}
constexpr std::int64_t kCheckPeriodNs = 50'000'000;
}  // namespace

void Interruptible::check_signals() {
  py::gil_scoped_acquire gil;
  if (PyErr_CheckSignals() != 0) {
    PyErr_Fetch(&type_, &value_, &traceback_);
    stop_ = true;
  }
}

bool Interruptible::poll() {
  if (stop_) return true;
  const std::int64_t now = now_ns();
  if (now < next_check_ns_) return false;
  next_check_ns_ = now + kCheckPeriodNs;
  check_signals();
  return stop_;
}

void Interruptible::run(const std::function<void()>& work) {
  next_check_ns_ = now_ns() + kCheckPeriodNs;
  std::exception_ptr error;
  {
    py::gil_scoped_release nogil;
    try {
      work();
    } catch (...) {
      error = std::current_exception();
    }
  }
  finish(error);
}

void Interruptible::run_watched(const std::function<void()>& work) {
  std::exception_ptr error;
  {
    py::gil_scoped_release nogil;
    std::mutex mutex;
    std::condition_variable cv;
    bool done = false;
    std::thread worker([&] {
      try {
        work();
      } catch (...) {
        error = std::current_exception();
      }
      const std::lock_guard<std::mutex> lock(mutex);
      done = true;
      cv.notify_all();
    });
    std::unique_lock<std::mutex> lock(mutex);
    while (!done) {
      if (cv.wait_for(lock, std::chrono::nanoseconds(kCheckPeriodNs), [&] { return done; })) break;
      if (stop_) continue;
      lock.unlock();
      check_signals();
      lock.lock();
    }
    lock.unlock();
    worker.join();
  }
  finish(error);
}

void Interruptible::finish(const std::exception_ptr& error) {
  // What the signal handler raised comes first: the work ended because of it.
  if (type_ != nullptr) {
    PyErr_Restore(type_, value_, traceback_);
    type_ = value_ = traceback_ = nullptr;
    throw py::error_already_set();
  }
  if (error) std::rethrow_exception(error);
}

}  // namespace lida::python
