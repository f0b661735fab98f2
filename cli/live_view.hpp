#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <lida/events.hpp>
#include <lida/stepper.hpp>

namespace httplib {
class Server;
}

namespace lida::cli {

// Whether `address` is this machine's loopback (127.0.0.0/8, ::1, localhost).
bool is_loopback(const std::string& address);

struct LiveViewOptions {
  std::string bind = "127.0.0.1";
  int port = 8765;  // 0: any free port
};

// `lida run --view`: an HTTP server (cpp-httplib) on which a browser page watches and steps a
// run (docs/viewer.md, "Live view"):
//   GET /          the viewer page in live mode
//   GET /events    text/event-stream: every event so far, then each new one, as
//                  `data: <trace line>`; run-state messages as `event: state`
//   POST /control  `cycle`, `tick`, `continue` or `pause`: 200 with the state JSON, 400 else
// The agent runs on the thread that calls drive(); the server's threads only read what
// on_event() and drive() publish under a mutex.
class LiveView final : public EventSink {
 public:
  // `page`: the HTML of GET / (the viewer page in live mode).
  LiveView(LiveViewOptions options, std::string page);
  ~LiveView() override;
  LiveView(const LiveView&) = delete;
  LiveView& operator=(const LiveView&) = delete;

  // Binds and starts serving. Throws RuntimeError when it cannot listen (the port in use, an
  // address not of this machine). Returns the page's address, http://HOST:PORT/.
  std::string start();
  // Runs the agent under the pages' commands until the run ends or `interrupted()`: it waits
  // as the step prompt waits for input; when every page that connected has closed, it runs
  // to the end.
  void drive(StepControl& control, const std::function<bool()>& interrupted);
  // Tells the pages that the run has ended (after the agent's stop event) and closes their
  // event streams.
  void end(std::int64_t tick, std::int64_t cycle);

  void on_event(const Event& e) override;

 private:
  enum class Command { kCycle, kTick, kContinue };
  struct State {
    std::int64_t tick = 0, cycle = 0;
    bool waiting = true, ended = false;
  };
  std::string state_json() const;  // under mutex_
  void publish(std::int64_t tick, std::int64_t cycle, bool waiting, bool ended);
  // The SSE text for a page whose next message is `next` (kNewPage: a page just connected), waiting
  // up to half a second for one.
  void serve_events(std::size_t& next, std::string& out, bool& finished);

  LiveViewOptions options_;
  std::string page_;
  std::unique_ptr<httplib::Server> server_;
  std::thread thread_;

  mutable std::mutex mutex_;
  std::condition_variable changed_;  // a new event, state, command or page
  // Every message so far in order, as SSE text: the events (`data: <trace line>`) and the
  // state messages (`event: state`), which a page connecting later does not get replayed.
  struct Message {
    bool state;
    std::string text;
  };
  std::vector<Message> messages_;
  State state_;
  std::deque<std::pair<std::uint64_t, Command>> commands_;  // id, command
  std::uint64_t next_command_ = 1, started_command_ = 0, finished_command_ = 0;
  bool pause_ = false;
  int pages_open_ = 0, pages_seen_ = 0;
  std::chrono::steady_clock::time_point last_close_;  // when the last open page closed
  bool shutting_down_ = false;
};

}  // namespace lida::cli
