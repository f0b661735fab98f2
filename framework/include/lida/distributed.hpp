#pragma once

// The processes an experiment runs on: this process alone, or the ranks of an MPI job when
// lida is built with -DLIDA_WITH_MPI=ON and run with `--mpi` (docs/cluster.md).

namespace lida {

// True when this build can run over MPI (-DLIDA_WITH_MPI=ON).
bool mpi_built();

// This process's rank and the number of processes: 0 and 1 unless MPI was started
// (start_mpi); rank 0 writes every output file and prints the results.
int process_rank();
int process_count();

}  // namespace lida
