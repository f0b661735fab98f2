#pragma once

#include <CLI/CLI.hpp>

#include <ostream>
#include <string>

#include <lida/experiment.hpp>

#include "command_set.hpp"

namespace lida::cli {

// `lida experiment EXPERIMENT.yaml --out DIR [--seed N] [--set k=v]... [--threads N]
// [--no-plots] [--progress auto|bar|lines|none]` (docs/experiments.md).
void add_experiment_commands(CLI::App& app, CommandSet& set);

// The value of --progress (auto, bar, lines, none; the option checks the spelling): auto is a
// bar when `err` is the terminal's standard error, plain lines otherwise. Also `lida sweep`'s.
ProgressMode progress_mode(const std::string& choice, std::ostream& err);

}  // namespace lida::cli
