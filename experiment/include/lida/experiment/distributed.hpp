#pragma once

// The processes an experiment runs on: this process alone, or the ranks of an MPI job when
// lida is built with -DLIDA_WITH_MPI=ON and run with `--mpi` (docs/cluster.md).

#include <chrono>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace lida {

// True when this build can run over MPI (-DLIDA_WITH_MPI=ON).
bool mpi_built();

// The rank a launcher gave this process, read from its environment before (or without) MPI:
// OMPI_COMM_WORLD_RANK (Open MPI's mpirun), PMIX_RANK, PMI_RANK (MPICH, Intel MPI) or
// SLURM_PROCID (srun), the first that is set to a number; -1 when none is. For deciding who
// reports a command-line error that every process of the job sees.
int launcher_rank();

namespace mpi {
// How long a rank waits for a word from another before it takes that rank for lost
// (--rank-timeout): rank 0 for each other rank, every other rank for rank 0, and every rank for
// MPI_Init. A rank's main thread does not run units: it talks to the other ranks and sends a
// heartbeat at least every second (heartbeat_interval), however long its units are, and rank 0
// goes on doing so while it writes the outputs and runs the plots, so a rank is silent only
// when its process is stopped, its node hung or its network gone. The time needs
// to exceed only the pauses a healthy node may take (swapping, a suspended VM, a stalled file
// system, a node under another job's load): five minutes is far more than those, and short
// against the hours a cluster job that would otherwise hang until its time limit holds its nodes.
inline constexpr std::chrono::seconds kDefaultRankTimeout{300};
}  // namespace mpi

// Joins the MPI job this process was started in (mpirun, srun; a process started alone is a
// job of one rank). MPI is initialised with MPI_THREAD_FUNNELED: only the thread that called
// start_mpi may call the functions in lida::mpi below, other threads must not. MPI is finalised
// when the process exits. Calling it again does nothing. Throws ConfigError in a build without
// MPI.
//
// MPI_Init returns only once every rank of the job has joined, and has no timeout of its own: a
// rank stopped or lost before it joined would hold the others in it forever. So a watchdog
// thread ends this process when MPI_Init has not returned within `init_timeout` (--rank-timeout;
// pauses of this process itself not counted), printing "lida: error: rank K: MPI_Init did not
// return within N s (…)" and exiting with 1; the launcher then ends the job.
void start_mpi(std::chrono::seconds init_timeout = mpi::kDefaultRankTimeout);
// True once start_mpi has run.
bool mpi_started();

// This process's rank and the number of processes: 0 and 1 unless MPI was started
// (start_mpi); rank 0 writes every output file and prints the results.
int process_rank();
int process_count();

// Messages between the ranks, for the experiment runner. Only for the thread that called
// start_mpi, and only when process_count() > 1 (without MPI they throw std::logic_error).
namespace mpi {

using Bytes = std::vector<std::uint8_t>;

// How often a rank tells the ranks waiting for it that it is alive (keep_alive), for a rank
// timeout of `timeout`: every second, or a quarter of the timeout when that is shorter.
std::chrono::milliseconds heartbeat_interval(std::chrono::seconds timeout);

// The word for a rank given up on: "rank K sent nothing for N s (stopped, hung or lost)".
std::string silent_rank(int rank, std::chrono::seconds timeout);

struct Message {
  int source = 0;
  int tag = 0;
  Bytes data;
};

// Sends `data` to rank `dest` without waiting: the bytes are kept until they were delivered.
// Messages from one rank to another arrive in the order they were posted. Tags from 100 up
// are this library's own (all_gather).
void post(int dest, int tag, Bytes data);
// The next message that has arrived from any rank, if there is one; never waits.
std::optional<Message> receive();
// Moves posted messages along and releases those delivered; call it regularly while waiting.
void progress();
// Waits (sleeping between polls, so that it does not take a core from the workers) until every
// posted message was delivered. With a `timeout`: a message not taken within it ends the job
// as a rank lost does (lose_rank).
void flush(std::optional<std::chrono::seconds> timeout = std::nullopt);
// Every rank's `mine`, indexed by rank, on every rank. Every rank must make the call, in the
// same order. Rank 0 waits at most `timeout` for the other ranks' parts, then ends the job
// (lose_rank, naming the first rank missing), so that a stopped rank cannot hold it forever;
// meanwhile it keeps itself alive (keep_alive) for the ranks that sent theirs. Any other rank
// ends the job when rank 0 is silent for `timeout` (lose_rank(0)).
std::vector<Bytes> all_gather(const Bytes& mine, std::chrono::seconds timeout);

// Liveness, for the ranks' waits on each other (--rank-timeout). Every message received from a
// rank is a word from it. keep_alive posts a heartbeat (a message that receive never returns)
// to each rank this one answers to, rank 0 to every other rank and any other rank to rank 0,
// that it posted nothing to for `interval`.
void keep_alive(std::chrono::milliseconds interval);
// A wait for `rank` begins: its silence counts from now (see silent).
void expect(int rank);
// True when nothing came from `rank` for longer than `timeout` since its last word or the last
// expect(rank), whichever is later. A pause of this process itself (its node, a Ctrl-Z of the
// job: more than a second between two calls of receive, progress or silent) is not counted.
bool silent(int rank, std::chrono::seconds timeout);
// Runs `work` on a thread of its own while this thread keeps the rank alive (keep_alive every
// `interval`), for what rank 0 does while the other ranks wait for it (writing the outputs,
// running the plots); returns when it ended, rethrowing what it threw. `work` must not call
// MPI. Without MPI, or in a job of one rank, it just runs `work`.
void keep_alive_while(const std::function<void()>& work, std::chrono::milliseconds interval);
// Ends the whole job at once: prints "lida: rank K: <message>" on stderr, then MPI_Abort with
// exit code 1 (a process without MPI just exits with 1). For failures that leave the ranks
// unable to agree on an end, so that no rank waits forever.
[[noreturn]] void abort_job(const std::string& message);
// Ends the whole job at once with `exit_code` (MPI_Abort; a process without MPI exits), after
// what this process printed is out. For rank 0 once a rank is lost: MPI_Finalize would wait
// for that rank forever.
[[noreturn]] void end_job(int exit_code);
// This rank gives up on `rank`: prints "lida: error: <silent_rank>; ending the job" on stderr
// ("lida: error: rank K: <silent_rank>; …" on a rank K other than 0) and ends the job with exit
// code 1.
[[noreturn]] void lose_rank(int rank, std::chrono::seconds timeout);

}  // namespace mpi

}  // namespace lida
