#pragma once

#include <CLI/CLI.hpp>

#include "command_set.hpp"

namespace lida::cli {

// `lida validate FILE [--set k=v]... [--kind agent|experiment|sweep|world]`: checks any file
// kind the project has, told apart by its keys, with the checks the command that runs it would
// make (docs/configuration.md, "Validating a file").
void add_validate_commands(CLI::App& app, CommandSet& set);

}  // namespace lida::cli
