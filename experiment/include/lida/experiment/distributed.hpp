#pragma once

// The processes an experiment runs on: this process alone, or the ranks of an MPI job when
// lida is built with -DLIDA_WITH_MPI=ON and run with `--mpi` (docs/cluster.md).

#include <chrono>
#include <cstdint>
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

// Joins the MPI job this process was started in (mpirun, srun; a process started alone is a
// job of one rank). MPI is initialised with MPI_THREAD_FUNNELED: only the thread that called
// start_mpi may call the functions in lida::mpi below, other threads must not. MPI is finalised
// when the process exits. Calling it again does nothing. Throws ConfigError in a build without
// MPI.
void start_mpi();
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

// How long rank 0 waits for a word from another rank before it takes that rank for lost
// (--rank-timeout). A rank's main thread does not run units: it talks to rank 0 and sends a
// heartbeat at least every second (heartbeat_interval), however long its units are, so a rank
// is silent only when its process is stopped, its node hung or its network gone. The time needs
// to exceed only the pauses a healthy node may take (swapping, a suspended VM, a stalled file
// system, a node under another job's load): five minutes is far more than those, and short
// against the hours a cluster job that would otherwise hang until its time limit holds its nodes.
inline constexpr std::chrono::seconds kDefaultRankTimeout{300};

// How often a rank that runs units tells rank 0 it is alive, for a rank timeout of `timeout`:
// every second, or a quarter of the timeout when that is shorter.
std::chrono::milliseconds heartbeat_interval(std::chrono::seconds timeout);

// Rank 0's word for a rank it gave up on: "rank K sent nothing for N s (stopped, hung or lost)".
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
// (lose_rank, naming the first rank missing), so that a stopped rank cannot hold it forever.
std::vector<Bytes> all_gather(const Bytes& mine, std::chrono::seconds timeout);
// Ends the whole job at once: prints "lida: rank K: <message>" on stderr, then MPI_Abort with
// exit code 1 (a process without MPI just exits with 1). For failures that leave the ranks
// unable to agree on an end, so that no rank waits forever.
[[noreturn]] void abort_job(const std::string& message);
// Ends the whole job at once with `exit_code` (MPI_Abort; a process without MPI exits), after
// what this process printed is out. For rank 0 once a rank is lost: MPI_Finalize would wait
// for that rank forever.
[[noreturn]] void end_job(int exit_code);
// Rank 0 gives up on `rank`: prints "lida: error: <silent_rank>; ending the job" on stderr and
// ends the job with exit code 1.
[[noreturn]] void lose_rank(int rank, std::chrono::seconds timeout);

}  // namespace mpi

}  // namespace lida
