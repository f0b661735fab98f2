#pragma once

// The processes an experiment runs on: this process alone, or the ranks of an MPI job when
// lida is built with -DLIDA_WITH_MPI=ON and run with `--mpi` (docs/cluster.md).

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

struct Message {
  int source = 0;
  int tag = 0;
  Bytes data;
};

// Sends `data` to rank `dest` without waiting: the bytes are kept until they were delivered.
// Messages from one rank to another arrive in the order they were posted.
void post(int dest, int tag, Bytes data);
// The next message that has arrived from any rank, if there is one; never waits.
std::optional<Message> receive();
// Moves posted messages along and releases those delivered; call it regularly while waiting.
void progress();
// Waits (sleeping between polls, so that it does not take a core from the workers) until every
// posted message was delivered.
void flush();
// Every rank's `mine`, indexed by rank, on every rank. A collective call: every rank must make
// it, in the same order.
std::vector<Bytes> all_gather(const Bytes& mine);
// Ends the whole job at once: prints "lida: rank K: <message>" on stderr, then MPI_Abort with
// exit code 1 (a process without MPI just exits with 1). For failures that leave the ranks
// unable to agree on an end, so that no rank waits forever.
[[noreturn]] void abort_job(const std::string& message);

}  // namespace mpi

}  // namespace lida
