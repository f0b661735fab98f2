#include "live_view.hpp"

#include <netdb.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <ostream>

#include <httplib.h>

#include <lida/error.hpp>

namespace lida::cli {
namespace {

using namespace std::chrono_literals;

constexpr std::size_t kNewPage = static_cast<std::size_t>(-1);  // a page's place in the messages before its first

std::string trimmed(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

// Why binding `host`:`port` fails, from the system's own attempt (httplib reports no reason).
std::string bind_failure(const std::string& host, int port) {
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  hints.ai_flags = AI_PASSIVE;
  addrinfo* found = nullptr;
  const std::string service = std::to_string(port);
  if (const int rc = ::getaddrinfo(host.c_str(), service.c_str(), &hints, &found); rc != 0)
    return "no such address (" + std::string(::gai_strerror(rc)) + ")";
  std::string why = "cannot bind";
  for (addrinfo* a = found; a != nullptr; a = a->ai_next) {
    const int fd = ::socket(a->ai_family, a->ai_socktype, a->ai_protocol);
    if (fd < 0) continue;
    const int yes = 1;
    ::setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
    const int rc = ::bind(fd, a->ai_addr, a->ai_addrlen);
    const int error = errno;
    ::close(fd);
    if (rc == 0) {
      why = "cannot listen";
      continue;
    }
    if (error == EADDRINUSE)
      why = "the port is in use (by another program or another `lida run --view`; choose another with --port)";
    else if (error == EADDRNOTAVAIL)
      why = "it is not an address of this machine";
    else if (error == EACCES)
      why = "permission denied (ports below 1024 need privileges)";
    else
      why = std::strerror(error);
    break;
  }
  ::freeaddrinfo(found);
  return why;
}

std::string url_host(const std::string& host) {
  return host.find(':') != std::string::npos ? "[" + host + "]" : host;
}

}  // namespace

bool is_loopback(const std::string& address) {
  return address.rfind("127.", 0) == 0 || address == "::1" || address == "localhost";
}

LiveView::LiveView(LiveViewOptions options, std::string page)
    : options_(std::move(options)), page_(std::move(page)) {}

LiveView::~LiveView() {
  {
    std::unique_lock lock(mutex_);
    // The pages get the end of the run (its last events and state) before the server stops.
    if (state_.ended) changed_.wait_for(lock, 2s, [&] { return pages_open_ == 0; });
    shutting_down_ = true;
  }
  changed_.notify_all();
  if (server_) server_->stop();
  if (thread_.joinable()) thread_.join();
}

std::string LiveView::state_json() const {
  Json j;
  j["tick"] = state_.tick;
  j["cycle"] = state_.cycle;
  j["waiting"] = state_.waiting;
  j["ended"] = state_.ended;
  return j.dump();
}

void LiveView::publish(std::int64_t tick, std::int64_t cycle, bool waiting, bool ended) {
  {
    std::lock_guard lock(mutex_);
    state_ = State{tick, cycle, waiting, ended};
    messages_.push_back({true, "event: state\ndata: " + state_json() + "\n\n"});
  }
  changed_.notify_all();
}

void LiveView::on_event(const Event& e) {
  Json j;
  j["tick"] = e.tick;
  j["cycle"] = e.cycle;
  j["module"] = e.module;
  j["event"] = e.kind;
  j["data"] = e.data.is_null() ? Json::object() : e.data;
  std::string text = "data: " + j.dump() + "\n\n";
  {
    std::lock_guard lock(mutex_);
    messages_.push_back({false, std::move(text)});
  }
  changed_.notify_all();
}

void LiveView::serve_events(std::size_t& next, std::string& out, bool& finished) {
  std::unique_lock lock(mutex_);
  if (next == kNewPage) {
    // A new page: every event so far, then the state now.
    for (const Message& m : messages_)
      if (!m.state) out += m.text;
    out += "event: state\ndata: " + state_json() + "\n\n";
    next = messages_.size();
  } else {
    changed_.wait_for(lock, 500ms, [&] { return next < messages_.size() || shutting_down_; });
    for (; next < messages_.size(); ++next) out += messages_[next].text;
  }
  finished = state_.ended || shutting_down_;
}

std::string LiveView::start() {
  server_ = std::make_unique<httplib::Server>();
  // Each open page holds a thread while its event stream lasts.
  server_->new_task_queue = [] { return new httplib::ThreadPool(16); };
  server_->set_keep_alive_timeout(1);  // the end of a run does not wait long for idle connections

  server_->Get("/", [this](const httplib::Request&, httplib::Response& res) {
    res.set_content(page_, "text/html; charset=utf-8");
  });

  // Browsers ask for an icon; the page has none (and no error in its console for it).
  server_->Get("/favicon.ico", [](const httplib::Request&, httplib::Response& res) { res.status = 204; });

  server_->Get("/events", [this](const httplib::Request&, httplib::Response& res) {
    {
      std::lock_guard lock(mutex_);
      ++pages_open_;
      ++pages_seen_;
    }
    changed_.notify_all();
    auto next = std::make_shared<std::size_t>(kNewPage);
    res.set_header("Cache-Control", "no-cache");
    res.set_chunked_content_provider(
        "text/event-stream",
        [this, next](std::size_t, httplib::DataSink& sink) {
          std::string out;
          bool finished = false;
          serve_events(*next, out, finished);
          // A comment when there is nothing new: writing is how a closed page is noticed.
          if (out.empty()) out = ":\n\n";
          if (!sink.write(out.data(), out.size())) return false;
          if (finished) sink.done();
          return true;
        },
        [this](bool) {
          {
            std::lock_guard lock(mutex_);
            if (--pages_open_ == 0) last_close_ = std::chrono::steady_clock::now();
          }
          changed_.notify_all();
        });
  });

  server_->Post("/control", [this](const httplib::Request& req, httplib::Response& res) {
    const std::string word = trimmed(req.body);
    Command command = Command::kCycle;
    const bool pause = word == "pause";
    if (word == "cycle") {
      command = Command::kCycle;
    } else if (word == "tick") {
      command = Command::kTick;
    } else if (word == "continue") {
      command = Command::kContinue;
    } else if (!pause) {
      res.status = 400;
      res.set_content("unknown command '" + word + "': expected cycle, tick, continue or pause\n", "text/plain");
      return;
    }
    std::unique_lock lock(mutex_);
    if (!state_.ended && pause) {
      pause_ = true;
      commands_.clear();
      changed_.notify_all();
      changed_.wait_for(lock, 30s, [&] { return state_.waiting || state_.ended || shutting_down_; });
    } else if (!state_.ended) {
      const std::uint64_t id = next_command_++;
      commands_.emplace_back(id, command);
      changed_.notify_all();
      // A cycle or a tick answers once run; continue once the run has resumed.
      const std::uint64_t& mark = command == Command::kContinue ? started_command_ : finished_command_;
      changed_.wait_for(lock, 60s, [&] { return mark >= id || state_.ended || shutting_down_; });
    }
    res.set_content(state_json() + "\n", "application/json");
  });

  const std::string& host = options_.bind;
  int port = options_.port;
  if (port == 0)
    port = server_->bind_to_any_port(host);
  else if (!server_->bind_to_port(host, port))
    port = -1;
  if (port < 0) {
    const std::string where = url_host(host) + ":" + std::to_string(options_.port);
    throw RuntimeError("--view: cannot listen on " + where + ": " + bind_failure(host, options_.port));
  }
  thread_ = std::thread([this] { server_->listen_after_bind(); });
  return "http://" + url_host(host) + ":" + std::to_string(port) + "/";
}

void LiveView::drive(StepControl& control, const std::function<bool()>& interrupted) {
  std::ostream discard(nullptr);  // the step prompt's messages: nobody reads them here
  bool continuing = false;        // a continue (or the run to the end) yields to a new command
  control.set_stop([&] {
    if (interrupted()) return true;
    std::lock_guard lock(mutex_);
    return pause_ || (continuing && !commands_.empty());
  });
  const Agent& agent = control.agent();
  publish(agent.current_tick(), agent.current_cycle(), true, false);
  while (!control.finished() && !interrupted()) {
    std::uint64_t id = 0;
    Command command = Command::kContinue;
    {
      std::unique_lock lock(mutex_);
      // Every page gone for a second: a page being reloaded is not gone.
      const auto all_closed = [&] {
        return pages_seen_ > 0 && pages_open_ == 0 && std::chrono::steady_clock::now() - last_close_ >= 1s;
      };
      changed_.wait_for(lock, 100ms, [&] { return !commands_.empty() || all_closed() || shutting_down_; });
      if (!commands_.empty()) {
        std::tie(id, command) = commands_.front();
        commands_.pop_front();
        started_command_ = id;
      } else if (!all_closed()) {
        continue;  // still waiting (and looking at the signals)
      }
      pause_ = false;
      continuing = command == Command::kContinue;
    }
    publish(agent.current_tick(), agent.current_cycle(), false, false);
    if (id == 0)
      control.run_to_end(discard);  // every page has closed
    else
      control.execute(command == Command::kCycle ? "" : command == Command::kTick ? "t" : "c", discard);
    {
      std::lock_guard lock(mutex_);
      if (id != 0) finished_command_ = id;
    }
    publish(agent.current_tick(), agent.current_cycle(), true, false);
  }
  control.set_stop(nullptr);
}

void LiveView::end(std::int64_t tick, std::int64_t cycle) { publish(tick, cycle, false, true); }

}  // namespace lida::cli
