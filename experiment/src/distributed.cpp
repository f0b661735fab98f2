#include "lida/experiment/distributed.hpp"

#include <charconv>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <limits>
#include <list>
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

struct PendingSend {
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

}  // namespace

bool mpi_built() { return true; }

void start_mpi() {
  MpiState& s = state();
  if (s.started) return;
  int initialised = 0;
  MPI_Initialized(&initialised);
  if (!initialised) {
    int provided = MPI_THREAD_SINGLE;
    MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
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
  p.data = std::move(data);
  static std::uint8_t none = 0;  // a valid address for an empty message
  void* buffer = p.data.empty() ? &none : p.data.data();
  MPI_Isend(buffer, static_cast<int>(p.data.size()), MPI_BYTE, dest, tag, s.comm, &p.request);
}

void progress() {
  require_job();
  MpiState& s = state();
  for (auto it = s.pending.begin(); it != s.pending.end();) {
    int done = 0;
    MPI_Test(&it->request, &done, MPI_STATUS_IGNORE);
    it = done ? s.pending.erase(it) : std::next(it);
  }
}

std::optional<Message> receive() {
  progress();
  MpiState& s = state();
  int flag = 0;
  MPI_Status status;
  MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, s.comm, &flag, &status);
  if (!flag) return std::nullopt;
  int size = 0;
  MPI_Get_count(&status, MPI_BYTE, &size);
  Message m;
  m.source = status.MPI_SOURCE;
  m.tag = status.MPI_TAG;
  m.data.resize(static_cast<std::size_t>(size));
  std::uint8_t none = 0;
  MPI_Recv(m.data.empty() ? &none : m.data.data(), size, MPI_BYTE, m.source, m.tag, s.comm, MPI_STATUS_IGNORE);
  return m;
}

void flush() {
  require_job();
  for (;;) {
    progress();
    if (state().pending.empty()) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
}

std::vector<Bytes> all_gather(const Bytes& mine) {
  MpiState& s = state();
  if (!s.started || s.count == 1) return {mine};
  if (mine.size() > static_cast<std::size_t>(std::numeric_limits<int>::max()))
    throw RuntimeError("a message of " + std::to_string(mine.size()) + " bytes is too large for MPI");
  const int size = static_cast<int>(mine.size());
  std::vector<int> sizes(static_cast<std::size_t>(s.count));
  MPI_Allgather(&size, 1, MPI_INT, sizes.data(), 1, MPI_INT, s.comm);
  std::vector<int> offsets(sizes.size());
  long long total = 0;
  for (std::size_t r = 0; r < sizes.size(); ++r) {
    offsets[r] = static_cast<int>(total);
    total += sizes[r];
  }
  if (total > std::numeric_limits<int>::max()) throw RuntimeError("the ranks' messages are too large for MPI");
  Bytes all(static_cast<std::size_t>(total) + 1);  // + 1: a valid address when everything is empty
  std::uint8_t none = 0;
  MPI_Allgatherv(mine.empty() ? &none : mine.data(), size, MPI_BYTE, all.data(), sizes.data(), offsets.data(),
                 MPI_BYTE, s.comm);
  std::vector<Bytes> out;
  for (std::size_t r = 0; r < sizes.size(); ++r)
    out.emplace_back(all.begin() + offsets[r], all.begin() + offsets[r] + sizes[r]);
  return out;
}

void abort_job(const std::string& message) {
  std::cout.flush();
  std::fprintf(stderr, "lida: rank %d: %s\n", state().rank, message.c_str());
  std::fflush(nullptr);
  if (state().started) MPI_Abort(MPI_COMM_WORLD, 1);
  std::_Exit(1);
}

}  // namespace mpi

#else  // no MPI in this build: one process

namespace {
[[noreturn]] void no_mpi() { throw std::logic_error("lida::mpi: this build has no MPI (-DLIDA_WITH_MPI=ON)"); }
}  // namespace

bool mpi_built() { return false; }
void start_mpi() { throw ConfigError("--mpi needs a build with -DLIDA_WITH_MPI=ON"); }
bool mpi_started() { return false; }
int process_rank() { return 0; }
int process_count() { return 1; }

namespace mpi {
void post(int, int, Bytes) { no_mpi(); }
std::optional<Message> receive() { no_mpi(); }
void progress() { no_mpi(); }
void flush() { no_mpi(); }
std::vector<Bytes> all_gather(const Bytes& mine) { return {mine}; }
void abort_job(const std::string& message) {
  std::cout.flush();
  std::fprintf(stderr, "lida: rank 0: %s\n", message.c_str());
  std::fflush(nullptr);
  std::_Exit(1);
}
}  // namespace mpi

#endif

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
