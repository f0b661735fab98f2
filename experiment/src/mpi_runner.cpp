#include "mpi_runner.hpp"

#include <chrono>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <optional>
#include <thread>
#include <utility>

#include "lida/error.hpp"
#include "lida/experiment/distributed.hpp"

namespace lida::detail {

// A distributed run (--mpi)
//
// Every rank prepares the run from the same files and runs `threads` worker threads. Rank 0's
// main thread hands out unit indices, one per request, in the order the requests arrive from
// its own workers and from the other ranks, so a slow unit holds up only the worker that runs
// it. The other ranks' main threads forward their workers' requests and send each finished
// unit's result (its tables, trial count, fault, error) to rank 0, which merges every unit in
// unit order as a single process does. Only the main threads call MPI (MPI_THREAD_FUNNELED);
// they poll, sleeping briefly, rather than wait in MPI, which would keep a core busy.
//
// A rank's main thread posts a heartbeat to rank 0 whenever it posted nothing for a while
// (mpi::keep_alive, heartbeat_interval), so that a long unit does not look like silence, and
// rank 0's main thread does the same for every other rank. Rank 0 gives up on a rank it heard
// nothing from for the rank timeout (--rank-timeout): it stops the run as an interrupt does,
// keeps what the other ranks finished, and ends the job (runner.cpp), since the lost rank's
// units never come back and MPI_Finalize would wait for it. Any other rank that heard nothing
// from rank 0 for the rank timeout, while running units or waiting for the verdict, ends the
// job (mpi::lose_rank): rank 0 writes every file, so there is nothing for it to keep.

namespace {

constexpr int kTagRequest = 1;    // rank k -> 0: a worker of mine wants a unit
constexpr int kTagAssign = 2;     // 0 -> k: the unit to run, or -1: none left
constexpr int kTagResult = 3;     // k -> 0: a finished unit
constexpr int kTagInterrupt = 4;  // k -> 0: I was interrupted (Ctrl-C); the signal, one byte
constexpr int kTagFinished = 5;   // k -> 0: my workers ended; nothing more comes from me
constexpr int kTagStop = 6;       // 0 -> k: end your units after their current trial
constexpr int kTagVerdict = 7;    // 0 -> k: how the run ended, so that every rank exits alike
// (Heartbeats are mpi::keep_alive's own.)

constexpr std::chrono::milliseconds kPoll{2};

mpi::Bytes cbor(const Json& j) { return Json::to_cbor(j); }
Json from_cbor(const mpi::Bytes& b) { return Json::from_cbor(b); }

// An exception as data, to send it to another rank.
Json error_json(const std::exception_ptr& error) {
  try {
    std::rethrow_exception(error);
  } catch (const ConfigError& e) {
    Json ds = Json::array();
    for (const auto& d : e.diagnostics())
      ds.push_back(
          Json{{"file", d.file}, {"line", d.line}, {"column", d.column}, {"path", d.path}, {"message", d.message}});
    return Json{{"kind", "config"}, {"message", e.what()}, {"diagnostics", std::move(ds)}};
  } catch (const RuntimeError& e) {
    return Json{{"kind", "runtime"}, {"message", e.what()}};
  } catch (const std::exception& e) {
    return Json{{"kind", "other"}, {"message", e.what()}};
  } catch (...) {
    return Json{{"kind", "other"}, {"message", "an exception of unknown type"}};
  }
}

}  // namespace

// The exception error_json described, naming `rank` (if >= 0) as where it happened. A
// configuration error stays one (exit code 2); anything else becomes a RuntimeError (1).
std::exception_ptr error_from_json(const Json& j, int rank) {
  const std::string prefix = rank >= 0 ? "rank " + std::to_string(rank) : "";
  if (j.at("kind") == "config") {
    std::vector<Diagnostic> ds;
    for (const auto& x : j.at("diagnostics")) {
      Diagnostic d{x.at("file").get<std::string>(), x.at("line").get<int>(), x.at("column").get<int>(),
                   x.at("path").get<std::string>(), x.at("message").get<std::string>()};
      if (!prefix.empty()) d.file = d.file.empty() ? prefix : prefix + ": " + d.file;
      ds.push_back(std::move(d));
    }
    return std::make_exception_ptr(ConfigError(std::move(ds)));
  }
  const std::string message = j.at("message").get<std::string>();
  return std::make_exception_ptr(RuntimeError(prefix.empty() ? message : prefix + ": " + message));
}

std::exception_ptr with_rank(const std::exception_ptr& error, int rank) {
  return error_from_json(error_json(error), rank);
}

namespace {

std::uint64_t fnv1a(const std::string& text) {
  std::uint64_t h = 14695981039346656037ull;
  for (const unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

}  // namespace

// Runs `setup` on every rank, then makes the ranks agree before any unit runs: if it failed
// anywhere, every rank throws the same failure (rank 0's own, else the lowest failing rank's,
// naming it), so that rank 0 reports it and every rank exits with the same code.
void agree_on_setup(const std::function<void()>& setup, const Prepared& p, std::chrono::seconds rank_timeout,
                    std::ostream& err) {
  std::exception_ptr failure;
  try {
    setup();
  } catch (...) {
    failure = std::current_exception();
  }
  Json mine{{"ok", failure == nullptr}};
  if (failure) {
    mine["error"] = error_json(failure);
  } else {
    mine["units"] = p.slots.size();
    mine["trials"] = p.trials_total;
    mine["config"] = fnv1a(p.effective_config);
  }
  std::vector<Json> ranks;
  for (const auto& b : mpi::all_gather(cbor(mine), rank_timeout)) ranks.push_back(from_cbor(b));
  const int me = process_rank();
  for (std::size_t r = 0; r < ranks.size(); ++r) {
    if (ranks[r].at("ok").get<bool>()) continue;
    if (r == 0 && me == 0) std::rethrow_exception(failure);
    std::rethrow_exception(error_from_json(ranks[r].at("error"), r == 0 ? -1 : static_cast<int>(r)));
  }
  for (std::size_t r = 1; r < ranks.size(); ++r) {
    if (ranks[r].at("units") != ranks[0].at("units") || ranks[r].at("trials") != ranks[0].at("trials"))
      throw ConfigError("rank " + std::to_string(r) + " prepared " + ranks[r].at("units").dump() + " units (" +
                        ranks[r].at("trials").dump() + " trials), rank 0 " + ranks[0].at("units").dump() + " (" +
                        ranks[0].at("trials").dump() +
                        " trials): every rank must run the same experiment (the same files, overrides and build)");
    if (me == 0 && ranks[r].at("config") != ranks[0].at("config"))
      err << "lida: warning: rank " << r << " runs a different effective configuration than rank 0 (another "
          << "file or plugin path on its node?); its units use its own\n";
  }
}

namespace {

// The hand-over between a rank's worker threads and its main thread, which alone talks to the
// other ranks: workers ask for units and hand in results, the main thread answers.
class Dispatcher {
 public:
  explicit Dispatcher(unsigned workers) : answers_(workers, kPending), running_(workers) {}

  // A worker's request: the unit to run next, or nothing when there is none left for it.
  std::optional<std::size_t> request(unsigned worker) {
    std::unique_lock<std::mutex> lock(mutex_);
    answers_[worker] = kPending;
    asked_.push_back(worker);
    main_.notify_one();
    workers_.wait(lock, [&] { return answers_[worker] != kPending; });
    if (answers_[worker] < 0) return std::nullopt;
    return static_cast<std::size_t>(answers_[worker]);
  }
  void hand_in(mpi::Bytes result) {
    std::lock_guard<std::mutex> lock(mutex_);
    results_.push_back(std::move(result));
    main_.notify_one();
  }
  // A worker ends (after handing in its last result).
  void exited() {
    std::lock_guard<std::mutex> lock(mutex_);
    --running_;
    changed_ = true;
    main_.notify_one();
  }

  // The main thread: what happened since the last call, waiting at most `wait` for something.
  struct Events {
    std::vector<unsigned> asked;  // in the order the workers asked
    std::vector<mpi::Bytes> results;
    unsigned running = 0;  // workers that have not ended
  };
  Events take(std::chrono::milliseconds wait) {
    std::unique_lock<std::mutex> lock(mutex_);
    main_.wait_for(lock, wait, [&] { return !asked_.empty() || !results_.empty() || changed_; });
    Events e;
    e.asked.swap(asked_);
    e.results.swap(results_);
    e.running = running_;
    changed_ = false;
    return e;
  }
  // Answers a worker's request: a unit index, or -1 for none.
  void answer(unsigned worker, std::int64_t unit) {
    std::lock_guard<std::mutex> lock(mutex_);
    answers_[worker] = unit;
    workers_.notify_all();
  }

 private:
  static constexpr std::int64_t kPending = -2;
  std::mutex mutex_;
  std::condition_variable main_;
  std::condition_variable workers_;
  std::vector<std::int64_t> answers_;
  std::vector<unsigned> asked_;
  std::vector<mpi::Bytes> results_;
  unsigned running_;
  bool changed_ = false;
};

// A finished unit as data for rank 0 (its rows are moved out of the slot).
Json unit_result(std::size_t g, UnitSlot& s) {
  Json tables = Json::object();
  for (auto& [name, rows] : s.tables) {
    Json a = Json::array();
    for (auto& row : rows) a.push_back(std::move(row));
    tables[name] = std::move(a);
  }
  s.tables.clear();
  Json j{{"unit", g}, {"trials", s.trials_done}, {"tables", std::move(tables)}, {"fault", s.fault}, {"stopped", s.stopped}};
  if (s.error) j["error"] = error_json(s.error);
  return j;
}

// Stores a unit another rank ran into its slot; returns its index. CBOR keeps every
// double bit for bit and the key order of every row, so the merged tables are those of a run in
// one process (a non-negative integer comes back as unsigned, which is written the same).
std::size_t take_unit_result(Json j, std::vector<UnitSlot>& slots, int rank, std::atomic<bool>& failed) {
  const auto g = j.at("unit").get<std::size_t>();
  if (g >= slots.size()) throw std::runtime_error("rank " + std::to_string(rank) + " sent the result of unit " +
                                                  std::to_string(g) + " of " + std::to_string(slots.size()));
  UnitSlot& s = slots[g];
  s.rank = rank;
  Json& tables = j.at("tables");
  for (auto it = tables.begin(); it != tables.end(); ++it) {
    auto& dst = s.tables[it.key()];
    for (auto& row : *it) dst.push_back(std::move(row));
  }
  s.fault = j.at("fault").get<std::string>();
  s.trials_done = j.at("trials").get<std::size_t>();
  s.stopped = j.value("stopped", true);
  if (j.contains("error")) {
    s.error = error_from_json(j.at("error"), -1);
    failed = true;
  }
  return g;
}

}  // namespace

// Rank 0: runs units on its own workers and hands out units to every rank until none is left
// or the run stops; returns once every rank's workers ended and their results are in, or the
// rank that stayed silent past the timeout was given up on (then its words, "" otherwise).
std::string serve_units(UnitPool& pool, std::ostream& err) {
  const int ranks = process_count();
  Dispatcher local(pool.threads);
  std::vector<std::thread> workers;
  for (unsigned w = 0; w < pool.threads; ++w)
    workers.emplace_back([&pool, &local, w] {
      while (!pool.stop()) {
        const std::optional<std::size_t> g = local.request(w);
        if (!g) break;
        pool.run_slot(*g);
      }
      local.exited();
    });
  std::deque<std::pair<int, unsigned>> requests;  // (rank, the worker when rank 0), in arrival order
  std::size_t next = 0;
  std::vector<bool> finished(static_cast<std::size_t>(ranks), false);
  int finished_ranks = 0;
  bool told_to_stop = false;
  for (int r = 1; r < ranks; ++r) mpi::expect(r);
  const auto heartbeat = mpi::heartbeat_interval(pool.rank_timeout);
  std::string lost;
  for (;;) {
    const Dispatcher::Events events = local.take(kPoll);
    for (const unsigned w : events.asked) requests.emplace_back(0, w);
    while (std::optional<mpi::Message> m = mpi::receive()) {
      const auto source = static_cast<std::size_t>(m->source);
      if (finished[source]) continue;  // a lost rank come back: its units were given up on
      switch (m->tag) {
        case kTagRequest:
          requests.emplace_back(m->source, 0u);
          break;
        case kTagResult: {
          const std::size_t g = take_unit_result(from_cbor(m->data), pool.slots, m->source, pool.failed);
          pool.progress.add(pool.slots[g].trials_done);
          pool.keep(g);
          break;
        }
        case kTagInterrupt:
          // The signal that interrupted that rank (one byte; none: unknown).
          if (pool.stop_signal_elsewhere == 0 && !m->data.empty()) pool.stop_signal_elsewhere = m->data[0];
          pool.stop_elsewhere = true;
          break;
        case kTagFinished:
          finished[source] = true;
          ++finished_ranks;
          break;
        default:
          throw std::runtime_error("unexpected message (tag " + std::to_string(m->tag) + ") from rank " +
                                   std::to_string(m->source));
      }
    }
    // (mpi::silent does not count a pause of this process itself, its node or a Ctrl-Z of the job.)
    for (int r = 1; r < ranks && lost.empty(); ++r) {
      const auto k = static_cast<std::size_t>(r);
      if (finished[k] || !mpi::silent(r, pool.rank_timeout)) continue;
      lost = mpi::silent_rank(r, pool.rank_timeout);
      err << "lida: error: " << lost << "; ending the job\n";
      err.flush();
      finished[k] = true;  // nothing more is awaited from it
      ++finished_ranks;
      pool.stop_elsewhere = true;
    }
    if (!told_to_stop && pool.stop()) {
      for (int r = 1; r < ranks; ++r)
        if (!finished[static_cast<std::size_t>(r)]) mpi::post(r, kTagStop, {});
      told_to_stop = true;
    }
    for (; !requests.empty(); requests.pop_front()) {
      const auto [rank, worker] = requests.front();
      std::int64_t g = -1;
      while (next < pool.slots.size() && pool.slots[next].saved) ++next;  // kept from an earlier run
      if (!pool.stop() && next < pool.slots.size()) g = static_cast<std::int64_t>(next++);
      if (rank == 0)
        local.answer(worker, g);
      else if (!finished[static_cast<std::size_t>(rank)])
        mpi::post(rank, kTagAssign, cbor(Json(g)));
    }
    mpi::keep_alive(heartbeat);  // the other ranks wait for their next unit, or for the end
    if (events.running == 0 && finished_ranks == ranks - 1) break;
  }
  for (auto& t : workers) t.join();
  return lost;
}

// Any other rank: runs the units rank 0 hands out and sends their results; returns once its
// workers ended and rank 0 was told.
void work_for_rank0(UnitPool& pool, const ExperimentRequest& req) {
  Dispatcher local(pool.threads);
  std::vector<std::thread> workers;
  for (unsigned w = 0; w < pool.threads; ++w)
    workers.emplace_back([&pool, &local, w] {
      while (!pool.stop()) {
        const std::optional<std::size_t> g = local.request(w);
        if (!g) break;
        pool.run_slot(*g);
        UnitSlot& slot = pool.slots[*g];
        mpi::Bytes result;
        try {
          result = cbor(unit_result(*g, slot));
        } catch (...) {
          pool.failed = true;
          result = cbor(Json{{"unit", *g}, {"trials", slot.trials_done}, {"tables", Json::object()},
                             {"fault", ""}, {"error", error_json(std::current_exception())}});
        }
        local.hand_in(std::move(result));
      }
      local.exited();
    });
  std::deque<unsigned> waiting;  // workers whose request went to rank 0, in order
  bool told_interrupt = false;
  const auto heartbeat = mpi::heartbeat_interval(req.rank_timeout);
  auto post = [&](int tag, mpi::Bytes data) { mpi::post(0, tag, std::move(data)); };
  mpi::expect(0);
  for (;;) {
    Dispatcher::Events events = local.take(kPoll);
    for (const unsigned w : events.asked) {
      post(kTagRequest, {});
      waiting.push_back(w);
    }
    for (auto& r : events.results) post(kTagResult, std::move(r));
    if (!told_interrupt && req.stop != nullptr && req.stop->load()) {
      const int signal = req.stop_signal != nullptr ? req.stop_signal->load() : 0;
      post(kTagInterrupt, signal > 0 && signal < 256 ? mpi::Bytes{static_cast<std::uint8_t>(signal)} : mpi::Bytes{});
      told_interrupt = true;
    }
    mpi::keep_alive(heartbeat);
    while (std::optional<mpi::Message> m = mpi::receive()) {
      if (m->tag == kTagAssign && !waiting.empty()) {
        local.answer(waiting.front(), from_cbor(m->data).get<std::int64_t>());
        waiting.pop_front();
      } else if (m->tag == kTagStop) {
        pool.stop_elsewhere = true;
      } else {
        throw std::runtime_error("unexpected message (tag " + std::to_string(m->tag) + ") from rank " +
                                 std::to_string(m->source));
      }
    }
    if (events.running == 0) break;
    // Rank 0 stopped, hung or lost: its workers would wait for their next unit forever.
    if (mpi::silent(0, req.rank_timeout)) mpi::lose_rank(0, req.rank_timeout);
  }
  for (auto& t : workers) t.join();
  mpi::post(0, kTagFinished, {});
}

// Rank 0, at the end: tells the other ranks how the run ended (`error` null: as `outcome` says).
void send_verdict(const std::exception_ptr& error, const ExperimentOutcome& outcome, std::chrono::seconds rank_timeout) {
  Json v{{"trials_done", outcome.trials_done}, {"interrupted", outcome.interrupted}, {"stop_signal", outcome.stop_signal}};
  if (error) v["error"] = error_json(error);
  if (!error) v["summary"] = outcome.summary;  // every rank judges --strict alike
  const mpi::Bytes b = cbor(v);
  for (int r = 1; r < process_count(); ++r) mpi::post(r, kTagVerdict, b);
  mpi::flush(rank_timeout);
}

// Any other rank: waits for rank 0's verdict (rank 0 writes the outputs first, keeping itself
// alive meanwhile); ends the job when rank 0 is silent for `rank_timeout`.
Json wait_for_verdict(std::chrono::seconds rank_timeout) {
  mpi::expect(0);
  for (;;) {
    while (std::optional<mpi::Message> m = mpi::receive()) {
      if (m->tag == kTagVerdict) {
        mpi::flush(rank_timeout);
        return from_cbor(m->data);
      }
      // A stop sent while this rank was finishing: nothing is left to stop.
      if (m->tag != kTagStop)
        throw std::runtime_error("unexpected message (tag " + std::to_string(m->tag) + ") from rank " +
                                 std::to_string(m->source));
    }
    if (mpi::silent(0, rank_timeout)) mpi::lose_rank(0, rank_timeout);
    std::this_thread::sleep_for(kPoll);
  }
}

}  // namespace lida::detail
