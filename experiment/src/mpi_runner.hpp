#pragma once

// Internal to the experiment library: a run's units over the ranks of an MPI job (--mpi,
// docs/cluster.md). Every rank prepares the run from the same files; rank 0 hands out the
// units one at a time and merges every unit's result in unit order, as a single process does.

#include <chrono>
#include <exception>
#include <functional>
#include <string>
#include <ostream>

#include "lida/events.hpp"
#include "lida/experiment/runner.hpp"
#include "units.hpp"

namespace lida::detail {

// The exception an error's JSON (as sent between ranks) describes, naming `rank` (if >= 0) as
// where it happened. A configuration error stays one (exit code 2); anything else becomes a
// RuntimeError (1).
std::exception_ptr error_from_json(const Json& j, int rank);
// `error` with `rank` named in its message.
std::exception_ptr with_rank(const std::exception_ptr& error, int rank);

// Runs `setup` on every rank, then makes the ranks agree before any unit runs: if it failed
// anywhere, every rank throws the same failure (rank 0's own, else the lowest failing rank's,
// naming it), so that rank 0 reports it and every rank exits with the same code.
// Rank 0 waits at most `rank_timeout` for each rank (then ends the job: mpi::lose_rank).
void agree_on_setup(const std::function<void()>& setup, const Prepared& p, std::chrono::seconds rank_timeout,
                    std::ostream& err);

// Rank 0: runs units on its own workers and hands out units to every rank until none is left
// or the run stops, keeping itself alive for them (mpi::keep_alive); returns once every rank's
// workers ended and their results are in. A rank
// that sent nothing for pool.rank_timeout (not even its heartbeat) is given up on: rank 0 prints
// "lida: error: rank K sent nothing for N s (stopped, hung or lost); ending the job" on `err`,
// stops the run as an interrupt does (pool.stop_elsewhere), waits for the other ranks' current
// trials and returns the lost rank's words (mpi::silent_rank); "" when no rank was lost.
std::string serve_units(UnitPool& pool, std::ostream& err);

// Any other rank: runs the units rank 0 hands out and sends their results, and a heartbeat
// when it sent nothing else for mpi::heartbeat_interval(req.rank_timeout); returns once its
// workers ended and rank 0 was told. Rank 0 silent for req.rank_timeout ends the job
// (mpi::lose_rank(0)).
void work_for_rank0(UnitPool& pool, const ExperimentRequest& req);

// Rank 0, at the end: tells the other ranks how the run ended (`error` null: as `outcome` says);
// a rank that takes nothing for `rank_timeout` ends the job (mpi::lose_rank).
void send_verdict(const std::exception_ptr& error, const ExperimentOutcome& outcome, std::chrono::seconds rank_timeout);

// Any other rank: waits for rank 0's verdict (rank 0 writes the outputs first, with
// mpi::keep_alive_while); rank 0 silent for `rank_timeout` ends the job (mpi::lose_rank(0)).
Json wait_for_verdict(std::chrono::seconds rank_timeout);

}  // namespace lida::detail
