#pragma once

#include <CLI/CLI.hpp>

#include "command_set.hpp"

namespace lida::cli {

// `lida sweep SWEEP.yaml --out DIR [--seed N] [--set k=v]... [--threads N] [--mpi]
// [--no-plots] [--progress auto|bar|lines|none]` (docs/sweeps.md).
void add_sweep_commands(CLI::App& app, CommandSet& set);

}  // namespace lida::cli
