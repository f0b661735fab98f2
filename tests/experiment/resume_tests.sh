#!/usr/bin/env bash
# The tests of `--resume` (docs/experiments.md, docs/sweeps.md); tests/experiment/CMakeLists.txt
# registers one per case.
#   resume_tests.sh CASE
# Environment: LIDA (the lida binary), FIXTURE (this folder's fixture plugin), WORK (a scratch
# directory). .ci/run resumes an MPI run.
set -euo pipefail
case_name=${1:?usage: resume_tests.sh CASE}
mkdir -p "$WORK"
work=$(mktemp -d "$WORK/$case_name.XXXXXX")

fail() {
  echo "FAILED: $*" >&2
  exit 1
}

# Runs the command after `--`, storing its exit code in $code, its stdout and stderr in
# $work/$1.out and $work/$1.err; never fails itself.
run() {
  local name=$1
  shift 2
  set +e
  "$@" > "$work/$name.out" 2> "$work/$name.err" < /dev/null
  code=$?
  set -e
  echo "-- $name: exit $code ($*)"
}

expect_code() {
  if [ "$code" -ne "$1" ]; then
    echo "--- stdout of $2"; cat "$work/$2.out"
    echo "--- stderr of $2"; cat "$work/$2.err"
    fail "$2 exited $code, expected $1"
  fi
}

expect_match() {
  local text=$1 pattern=$2 what=$3
  if ! [[ $text =~ $pattern ]]; then
    printf '%s\n' "$text"
    fail "$what: no match for /$pattern/"
  fi
}

# The two directories hold the same files (hidden ones and subfolders included) with the same bytes.
same_tree() {
  local a=$1 b=$2
  local la lb
  la=$(cd "$a" && find . -mindepth 1 | sort)
  lb=$(cd "$b" && find . -mindepth 1 | sort)
  [ "$la" = "$lb" ] || { diff <(printf '%s\n' "$la") <(printf '%s\n' "$lb") || true; fail "$a and $b hold different files"; }
  local n=0
  while IFS= read -r f; do
    [ -f "$a/$f" ] || continue
    cmp "$a/$f" "$b/$f" || fail "$a/$f and $b/$f differ"
    n=$((n + 1))
  done <<< "$la"
  echo "   $n files identical"
}

# Starts the command after `--` in the background (stdout, stderr in $work/$1.out, .err), sends
# it SIGINT once DIR/.units (or one of its subfolders' .units, for a sweep) holds a unit file,
# and waits for it; $code is its exit code. $2: the output directory.
interrupt_after_a_unit() {
  local name=$1 dir=$2
  shift 3
  "$@" > "$work/$name.out" 2> "$work/$name.err" < /dev/null &
  local pid=$!
  for _ in $(seq 1 600); do
    if [ -n "$(find "$dir" -path '*/.units/*.cbor' 2> /dev/null | head -n 1)" ]; then break; fi
    kill -0 "$pid" 2> /dev/null || break
    sleep 0.05
  done
  kill -INT "$pid" 2> /dev/null || true
  set +e
  wait "$pid"
  code=$?
  set -e
  echo "-- $name: exit $code after SIGINT ($*)"
}

# tests/experiment's agent (the hand1d world with the fixture's estimator, each tick slowed
# down) and a small Wolpert experiment of 2 conditions × 4 units of 4 trials.
cat > "$work/agent.yaml" <<EOF
name: test_hand
seed: 5
ticks: {duration_s: 0.01}
plugins: ['$FIXTURE']
world:
  type: hand1d
modules:
  - name: sms
    type: test.hand_estimator
    params: {slow_us: 1500}
  - name: memory
    type: test.trial_counter
logging: {level: warn}
EOF
cat > "$work/tiny.yaml" <<EOF
name: tiny
agent: agent.yaml
seed: 3
plots: false
protocol:
  type: wolpert1995
  params: {movements: 16, units: 4, etas: [1.0, 0.6], max_duration_s: 0.6}
EOF
exp=(experiment "$work/tiny.yaml" --progress none)

case "$case_name" in
experiment)
  run whole -- "$LIDA" "${exp[@]}" --threads 2 --out "$work/whole"
  expect_code 0 whole
  [ ! -e "$work/whole/.units" ] || fail "a complete run left its .units folder"

  interrupt_after_a_unit part "$work/part" -- "$LIDA" "${exp[@]}" --threads 2 --out "$work/part"
  expect_code 130 part
  saved=$(find "$work/part/.units" -name '*.cbor' | wc -l)
  [ "$saved" -ge 1 ] && [ "$saved" -lt 8 ] || fail "$saved units saved, expected 1 to 7"
  out=$(cat "$work/part.out")
  expect_match "$out" "resume: $saved of 8 units are saved in $work/part/.units; the same command with --resume runs the other $((8 - saved))" "stdout"
  grep -q '"interrupted": true' "$work/part/summary.json" || fail "summary.json does not say interrupted"

  # Resumed on another number of threads: the rest runs, and the files are the uninterrupted run's.
  run resumed -- "$LIDA" "${exp[@]}" --threads 1 --out "$work/part" --resume
  expect_code 0 resumed
  same_tree "$work/part" "$work/whole"
  same_stdout=$(sed "s#$work/part/#DIR/#g" "$work/resumed.out")
  [ "$same_stdout" = "$(sed "s#$work/whole/#DIR/#g" "$work/whole.out")" ] || fail "stdout differs from the uninterrupted run's"

  # Resuming a complete run runs and writes nothing.
  before=$(cd "$work/part" && find . -type f -newer "$work/tiny.yaml" -printf '%p %T@\n' | sort)
  run again -- "$LIDA" "${exp[@]}" --out "$work/part" --resume
  expect_code 0 again
  [ "$(cat "$work/again.out")" = "experiment tiny: already complete in $work/part (--resume: no unit was run and no file was written)" ] ||
    fail "stdout: $(cat "$work/again.out")"
  after=$(cd "$work/part" && find . -type f -newer "$work/tiny.yaml" -printf '%p %T@\n' | sort)
  [ "$before" = "$after" ] || fail "a file was rewritten"
  same_tree "$work/part" "$work/whole"
  ;;

refused)
  interrupt_after_a_unit part "$work/part" -- "$LIDA" "${exp[@]}" --threads 2 --out "$work/part"
  expect_code 130 part
  cp -r "$work/part" "$work/kept"
  run other -- "$LIDA" "${exp[@]}" --out "$work/part" --resume --set protocol.params.max_duration_s=0.5
  expect_code 2 other
  line=$(grep -n '^    max_duration_s: 0.6$' "$work/part/effective_config.yaml" | cut -d: -f1 || true)
  [ -n "$line" ] || fail "no max_duration_s line in effective_config.yaml"
  expected="lida: configuration error:
  $work/part/effective_config.yaml:$line: --resume: the run in $work/part has another configuration: line $line is '    max_duration_s: 0.6' there and '    max_duration_s: 0.5' for this run; resume with the files and options it was started with, or choose another --out"
  [ "$(cat "$work/other.err")" = "$expected" ] || { diff <(echo "$expected") "$work/other.err" || true; fail "stderr"; }
  [ ! -s "$work/other.out" ] || fail "stdout: $(cat "$work/other.out")"
  same_tree "$work/part" "$work/kept"  # nothing was touched

  run nothing -- "$LIDA" "${exp[@]}" --out "$work/none" --resume
  expect_code 2 nothing
  expected="lida: configuration error:
  $work/none: --resume: nothing to resume: there is no effective_config.yaml (run without --resume to start)"
  [ "$(cat "$work/nothing.err")" = "$expected" ] || { diff <(echo "$expected") "$work/nothing.err" || true; fail "stderr"; }
  [ ! -e "$work/none" ] || fail "the output directory was made"
  ;;

failed)
  # With the force going NaN at tick 50, unit 0 (trials under 50 ticks) ends, unit 1 fails: the
  # run exits 1 keeping unit 0, and a resume runs from unit 1 and fails alike.
  sed 's/params: {slow_us: 1500}/params: {nan_at_tick: 50}/' "$work/agent.yaml" > "$work/nan.yaml"
  sed 's/^agent: agent.yaml$/agent: nan.yaml/; s/params: {movements: .*}$/params: {movements: 8, units: 8, etas: [1.0], max_duration_s: 0.6}/' \
    "$work/tiny.yaml" > "$work/failing.yaml"
  expected="lida: note: 1 of 8 units are saved in $work/out/.units; the same command with --resume runs the other 7
lida: error: condition 'eta=1', unit 1, trial 1: hand1d: the force command is not finite (nan N) at step 50"
  for attempt in first resumed; do
    extra=()
    [ "$attempt" = first ] || extra=(--resume)
    run "$attempt" -- "$LIDA" experiment "$work/failing.yaml" --progress none --out "$work/out" "${extra[@]}"
    expect_code 1 "$attempt"
    [ "$(cat "$work/$attempt.err")" = "$expected" ] || { diff <(echo "$expected") "$work/$attempt.err" || true; fail "stderr"; }
    [ "$(cd "$work/out" && find . -mindepth 1 | sort | tr '\n' ' ')" = "./.units ./.units/c0-u0.cbor ./effective_config.yaml " ] ||
      fail "files: $(cd "$work/out" && find . | tr '\n' ' ')"
  done
  ;;

outputs)
  # The interrupted run draws a "plot" (a shell script standing in for Python); resumed with
  # --no-plots, the partial plot must not stay beside the complete data.
  mkdir -p "$work/plots"
  printf '%s\n' 'echo "plot of $(($(wc -l < "$1/trials.csv") - 1)) trials" > "$1/drawn.png"' > "$work/plots/wolpert1995.py"
  sed 's/^plots: false$/plots: true/' "$work/tiny.yaml" > "$work/plotted.yaml"
  plotted=(experiment "$work/plotted.yaml" --progress none)
  run whole -- "$LIDA" "${plotted[@]}" --no-plots --out "$work/whole"
  expect_code 0 whole
  interrupt_after_a_unit part "$work/part" -- env LIDA_PLOTS_DIR="$work/plots" LIDA_PYTHON=/bin/sh \
    "$LIDA" "${plotted[@]}" --threads 2 --out "$work/part"
  expect_code 130 part
  [ -f "$work/part/drawn.png" ] || fail "the interrupted run drew no plot"
  run resumed -- "$LIDA" "${plotted[@]}" --no-plots --out "$work/part" --resume
  expect_code 0 resumed
  same_tree "$work/part" "$work/whole"
  ;;

sweep)
  cat > "$work/sweep.yaml" <<EOF
name: tiny-sweep
experiment: tiny.yaml
grid:
  agent.modules.sms.params.believed_mass: [0.6, 0.8, 1.0]
summary: [peak_bias_m, passed]
plot: false
EOF
  sw=(sweep "$work/sweep.yaml" --progress none)
  run whole -- "$LIDA" "${sw[@]}" --threads 2 --out "$work/whole"
  expect_code 0 whole
  # Interrupted in its second point: the first is complete, the second resumes, the third starts.
  "$LIDA" "${sw[@]}" --threads 2 --out "$work/part" > "$work/part.out" 2> "$work/part.err" < /dev/null &
  pid=$!
  for _ in $(seq 1 600); do
    if [ -n "$(find "$work/part/point-001/.units" -name '*.cbor' 2> /dev/null | head -n 1)" ]; then break; fi
    kill -0 "$pid" 2> /dev/null || break
    sleep 0.05
  done
  kill -INT "$pid" 2> /dev/null || true
  set +e
  wait "$pid"
  code=$?
  set -e
  echo "-- part: exit $code after SIGINT"
  expect_code 130 part
  out=$(cat "$work/part.out")
  expect_match "$out" "resume: the same command with --resume keeps the completed points and continues with point-001" "stdout"
  [ -d "$work/part/point-001/.units" ] || fail "point-001 has no .units folder"
  [ ! -e "$work/part/point-002" ] || fail "point-002 was started"

  run resumed -- "$LIDA" "${sw[@]}" --threads 1 --out "$work/part" --resume
  expect_code 0 resumed
  expect_match "$(cat "$work/resumed.out")" "point-000 \(agent.modules.sms.params.believed_mass=0.6\): complete before \(--resume\)" "stdout"
  same_tree "$work/part" "$work/whole"

  # A sweep with another grid is refused, naming the line of sweep.yaml.
  sed -i 's/1.0]/1.2]/' "$work/sweep.yaml"
  run other -- "$LIDA" "${sw[@]}" --out "$work/part" --resume
  expect_code 2 other
  expect_match "$(cat "$work/other.err")" "^lida: configuration error:
  $work/part/sweep.yaml:[0-9]+: --resume: the run in $work/part has another configuration: line [0-9]+ is '.*1\.0.*' there and '.*1\.2.*' for this run" "stderr"
  ;;

*)
  fail "unknown case $case_name"
  ;;
esac
echo "passed: $case_name"
[ -n "${KEEP:-}" ] || rm -rf "$work"
