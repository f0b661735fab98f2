#!/usr/bin/env bash
# Configures and builds lida into build/ (Release).
#   tools/build.sh --main [cmake options]   only the lida command, with every built-in module
#                                           (what tools/run.sh needs; no tests, no Catch2)
#   tools/build.sh [cmake options]          everything: the tests, benchmarks, the Python package
# Both use build/, so a later full build reuses what --main compiled. Extra options go to
# cmake's configure step, e.g. -DLIDA_WITH_MPI=ON.
set -euo pipefail
cd "$(dirname "$0")/.."
if [ "${1:-}" = "--main" ]; then
  shift
  cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DLIDA_BUILD_TESTS=OFF "$@"
  cmake --build build -j"$(nproc)" --target lida
else
  cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DLIDA_BUILD_TESTS=ON "$@"
  cmake --build build -j"$(nproc)"
fi
