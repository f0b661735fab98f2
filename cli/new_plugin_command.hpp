#pragma once

#include <CLI/CLI.hpp>

#include "command_set.hpp"

namespace lida::cli {

// `lida new-plugin NAME [--dir DIR]`: writes DIR/NAME (DIR: the current directory), a plugin
// project that builds against an installed lida and runs as written (docs/writing_a_module.md).
void add_new_plugin_command(CLI::App& app, CommandSet& set);

}  // namespace lida::cli
