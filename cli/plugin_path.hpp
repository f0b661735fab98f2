#pragma once

#include <lida/registry.hpp>

namespace lida::cli {

// Loads the plugins of LIDA_PLUGIN_PATH into `registry`. A library there that cannot be loaded
// does not stop a command that does not need it: it is skipped, with one line on stderr
// (once per process, by rank 0 of an MPI job) naming the file and why:
//   lida: warning: skipped plugin '/p/libbroken.so': cannot be loaded as a shared library: …
void load_path_plugins(Registry& registry);

}  // namespace lida::cli
