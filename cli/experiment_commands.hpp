#pragma once

#include <CLI/CLI.hpp>

#include <ostream>
#include <string>

#include "command_set.hpp"

namespace lida::cli {

// `lida experiment EXPERIMENT.yaml --out DIR [--seed N] [--set k=v]... [--threads N]
// [--no-plots] [--progress auto|bar|lines|none]` (docs/experiments.md).
void add_experiment_commands(CLI::App& app, CommandSet& set);

}  // namespace lida::cli
