#!/usr/bin/env bash
# Sets up, builds and runs every test (slow ones included). Reuses build/ from tools/run.sh.
# Each phase is timed.
set -euo pipefail
cd "$(dirname "$0")/.."
start=$SECONDS
tools/setup.sh
setup_s=$((SECONDS - start))
tools/build.sh
build_s=$((SECONDS - start - setup_s))
code=0
ctest --test-dir build --output-on-failure -j"$(nproc)" || code=$?
echo "time: setup ${setup_s} s, build ${build_s} s, tests $((SECONDS - start - setup_s - build_s)) s, total $((SECONDS - start)) s"
exit $code
