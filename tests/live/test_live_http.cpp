// `lida run AGENT --view`: the live view's HTTP protocol (docs/viewer.md, "Live view") spoken
// to the real binary with cpp-httplib's client: the event stream's replay and state messages,
// the step commands, a closed page, the port and address rules.
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <catch2/catch.hpp>
#include <httplib.h>

namespace {

using namespace std::chrono_literals;

const std::string kDemo = std::string(LIDA_SOURCE_DIR) + "/config/agents/demo.yaml";

// The lida binary running in a child process, its standard output and error read through pipes.
class LiveRun {
 public:
  explicit LiveRun(const std::vector<std::string>& args, bool wait_for_url = true) {
    int out[2], err[2];
    REQUIRE(::pipe(out) == 0);
    REQUIRE(::pipe(err) == 0);
    pid_ = ::fork();
    REQUIRE(pid_ >= 0);
    if (pid_ == 0) {
      ::dup2(out[1], 1);
      ::dup2(err[1], 2);
      ::close(out[0]), ::close(err[0]), ::close(out[1]), ::close(err[1]);
      std::vector<char*> argv;
      argv.push_back(const_cast<char*>(LIDA_BINARY));
      for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
      argv.push_back(nullptr);
      ::execv(LIDA_BINARY, argv.data());
      ::_exit(127);
    }
    ::close(out[1]), ::close(err[1]);
    out_fd_ = out[0], err_fd_ = err[0];
    ::fcntl(out_fd_, F_SETFL, O_NONBLOCK);
    ::fcntl(err_fd_, F_SETFL, O_NONBLOCK);
    if (!wait_for_url) return;
    // The address comes on standard error as "view: http://127.0.0.1:PORT/".
    const auto deadline = std::chrono::steady_clock::now() + 15s;
    while (err_.find("/\n") == std::string::npos && std::chrono::steady_clock::now() < deadline && !exited()) {
      pump(100);
    }
    const auto at = err_.find("view: http://127.0.0.1:");
    REQUIRE(at != std::string::npos);
    port_ = std::stoi(err_.substr(at + 23));
  }
  ~LiveRun() {
    if (status_ < 0) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
    ::close(out_fd_), ::close(err_fd_);
  }

  int port() const { return port_; }
  httplib::Client client() const {
    httplib::Client c("127.0.0.1", port_);
    c.set_read_timeout(20, 0);
    return c;
  }
  // Waits for the process to end (at most `timeout`); its exit code, 128 + N for signal N,
  // or -1 when it is still running.
  int wait(std::chrono::milliseconds timeout = 15s) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (!exited() && std::chrono::steady_clock::now() < deadline) pump(50);
    pump(0);
    return status_;
  }
  void signal(int s) { ::kill(pid_, s); }
  const std::string& out() const { return out_; }
  const std::string& err() const { return err_; }

 private:
  bool exited() {
    if (status_ >= 0) return true;
    int st = 0;
    if (::waitpid(pid_, &st, WNOHANG) != pid_) return false;
    status_ = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
    return true;
  }
  void pump(int ms) {
    pollfd fds[2] = {{out_fd_, POLLIN, 0}, {err_fd_, POLLIN, 0}};
    ::poll(fds, 2, ms);
    char buf[4096];
    for (auto [fd, text] : {std::pair{out_fd_, &out_}, std::pair{err_fd_, &err_}}) {
      for (ssize_t n; (n = ::read(fd, buf, sizeof buf)) > 0;) text->append(buf, static_cast<std::size_t>(n));
    }
  }
  pid_t pid_ = -1;
  int out_fd_ = -1, err_fd_ = -1, port_ = 0, status_ = -1;
  std::string out_, err_;
};

std::string post(const httplib::Client& c, const std::string& command, int expected_status = 200) {
  auto& client = const_cast<httplib::Client&>(c);
  auto r = client.Post("/control", command, "text/plain");
  REQUIRE(r);
  CHECK(r->status == expected_status);
  return r->body;
}

std::string state(std::int64_t tick, std::int64_t cycle, bool waiting, bool ended) {
  return "{\"tick\":" + std::to_string(tick) + ",\"cycle\":" + std::to_string(cycle) +
         ",\"waiting\":" + (waiting ? "true" : "false") + ",\"ended\":" + (ended ? "true" : "false") + "}";
}

// Reads the event stream until `enough(text so far)` holds or it ends; returns what came.
std::string read_events(const httplib::Client& c, const std::function<bool(const std::string&)>& enough) {
  auto& client = const_cast<httplib::Client&>(c);
  std::string text;
  client.Get("/events", [&](const char* data, std::size_t n) {
    text.append(data, n);
    return !enough(text);
  });
  return text;
}

std::vector<std::string> data_lines(const std::string& sse) {
  std::vector<std::string> lines;
  std::istringstream in(sse);
  std::string previous;
  for (std::string line; std::getline(in, line); previous = line) {
    // Events only: a state message's data follows its `event: state` line.
    if (line.rfind("data: ", 0) == 0 && previous != "event: state") lines.push_back(line.substr(6));
  }
  return lines;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

TEST_CASE("live view: the page, one cycle and one tick per command, 400 for a bad command", "[live]") {
  LiveRun run({"run", kDemo, "--view", "--port", "0", "--ticks", "100"});
  CHECK(run.err() == "view: http://127.0.0.1:" + std::to_string(run.port()) + "/\n");  // no warning on loopback
  auto c = run.client();
  auto page = c.Get("/");
  REQUIRE(page);
  CHECK(page->status == 200);
  CHECK(page->get_header_value("Content-Type") == "text/html; charset=utf-8");
  CHECK(page->body.find("id=\"btn-cycle\"") != std::string::npos);
  CHECK(post(c, "cycle") == state(2, 1, true, false) + "\n");
  CHECK(post(c, "cycle") == state(32, 2, true, false) + "\n");
  CHECK(post(c, "tick") == state(33, 2, true, false) + "\n");
  CHECK(post(c, "tick\n") == state(34, 2, true, false) + "\n");  // a form's trailing newline is no matter
  CHECK(post(c, "jump", 400) == "unknown command 'jump': expected cycle, tick, continue or pause\n");
  CHECK(post(c, "", 400) == "unknown command '': expected cycle, tick, continue or pause\n");
  CHECK(post(c, "pause") == state(34, 2, true, false) + "\n");  // waiting already: nothing to pause
  CHECK(post(c, "tick") == state(35, 2, true, false) + "\n");   // and the pause does not linger
  post(c, "continue");
  REQUIRE(run.wait() == 0);
  CHECK(run.out() == "ran 100 ticks, 4 cognitive cycles\n");
}

TEST_CASE("live view: the event stream replays every event so far, then streams the new ones and the state", "[live]") {
  const std::string trace = "live_stream_trace.jsonl";
  std::remove(trace.c_str());
  LiveRun run({"run", kDemo, "--view", "--port", "0", "--ticks", "60", "--trace", trace});
  auto c = run.client();
  CHECK(post(c, "cycle") == state(2, 1, true, false) + "\n");
  // A page connecting now gets the events of ticks 0 to 2, then the state.
  std::string sse;
  std::thread page([&] {
    sse = read_events(c, [](const std::string& t) { return t.find("\"ended\":true") != std::string::npos; });
  });
  std::this_thread::sleep_for(300ms);
  auto c2 = run.client();
  CHECK(post(c2, "cycle") == state(32, 2, true, false) + "\n");
  post(c2, "continue");
  page.join();
  REQUIRE(run.wait() == 0);
  CHECK(run.out() == "ran 60 ticks, 2 cognitive cycles\n");
  // Every event, in order, exactly as the trace file has it.
  std::vector<std::string> expected;
  std::istringstream lines(slurp(trace));
  for (std::string line; std::getline(lines, line);) expected.push_back(line);
  REQUIRE(expected.size() > 20);
  CHECK(data_lines(sse) == expected);
  // The replay ends with the state at connection; each command then resumes and waits.
  const std::string first_state = "event: state\ndata: " + state(2, 1, true, false) + "\n\n";
  const auto at = sse.find(first_state);
  REQUIRE(at != std::string::npos);
  CHECK(sse.substr(at - 200, 200).find("\"tick\":2,") != std::string::npos);  // after tick 2's events
  CHECK(sse.find("data: {\"tick\":3,") > at);
  for (const auto& s : {state(2, 1, false, false), state(32, 2, true, false), state(32, 2, false, false),
                        state(60, 2, false, true)})
    CHECK(sse.find("event: state\ndata: " + s + "\n\n") != std::string::npos);
  const std::string last = "event: state\ndata: " + state(60, 2, false, true) + "\n\n";
  CHECK(sse.size() > last.size());
  CHECK(sse.substr(sse.size() - last.size()) == last);  // the last message
  std::remove(trace.c_str());
}

TEST_CASE("live view: pause stops a continued run at the end of a tick, and it waits", "[live]") {
  // --real-time 1: the demo's 50 ms ticks at wall-clock pace, so that the pause comes mid-run.
  LiveRun run({"run", kDemo, "--view", "--port", "0", "--ticks", "200", "--real-time", "1"});
  auto c = run.client();
  CHECK(post(c, "continue").find("\"waiting\":false") != std::string::npos);
  std::this_thread::sleep_for(500ms);
  const std::string paused = post(c, "pause");
  INFO(paused);
  const auto tick = std::stoll(paused.substr(paused.find(':') + 1));
  CHECK(tick > 2);
  CHECK(tick < 100);
  CHECK(paused.find("\"waiting\":true,\"ended\":false") != std::string::npos);
  std::this_thread::sleep_for(300ms);
  const std::string after = post(c, "tick");
  CHECK(after.rfind("{\"tick\":" + std::to_string(tick + 1) + ",", 0) == 0);
  run.signal(SIGTERM);
  CHECK(run.wait() == 143);
  const std::string cycle = after.substr(after.find("\"cycle\":") + 8, after.find(",\"waiting") - after.find("\"cycle\":") - 8);
  CHECK(run.out() == "ran " + std::to_string(tick + 1) + " ticks, " + cycle + " cognitive cycles (interrupted)\n");
}

TEST_CASE("live view: when every page has closed the run continues to its end and exits 0", "[live]") {
  LiveRun run({"run", kDemo, "--view", "--port", "0", "--ticks", "150"});
  auto c = run.client();
  CHECK(post(c, "tick") == state(1, 0, true, false) + "\n");
  // The page reads up to its first state message, then goes away.
  const std::string sse = read_events(c, [](const std::string& t) { return t.find("event: state") != std::string::npos; });
  CHECK(sse.find("event: state\ndata: " + state(1, 0, true, false)) != std::string::npos);
  REQUIRE(run.wait() == 0);
  CHECK(run.out() == "ran 150 ticks, 6 cognitive cycles\n");
}

TEST_CASE("live view: a run nobody connected to waits, and SIGTERM still ends it", "[live]") {
  LiveRun run({"run", kDemo, "--view", "--port", "0", "--ticks", "150"});
  CHECK(run.wait(700ms) == -1);  // still waiting for a page
  run.signal(SIGTERM);
  CHECK(run.wait() == 143);
  CHECK(run.out() == "ran 0 ticks, 0 cognitive cycles (interrupted)\n");
}

TEST_CASE("live view: a port in use is an error of exit code 1 that says so", "[live]") {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = 0;
  REQUIRE(::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0);
  REQUIRE(::listen(fd, 1) == 0);
  socklen_t len = sizeof a;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
  const std::string port = std::to_string(ntohs(a.sin_port));
  LiveRun run({"run", kDemo, "--view", "--port", port}, false);
  CHECK(run.wait() == 1);
  ::close(fd);
  CHECK(run.err() == "lida: error: --view: cannot listen on 127.0.0.1:" + port +
                         ": the port is in use (by another program or another `lida run --view`; choose another with "
                         "--port)\n");
  CHECK(run.out().empty());
}

TEST_CASE("live view: loopback unless --bind says otherwise, with a warning, and --view is not --step", "[live]") {
  {
    LiveRun run({"run", kDemo, "--view", "--port", "0", "--bind", "0.0.0.0", "--ticks", "10"}, false);
    // Bound on every address: the warning, then the address.
    for (int i = 0; i < 100 && run.err().find("/\n") == std::string::npos; ++i) run.wait(50ms);
    CHECK(run.err().rfind("lida: warning: --bind 0.0.0.0: the live view, which controls the run, is reachable from "
                          "other machines\nview: http://0.0.0.0:",
                          0) == 0);
    run.signal(SIGTERM);
    CHECK(run.wait() == 143);
  }
  {
    LiveRun run({"run", kDemo, "--view", "--port", "0", "--bind", "127.0.0.2", "--ticks", "10"}, false);
    for (int i = 0; i < 100 && run.err().find("/\n") == std::string::npos; ++i) run.wait(50ms);
    CHECK(run.err().rfind("view: http://127.0.0.2:", 0) == 0);  // another loopback address: no warning
    run.signal(SIGTERM);
    CHECK(run.wait() == 143);
  }
  {
    LiveRun run({"run", kDemo, "--bind", "0.0.0.0"}, false);
    CHECK(run.wait() == 2);
    CHECK(run.err() == "--bind requires --view\nRun with --help for more information.\n");
  }
  {
    LiveRun run({"run", kDemo, "--port", "9000"}, false);
    CHECK(run.wait() == 2);
    CHECK(run.err() == "--port requires --view\nRun with --help for more information.\n");
  }
  {
    LiveRun run({"run", kDemo, "--view", "--step"}, false);
    CHECK(run.wait() == 2);
    CHECK(run.err() == "--step excludes --view\nRun with --help for more information.\n");
  }
}
