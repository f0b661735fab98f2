#include "lida/experiment/distributed.hpp"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <limits>
#include <list>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "lida/error.hpp"

#if defined(LIDA_WITH_MPI) && LIDA_WITH_MPI
// Only the C interface: the C++ bindings are deprecated and not needed.
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>
#define LIDA_HAVE_MPI 1
#else
#define LIDA_HAVE_MPI 0
#endif

namespace lida {

#if LIDA_HAVE_MPI

namespace {

using Clock = std::chrono::steady_clock;

// all_gather's messages: each rank's part to rank 0, then every part from rank 0.
constexpr int kTagGather = 100;
// keep_alive's heartbeat (empty), which receive never returns.
constexpr int kTagAlive = 101;

// A pause of this process itself longer than this (its node, a Ctrl-Z of the job) is not
// counted as the other ranks' silence.
constexpr auto kOwnPause = std::chrono::seconds(1);

struct PendingSend {
  int dest = 0;
  mpi::Bytes data;
  MPI_Request request = MPI_REQUEST_NULL;
};

struct MpiState {
  bool started = false;
  bool initialised_here = false;  // MPI_Finalize is ours to call
  int rank = 0;
  int count = 1;
  // A communicator of our own, so that our messages never match anyone else's receives.
  MPI_Comm comm = MPI_COMM_NULL;
  std::list<PendingSend> pending;  // a list: Isend keeps a pointer into each element's bytes
  std::vector<Clock::time_point> heard;   // by rank: the last word from it (or expect)
  std::vector<Clock::time_point> posted;  // by rank: the last message posted to it
  Clock::time_point last_poll;            // for telling a pause of this process (kOwnPause)
};

MpiState& state() {
  static MpiState s;
  return s;
}

void finish_mpi() {
  // What rank 0 printed must be out before MPI_Finalize: once every rank has finalised, mpirun
  // may end the job as soon as one of them exits with a non-zero code.
  std::cout.flush();
  std::cerr.flush();
  std::fflush(nullptr);
  MpiState& s = state();
  int finalized = 0;
  MPI_Finalized(&finalized);
  if (finalized) return;
  if (s.comm != MPI_COMM_NULL) MPI_Comm_free(&s.comm);
  if (s.initialised_here) MPI_Finalize();
}

void require_job() {
  if (!state().started) throw std::logic_error("lida::mpi: MPI was not started (start_mpi)");
}

// Shifts the times heard by a pause of this process (a gap between two polls).
void discount_own_pause() {
  MpiState& s = state();
  const Clock::time_point now = Clock::now();
  if (now - s.last_poll > kOwnPause)
    for (auto& t : s.heard) t += now - s.last_poll;
  s.last_poll = now;
}

// Ends this process when MPI_Init has not returned within the timeout: MPI_Init waits for every
// rank of the job to join and has no timeout of its own. Pauses of this process are not counted.
class InitWatchdog {
 public:
  explicit InitWatchdog(std::chrono::seconds timeout)
      : thread_([this, timeout] {
          std::unique_lock<std::mutex> lock(mutex_);
          Clock::duration waited{0};
          Clock::time_point last = Clock::now();
          while (!done_) {
            wake_.wait_for(lock, std::chrono::milliseconds(200));
            const Clock::time_point now = Clock::now();
            if (now - last <= kOwnPause) waited += now - last;
            last = now;
            if (done_ || waited <= timeout) continue;
            const int rank = launcher_rank();
            const std::string who = rank >= 0 ? "rank " + std::to_string(rank) + ": " : "";
            std::fprintf(stderr,
                         "lida: error: %sMPI_Init did not return within %lld s (a rank of the job stopped, hung or lost "
                         "before it joined; --rank-timeout); ending this process\n",
                         who.c_str(), static_cast<long long>(timeout.count()));
            std::fflush(stderr);
            std::_Exit(1);
          }
        }) {}
  InitWatchdog(const InitWatchdog&) = delete;
  InitWatchdog& operator=(const InitWatchdog&) = delete;
  ~InitWatchdog() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      done_ = true;
    }
    wake_.notify_one();
    thread_.join();
  }

 private:
  std::mutex mutex_;
  std::condition_variable wake_;
  bool done_ = false;
  std::thread thread_;  // last: it uses the members above
};

}  // namespace

bool mpi_built() { return true; }

void start_mpi(std::chrono::seconds init_timeout) {
  MpiState& s = state();
  if (s.started) return;
  int initialised = 0;
  MPI_Initialized(&initialised);
  if (!initialised) {
    int provided = MPI_THREAD_SINGLE;
    {
      const InitWatchdog watchdog(init_timeout);
      MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
    }
    s.initialised_here = true;
    if (provided < MPI_THREAD_FUNNELED) {
      std::fprintf(stderr, "lida: the MPI library does not support MPI_THREAD_FUNNELED (it provides level %d)\n",
                   provided);
      MPI_Abort(MPI_COMM_WORLD, 1);
    }
  }
  MPI_Comm_dup(MPI_COMM_WORLD, &s.comm);
  MPI_Comm_rank(s.comm, &s.rank);
  MPI_Comm_size(s.comm, &s.count);
  s.heard.assign(static_cast<std::size_t>(s.count), Clock::now());
  s.posted.assign(static_cast<std::size_t>(s.count), Clock::now());
  s.last_poll = Clock::now();
  s.started = true;
  std::atexit(finish_mpi);
}

bool mpi_started() { return state().started; }
int process_rank() { return state().rank; }
int process_count() { return state().count; }

namespace mpi {

void post(int dest, int tag, Bytes data) {
  require_job();
  MpiState& s = state();
  if (data.size() > static_cast<std::size_t>(std::numeric_limits<int>::max()))
    throw RuntimeError("a message of " + std::to_string(data.size()) + " bytes is too large for MPI");
  PendingSend& p = s.pending.emplace_back();
  p.dest = dest;
  p.data = std::move(data);
  static std::uint8_t none = 0;  // a valid address for an empty message
  void* buffer = p.data.empty() ? &none : p.data.data();
  MPI_Isend(buffer, static_cast<int>(p.data.size()), MPI_BYTE, dest, tag, s.comm, &p.request);
  s.posted[static_cast<std::size_t>(dest)] = Clock::now();
}

void progress() {
  require_job();
  discount_own_pause();
  MpiState& s = state();
  for (auto it = s.pending.begin(); it != s.pending.end();) {
    int done = 0;
    MPI_Test(&it->request, &done, MPI_STATUS_IGNORE);
    it = done ? s.pending.erase(it) : std::next(it);
  }
}

namespace {

// The next message from `source` with `tag` (MPI_ANY_SOURCE, MPI_ANY_TAG: any), if one has
// arrived. Heartbeats (kTagAlive) are taken as they come and never returned; every message
// received is a word from its source.
std::optional<Message> receive_matching(int source, int tag) {
  progress();
  MpiState& s = state();
  for (;;) {
    int flag = 0;
    MPI_Status status;
    MPI_Iprobe(MPI_ANY_SOURCE, kTagAlive, s.comm, &flag, &status);
    if (!flag) MPI_Iprobe(source, tag, s.comm, &flag, &status);
    if (!flag) return std::nullopt;
    int size = 0;
    MPI_Get_count(&status, MPI_BYTE, &size);
    Message m;
    m.source = status.MPI_SOURCE;
    m.tag = status.MPI_TAG;
    m.data.resize(static_cast<std::size_t>(size));
    std::uint8_t none = 0;
    MPI_Recv(m.data.empty() ? &none : m.data.data(), size, MPI_BYTE, m.source, m.tag, s.comm, MPI_STATUS_IGNORE);
    s.heard[static_cast<std::size_t>(m.source)] = Clock::now();
    if (m.tag != kTagAlive) return m;
  }
}

// The parts of all_gather in one message: each part's size (8 bytes, little-endian), then its bytes.
Bytes join_parts(const std::vector<Bytes>& parts) {
  Bytes all;
  for (const Bytes& b : parts) {
    for (int i = 0; i < 8; ++i) all.push_back(static_cast<std::uint8_t>(static_cast<std::uint64_t>(b.size()) >> (8 * i)));
    all.insert(all.end(), b.begin(), b.end());
  }
  return all;
}

std::vector<Bytes> split_parts(const Bytes& all, int count) {
  std::vector<Bytes> parts;
  std::size_t at = 0;
  for (int r = 0; r < count; ++r) {
    if (all.size() - at < 8) throw std::runtime_error("all_gather: rank 0's message is cut short");
    std::uint64_t n = 0;
    for (int i = 0; i < 8; ++i) n |= static_cast<std::uint64_t>(all[at + static_cast<std::size_t>(i)]) << (8 * i);
    at += 8;
    if (all.size() - at < n) throw std::runtime_error("all_gather: rank 0's message is cut short");
    parts.emplace_back(all.begin() + static_cast<std::ptrdiff_t>(at), all.begin() + static_cast<std::ptrdiff_t>(at + n));
    at += n;
  }
  return parts;
}

}  // namespace

std::optional<Message> receive() { return receive_matching(MPI_ANY_SOURCE, MPI_ANY_TAG); }

void keep_alive(std::chrono::milliseconds interval) {
  require_job();
  MpiState& s = state();
  const Clock::time_point now = Clock::now();
  for (int r = s.rank == 0 ? 1 : 0; r < (s.rank == 0 ? s.count : 1); ++r)
    if (now - s.posted[static_cast<std::size_t>(r)] >= interval) post(r, kTagAlive, {});
  progress();
}

void expect(int rank) {
  require_job();
  state().heard.at(static_cast<std::size_t>(rank)) = Clock::now();
}

bool silent(int rank, std::chrono::seconds timeout) {
  require_job();
  discount_own_pause();
  return Clock::now() - state().heard.at(static_cast<std::size_t>(rank)) > timeout;
}

void keep_alive_while(const std::function<void()>& work, std::chrono::milliseconds interval) {
  if (!state().started || state().count == 1) {
    work();
    return;
  }
  std::mutex mutex;
  std::condition_variable ended;
  bool done = false;
  std::exception_ptr failure;
  std::thread worker([&] {
    try {
      work();
    } catch (...) {
      failure = std::current_exception();
    }
    std::lock_guard<std::mutex> lock(mutex);
    done = true;
    ended.notify_one();
  });
  for (;;) {
    keep_alive(interval);
    std::unique_lock<std::mutex> lock(mutex);
    if (ended.wait_for(lock, std::chrono::milliseconds(20), [&] { return done; })) break;
  }
  worker.join();
  if (failure) std::rethrow_exception(failure);
}

void flush(std::optional<std::chrono::seconds> timeout) {
  require_job();
  const auto deadline = std::chrono::steady_clock::now() + timeout.value_or(std::chrono::seconds(0));
  for (;;) {
    progress();
    if (state().pending.empty()) return;
    if (timeout && std::chrono::steady_clock::now() > deadline) lose_rank(state().pending.front().dest, *timeout);
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
}

// Point to point rather than MPI_Allgather, which would wait for a stopped rank forever: rank 0
// collects every part, waiting at most `timeout` for them, and sends them all to every rank.
std::vector<Bytes> all_gather(const Bytes& mine, std::chrono::seconds timeout) {
  MpiState& s = state();
  if (!s.started || s.count == 1) return {mine};
  if (s.rank != 0) {
    post(0, kTagGather, mine);
    expect(0);
    for (;;) {
      if (std::optional<Message> m = receive_matching(0, kTagGather)) return split_parts(m->data, s.count);
      if (silent(0, timeout)) lose_rank(0, timeout);
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  }
  const auto heartbeat = heartbeat_interval(timeout);
  std::vector<Bytes> parts(static_cast<std::size_t>(s.count));
  parts[0] = mine;
  auto deadline = std::chrono::steady_clock::now() + timeout;
  auto last = std::chrono::steady_clock::now();
  for (int r = 1; r < s.count;) {
    if (std::optional<Message> m = receive_matching(r, kTagGather)) {
      parts[static_cast<std::size_t>(r)] = std::move(m->data);
      ++r;
      continue;
    }
    // A pause of this process itself (its node, a Ctrl-Z) is not the other ranks' silence.
    const auto now = std::chrono::steady_clock::now();
    if (now - last > std::chrono::seconds(1)) deadline += now - last;
    last = now;
    if (now > deadline) lose_rank(r, timeout);
    keep_alive(heartbeat);  // for the ranks that sent their part and wait
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  const Bytes all = join_parts(parts);
  for (int r = 1; r < s.count; ++r) post(r, kTagGather, all);
  return parts;
}

void abort_job(const std::string& message) {
  std::cout.flush();
  std::fprintf(stderr, "lida: rank %d: %s\n", state().rank, message.c_str());
  end_job(1);
}

void end_job(int exit_code) {
  std::cout.flush();
  std::cerr.flush();
  std::fflush(nullptr);
  if (state().started) MPI_Abort(MPI_COMM_WORLD, exit_code);
  std::_Exit(exit_code);
}

}  // namespace mpi

#else  // no MPI in this build: one process

namespace {
[[noreturn]] void no_mpi() { throw std::logic_error("lida::mpi: this build has no MPI (-DLIDA_WITH_MPI=ON)"); }
}  // namespace

bool mpi_built() { return false; }
void start_mpi(std::chrono::seconds) { throw ConfigError("--mpi needs a build with -DLIDA_WITH_MPI=ON"); }
bool mpi_started() { return false; }
int process_rank() { return 0; }
int process_count() { return 1; }

namespace mpi {
void post(int, int, Bytes) { no_mpi(); }
std::optional<Message> receive() { no_mpi(); }
void progress() { no_mpi(); }
void flush(std::optional<std::chrono::seconds>) { no_mpi(); }
std::vector<Bytes> all_gather(const Bytes& mine, std::chrono::seconds) { return {mine}; }
void keep_alive(std::chrono::milliseconds) { no_mpi(); }
void expect(int) { no_mpi(); }
bool silent(int, std::chrono::seconds) { no_mpi(); }
void keep_alive_while(const std::function<void()>& work, std::chrono::milliseconds) { work(); }
void abort_job(const std::string& message) {
  std::cout.flush();
  std::fprintf(stderr, "lida: rank 0: %s\n", message.c_str());
  end_job(1);
}
void end_job(int exit_code) {
  std::cout.flush();
  std::cerr.flush();
  std::fflush(nullptr);
  std::_Exit(exit_code);
}
}  // namespace mpi

#endif

namespace mpi {

std::chrono::milliseconds heartbeat_interval(std::chrono::seconds timeout) {
  return std::min<std::chrono::milliseconds>(std::chrono::seconds(1), std::chrono::milliseconds(timeout) / 4);
}

std::string silent_rank(int rank, std::chrono::seconds timeout) {
  return "rank " + std::to_string(rank) + " sent nothing for " + std::to_string(timeout.count()) +
         " s (stopped, hung or lost)";
}

void lose_rank(int rank, std::chrono::seconds timeout) {
  std::cout.flush();
  const std::string who = process_rank() != 0 ? "rank " + std::to_string(process_rank()) + ": " : "";
  std::fprintf(stderr, "lida: error: %s%s; ending the job\n", who.c_str(), silent_rank(rank, timeout).c_str());
  end_job(1);
}

}  // namespace mpi

int launcher_rank() {
  for (const char* name : {"OMPI_COMM_WORLD_RANK", "PMIX_RANK", "PMI_RANK", "SLURM_PROCID"}) {
    const char* value = std::getenv(name);
    if (value == nullptr || *value == '\0') continue;
    int rank = 0;
    const char* end = value + std::strlen(value);
    const auto [ptr, ec] = std::from_chars(value, end, rank);
    if (ec == std::errc() && ptr == end && rank >= 0) return rank;
  }
  return -1;
}

}  // namespace lida
