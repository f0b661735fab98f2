#pragma once

#include <CLI/CLI.hpp>

#include <lida/registry.hpp>

#include "command_set.hpp"

namespace lida::cli {

// `lida world <command> FILE [--<option> VALUE]... [--set k=v]...`: one subcommand per
// command the world types in `registry` offer as lida.world_tool extensions (lida/world_tool.hpp),
// e.g. `lida world probe` of the youbot world (docs/youbot_world.md). `registry` must outlive
// the dispatch.
void add_world_commands(CLI::App& app, CommandSet& set, Registry& registry);

}  // namespace lida::cli
