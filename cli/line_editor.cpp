#include "line_editor.hpp"

#include <cstdio>
#include <cstdlib>
#include <iostream>

#include <editline/readline.h>

namespace lida::cli {

LineReader terminal_line_reader() {
  return [](const std::string& prompt, std::string& line) {
    std::cout << std::flush;
    char* read = ::readline(prompt.c_str());
    if (read == nullptr) return false;
    line = read;
    std::free(read);
    // Enter alone repeats nothing (it is a command of its own): only non-blank lines are
    // remembered, and a line the same as the last is remembered once.
    if (line.find_first_not_of(" \t") != std::string::npos) {
      const HIST_ENTRY* last = ::history_get(::history_base + ::history_length - 1);
      if (last == nullptr || line != last->line) ::add_history(line.c_str());
    }
    return true;
  };
}

}  // namespace lida::cli
