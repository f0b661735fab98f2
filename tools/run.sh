#!/usr/bin/env bash
# The main job: sets up the machine (only what the paper run needs), builds the lida command,
# and runs the paper's two experiments (config/experiments/paper.yaml) with the lifting agent on
# the Bullet youBot arm. Each phase is timed.
# Usage: tools/run.sh [OUT_DIR] [extra `lida experiment` options, e.g. --threads 4]
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-results/paper}
shift || true
start=$SECONDS
tools/setup.sh --main
setup_s=$((SECONDS - start))
tools/build.sh --main
build_s=$((SECONDS - start - setup_s))
threads=$(nproc)
code=0
build/bin/lida experiment config/experiments/paper.yaml --out "$out" --threads "$threads" "$@" || code=$?
run_s=$((SECONDS - start - setup_s - build_s))
echo "results: $out (report: $out/report.md, figures: $out/fig2.png, $out/fig3.png and the control $out/fig3_control.png)"
echo "time: setup ${setup_s} s, build ${build_s} s, paper ${run_s} s, total $((SECONDS - start)) s"
exit $code
