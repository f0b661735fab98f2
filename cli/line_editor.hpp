#pragma once

#include <lida/stepper.hpp>

namespace lida::cli {

// The step prompt's reader on a terminal: libedit's readline (line editing, in-memory
// history of the session's commands; BSD-licensed, unlike GNU readline).
LineReader terminal_line_reader();

}  // namespace lida::cli
