#pragma once

#include <CLI/CLI.hpp>

#include "command_set.hpp"

namespace lida::cli {

// `lida view TRACE.jsonl --out PAGE.html`: the trace's viewer page, one self-contained HTML
// file (docs/viewer.md); `--screenshot PNG [--size WxH] [--tick N]` renders its 3-D replay
// with headless Chromium.
void add_view_commands(CLI::App& app, CommandSet& set);

}  // namespace lida::cli
