#!/usr/bin/env bash
# The tests of distributed experiment runs (tests/mpi/CMakeLists.txt registers one per case).
#   mpi_tests.sh CASE
# Environment: LIDA (the lida binary), LIDA_SOURCE_DIR, WORK (a scratch directory), and for
# the MPI cases FIXTURE (tests/experiment's fixture plugin), MPIEXEC, MPIEXEC_FLAGS.
set -euo pipefail

case_name=${1:?usage: mpi_tests.sh CASE}
mkdir -p "$WORK"
work=$(mktemp -d "$WORK/$case_name.XXXXXX")
read -r -a mpi_flags <<< "${MPIEXEC_FLAGS:-}"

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

# The text must contain the extended regular expression.
expect_match() {
  local text=$1 pattern=$2 what=$3
  if ! [[ $text =~ $pattern ]]; then
    printf '%s\n' "$text"
    fail "$what: no match for /$pattern/"
  fi
}

# Every file of the two directories has the same bytes, and they hold the same files.
same_files() {
  local a=$1 b=$2
  local la lb
  la=$(cd "$a" && ls -A)
  lb=$(cd "$b" && ls -A)
  [ "$la" = "$lb" ] || fail "$a and $b hold different files: [$la] vs [$lb]"
  [ -n "$la" ] || fail "$a is empty"
  local n=0
  while IFS= read -r f; do
    cmp "$a/$f" "$b/$f" || fail "$a/$f and $b/$f differ"
    n=$((n + 1))
  done <<< "$la"
  echo "   $n files identical: $(tr '\n' ' ' <<< "$la")"
}

# What rank 0 prints on stdout is what a single process prints (apart from the output
# directory), and no rank prints anything else.
same_stdout() {
  local mpi=$1 single=$2
  local a b
  a=$(sed "s#$work/$mpi/#DIR/#g" "$work/$mpi.out")
  b=$(sed "s#$work/$single/#DIR/#g" "$work/$single.out")
  [ "$a" = "$b" ] || { diff <(printf '%s\n' "$a") <(printf '%s\n' "$b") || true; fail "stdout of $mpi differs from $single"; }
}

# The agent and experiment files of tests/experiment (support.cpp): the hand1d world with the
# fixture's wrong-mass estimator. $1: the protocol's params, $2: the estimator's params.
write_tiny() {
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
    params: {$2}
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
  params: {$1}
EOF
}

mpirun_np() {
  local np=$1
  shift
  "$MPIEXEC" "${mpi_flags[@]}" -np "$np" "$@"
}

# The reduced paper run (files of config/ only, so that a build without the tests' fixture
# can run the case): 740 trials in 22 units, about 15 s on 2 ranks of 1 thread.
paper_reduced=("$LIDA_SOURCE_DIR/config/experiments/paper.yaml" --set protocol.params.blocks=2
               --set protocol.params.sequences=2 --progress lines --no-plots)

# The pid of the lida process of rank $2 among those whose command line contains $1 (Open MPI,
# PMIx: the rank is in its environment); "" when there is none.
rank_pid() {
  local pattern=$1 rank=$2 pid env_of
  for pid in $(pgrep -f -- "$pattern" || true); do
    [ "$(cat "/proc/$pid/comm" 2> /dev/null)" = lida ] || continue
    env_of=$(tr '\0' '\n' < "/proc/$pid/environ" 2> /dev/null || true)
    if [[ $env_of =~ (^|$'\n')(OMPI_COMM_WORLD_RANK|PMIX_RANK)=$rank($'\n'|$) ]]; then
      echo "$pid"
      return
    fi
  done
}

# Waits (at most 30 s) until the run whose command line contains $1 is going: rank $2's process
# exists and rank 0 printed its first progress line in $3. Prints rank $2's pid.
wait_going() {
  local pattern=$1 rank=$2 err=$3 pid=""
  for _ in $(seq 1 300); do
    [ -n "$pid" ] || pid=$(rank_pid "$pattern" "$rank")
    if [ -n "$pid" ] && grep -q '^progress: ' "$err" 2> /dev/null; then break; fi
    sleep 0.1
  done
  [ -n "$pid" ] || fail "rank $rank's process not found"
  grep -q '^progress: ' "$err" || fail "the run did not get going"
  echo "$pid"
}

# A rank's command: runs the command after $1 and writes its exit code to $1/RANK.
cat > "$work/rank.sh" <<'EOF'
codes=$1
shift
"$@"
code=$?
echo "$code" > "$codes/${OMPI_COMM_WORLD_RANK:-${PMIX_RANK:-unknown}}"
exit "$code"
EOF

case "$case_name" in
no-mpi)
  run nompi -- "$LIDA" experiment "$LIDA_SOURCE_DIR/config/experiments/wolpert1995.yaml" --out "$work/out" --mpi
  expect_code 2 nompi
  [ "$(cat "$work/nompi.err")" = "lida: --mpi needs a build with -DLIDA_WITH_MPI=ON" ] || fail "message: $(cat "$work/nompi.err")"
  [ ! -e "$work/out" ] || fail "an output directory was made"
  ;;

same-bytes)
  # The Wolpert hand (24 units over 3 conditions), plots included, and the paper's youBot
  # protocol with fewer blocks and sequences (14 units of different lengths).
  wolpert=("$LIDA_SOURCE_DIR/config/experiments/wolpert1995.yaml" --set protocol.params.movements=240 --progress none)
  run w-single -- "$LIDA" experiment "${wolpert[@]}" --threads 1 --out "$work/w-single"
  expect_code 0 w-single
  run w-np2 -- mpirun_np 2 "$LIDA" experiment "${wolpert[@]}" --mpi --threads 1 --out "$work/w-np2"
  expect_code 0 w-np2
  same_files "$work/w-np2" "$work/w-single"
  same_stdout w-np2 w-single
  run w-np3 -- mpirun_np 3 "$LIDA" experiment "${wolpert[@]}" --mpi --threads 2 --out "$work/w-np3"
  expect_code 0 w-np3
  same_files "$work/w-np3" "$work/w-single"
  same_stdout w-np3 w-single
  # --mpi without mpirun: a job of one rank.
  run w-alone -- "$LIDA" experiment "${wolpert[@]}" --mpi --threads 2 --out "$work/w-alone"
  expect_code 0 w-alone
  same_files "$work/w-alone" "$work/w-single"
  stderr=$(cat "$work/w-np3.err")
  if [[ $stderr =~ (^|$'\n')(lida|experiment|progress|finished) ]]; then
    printf '%s\n' "$stderr"
    fail "a rank printed on stderr"
  fi

  paper=("$LIDA_SOURCE_DIR/config/experiments/paper.yaml" --set protocol.params.blocks=2
         --set protocol.params.sequences=2 --progress none)
  run p-single -- "$LIDA" experiment "${paper[@]}" --threads 2 --out "$work/p-single"
  expect_code 0 p-single
  run p-np2 -- mpirun_np 2 "$LIDA" experiment "${paper[@]}" --mpi --threads 1 --out "$work/p-np2"
  expect_code 0 p-np2
  same_files "$work/p-np2" "$work/p-single"
  same_stdout p-np2 p-single
  ;;

fail-rank1)
  # Rank 0 runs slow healthy units (about 40 s of them on one worker); rank 1, started with one
  # more override, fails in the first trial of its first unit. Rank 0 must learn of it, stop
  # after its current trial, report rank 1's message and exit 1, and so must rank 1.
  write_tiny "movements: 128, units: 32, etas: [1.0]" "slow_us: 2000"
  args=(experiment "$work/tiny.yaml" --mpi --threads 1 --progress none --out "$work/out")
  start=$(date +%s)
  run fail -- "$MPIEXEC" "${mpi_flags[@]}" -np 1 "$LIDA" "${args[@]}" \
    : -np 1 "$LIDA" "${args[@]}" --set agent.modules.sms.params.nan_at_tick=3
  elapsed=$(( $(date +%s) - start ))
  expect_code 1 fail
  err=$(cat "$work/fail.err")
  expect_match "$err" "lida: error: rank 1: condition 'eta=1', unit [0-9]+, trial 1: hand1d: the force command is not finite \(nan N\) at step 3" "stderr"
  expect_match "$err" "lida: warning: rank 1 runs a different effective configuration than rank 0" "stderr"
  errors=$(grep -c "^lida: error:" <<< "$err" || true)
  [ "$errors" -eq 1 ] || fail "$errors error lines, expected 1"
  [ "$(cd "$work/out" && ls)" = "effective_config.yaml" ] || fail "result files were written: $(ls "$work/out")"
  [ "$elapsed" -lt 25 ] || fail "took $elapsed s: rank 0 did not stop its units"
  echo "   ended after $elapsed s"
  ;;

fail-all)
  write_tiny "movements: 8, units: 2" "nan_at_tick: 3"
  run fail -- mpirun_np 2 "$LIDA" experiment "$work/tiny.yaml" --mpi --threads 2 --progress none --out "$work/out"
  expect_code 1 fail
  err=$(cat "$work/fail.err")
  expect_match "$err" "lida: error: rank [01]: condition 'eta=[^']*', unit [0-9]+, trial 1: hand1d: the force command is not finite \(nan N\) at step 3" "stderr"
  errors=$(grep -c "^lida: error:" <<< "$err" || true)
  [ "$errors" -eq 1 ] || fail "$errors error lines, expected 1"
  [ "$(cd "$work/out" && ls)" = "effective_config.yaml" ] || fail "result files were written: $(ls "$work/out")"
  ;;

config-error)
  write_tiny "movements: 8, units: 3" ""
  run bad -- mpirun_np 2 "$LIDA" experiment "$work/tiny.yaml" --mpi --progress none --out "$work/out"
  expect_code 2 bad
  err=$(cat "$work/bad.err")
  expect_match "$err" "lida: configuration error" "stderr"
  reports=$(grep -c "^lida: configuration error" <<< "$err" || true)
  [ "$reports" -eq 1 ] || fail "the error was reported $reports times, expected once"
  [ ! -e "$work/out" ] || fail "an output directory was made"
  ;;

interrupt)
  # SIGINT to rank 0 alone (as a Ctrl-C under a scheduler that signals only the first task).
  write_tiny "movements: 128, units: 32, etas: [1.0]" "slow_us: 2000"
  "$MPIEXEC" "${mpi_flags[@]}" -np 2 "$LIDA" experiment "$work/tiny.yaml" --mpi --threads 1 --progress lines \
    --out "$work/out" > "$work/int.out" 2> "$work/int.err" < /dev/null &
  launcher=$!
  rank0=""
  for _ in $(seq 1 300); do
    for pid in $(pgrep -P "$launcher" || true); do
      env_of=$(tr '\0' '\n' < "/proc/$pid/environ" 2> /dev/null || true)
      if [[ $env_of =~ (^|$'\n')OMPI_COMM_WORLD_RANK=0($'\n'|$) ]]; then rank0=$pid; fi
    done
    if [ -n "$rank0" ] && [ -s "$work/int.err" ]; then break; fi
    sleep 0.1
  done
  [ -n "$rank0" ] || { kill "$launcher" || true; fail "rank 0's process not found"; }
  sleep 3  # some trials done on both ranks
  kill -INT "$rank0"
  set +e
  wait "$launcher"
  code=$?
  set -e
  echo "-- int: exit $code"
  expect_code 130 int
  grep -q '"interrupted": true' "$work/out/summary.json" || fail "summary.json does not say interrupted"
  out=$(cat "$work/int.out")
  expect_match "$out" "experiment tiny: [0-9]+/128 trials, 1 condition, 32 units \(interrupted" "stdout"
  rows=$(($(wc -l < "$work/out/trials.csv") - 1))
  [ "$rows" -gt 0 ] && [ "$rows" -lt 128 ] || fail "trials.csv has $rows rows"
  echo "   $rows trials kept"
  ;;

stopped-rank)
  # Rank 1 is stopped (SIGSTOP, as a hung node) once the run is going: rank 0 must take it for
  # lost within --rank-timeout (plus the time to end its current trial and write), keep the
  # completed trials as an interrupted run does, say why, and end the job with exit 1. Only
  # files of config/ are used, so that CI's MPI stage (no test build) runs this case too.
  limit=5
  paper=("$LIDA_SOURCE_DIR/config/experiments/paper.yaml" --set protocol.params.blocks=2
         --set protocol.params.sequences=2 --progress lines --no-plots)
  # `timeout`: whatever happens, the case ends.
  timeout -k 5 120 "$MPIEXEC" "${mpi_flags[@]}" -np 2 "$LIDA" experiment "${paper[@]}" --mpi --threads 1 \
    --rank-timeout "$limit" --out "$work/out" > "$work/stop.out" 2> "$work/stop.err" < /dev/null &
  launcher=$!
  # Rank 1: the process under the launcher whose environment says so (Open MPI, PMIx).
  rank1=""
  for _ in $(seq 1 300); do
    for pid in $(pgrep -f -- "--rank-timeout $limit --out $work/out" || true); do
      env_of=$(tr '\0' '\n' < "/proc/$pid/environ" 2> /dev/null || true)
      if [[ $env_of =~ (^|$'\n')(OMPI_COMM_WORLD_RANK|PMIX_RANK)=1($'\n'|$) ]]; then rank1=$pid; fi
    done
    # Going: rank 0 printed its first progress line, so both ranks have run trials.
    if [ -n "$rank1" ] && grep -q '^progress: ' "$work/stop.err"; then break; fi
    sleep 0.1
  done
  [ -n "$rank1" ] || { kill "$launcher" || true; fail "rank 1's process not found"; }
  grep -q '^progress: ' "$work/stop.err" || { kill "$launcher" || true; fail "the run did not get going"; }
  kill -STOP "$rank1"
  stopped=$(date +%s)
  set +e
  wait "$launcher"
  code=$?
  set -e
  elapsed=$(( $(date +%s) - stopped ))
  kill -KILL "$rank1" 2> /dev/null || true
  echo "-- stop: exit $code after $elapsed s"
  expect_code 1 stop
  err=$(cat "$work/stop.err")
  expect_match "$err" "(^|"$'\n'")lida: error: rank 1 sent nothing for $limit s \(stopped, hung or lost\); ending the job"$'\n' "stderr"
  [ "$elapsed" -le $((limit + 20)) ] || fail "ended $elapsed s after rank 1 was stopped (timeout $limit s)"
  out=$(cat "$work/stop.out")
  expect_match "$out" "experiment paper: [0-9]+/740 trials, 3 conditions, 22 units \(interrupted: the completed trials are kept\)" "stdout"
  summary=$(cat "$work/out/summary.json")
  expect_match "$summary" '"interrupted": true' "summary.json"
  expect_match "$summary" '"interrupted_reason": "rank 1 sent nothing for '"$limit"' s \(stopped, hung or lost\)"' "summary.json"
  rows=$(($(wc -l < "$work/out/trials.csv") - 1))
  [ "$rows" -gt 0 ] && [ "$rows" -lt 740 ] || fail "trials.csv has $rows rows"
  echo "   $rows trials kept"
  ;;

sigterm-one-rank)
  # SIGTERM to one rank alone (as `kill` or a scheduler that signals one task), rank 0 and then
  # rank 1: the other rank learns of the stop from it, and every rank exits 143 as the signalled
  # one does (130 is Ctrl-C's: the interrupt case), the completed trials kept.
  for target in 0 1; do
    out=$work/out-$target
    codes=$work/codes-$target
    mkdir -p "$codes"
    timeout -k 5 120 "$MPIEXEC" "${mpi_flags[@]}" -np 2 bash "$work/rank.sh" "$codes" \
      "$LIDA" experiment "${paper_reduced[@]}" --mpi --threads 1 --out "$out" \
      > "$work/term-$target.out" 2> "$work/term-$target.err" < /dev/null &
    launcher=$!
    pid=$(wait_going "--out $out" "$target" "$work/term-$target.err") || { kill "$launcher" || true; exit 1; }
    kill -TERM "$pid"
    set +e
    wait "$launcher"
    code=$?
    set -e
    echo "-- term-$target: exit $code (SIGTERM to rank $target)"
    for r in 0 1; do
      [ -f "$codes/$r" ] || { cat "$work/term-$target.err"; fail "rank $r did not exit by itself (SIGTERM to rank $target)"; }
      [ "$(cat "$codes/$r")" = 143 ] || { cat "$work/term-$target.err"; fail "rank $r exited $(cat "$codes/$r") after a SIGTERM to rank $target, expected 143"; }
    done
    expect_code 143 "term-$target"
    expect_match "$(cat "$work/term-$target.out")" \
      "experiment paper: [0-9]+/740 trials, 3 conditions, 22 units \(interrupted: the completed trials are kept\)" "stdout"
    grep -q '"interrupted": true' "$out/summary.json" || fail "summary.json does not say interrupted"
    rows=$(($(wc -l < "$out/trials.csv") - 1))
    [ "$rows" -gt 0 ] && [ "$rows" -lt 740 ] || fail "trials.csv has $rows rows"
    echo "   SIGTERM to rank $target: both ranks exited 143, $rows trials kept"
  done
  ;;

stopped-rank0)
  # Rank 0 is stopped (SIGSTOP) once the run is going: rank 1, which waits for its next unit,
  # must give up on it within --rank-timeout, say so, and end the job with exit 1 (the launcher
  # ends the stopped rank too). Rank 0 writes the files, so none is written; the units saved
  # before stay for --resume.
  limit=5
  timeout -k 5 120 "$MPIEXEC" "${mpi_flags[@]}" -np 2 "$LIDA" experiment "${paper_reduced[@]}" --mpi --threads 1 \
    --rank-timeout "$limit" --out "$work/out" > "$work/stop0.out" 2> "$work/stop0.err" < /dev/null &
  launcher=$!
  rank0=$(wait_going "--rank-timeout $limit --out $work/out" 0 "$work/stop0.err") || { kill "$launcher" || true; exit 1; }
  kill -STOP "$rank0"
  stopped=$(date +%s)
  set +e
  wait "$launcher"
  code=$?
  set -e
  elapsed=$(( $(date +%s) - stopped ))
  echo "-- stop0: exit $code after $elapsed s"
  gone=""
  for _ in $(seq 1 100); do
    kill -0 "$rank0" 2> /dev/null || { gone=yes; break; }
    sleep 0.1
  done
  [ -n "$gone" ] || { kill -KILL "$rank0" 2> /dev/null || true; fail "the stopped rank 0 was left running"; }
  expect_code 1 stop0
  err=$(cat "$work/stop0.err")
  expect_match "$err" "(^|"$'\n'")lida: error: rank 1: rank 0 sent nothing for $limit s \(stopped, hung or lost\); ending the job"$'\n' "stderr"
  [ "$elapsed" -le $((limit + 20)) ] || fail "ended $elapsed s after rank 0 was stopped (timeout $limit s)"
  [ ! -e "$work/out/summary.json" ] || fail "a summary was written"
  [ -d "$work/out/.units" ] || fail "no .units folder for --resume"
  ;;

init-timeout)
  # Rank 1 stops itself before it starts lida, so it never joins MPI_Init: rank 0's MPI_Init
  # would wait for it forever. Rank 0 must end within --rank-timeout with the reason, and the
  # launcher the job, with exit 1, before anything is written.
  limit=3
  args=(experiment "${paper_reduced[@]}" --mpi --threads 1 --rank-timeout "$limit" --out "$work/out")
  start=$(date +%s)
  run init -- timeout -k 5 60 "$MPIEXEC" "${mpi_flags[@]}" -np 1 "$LIDA" "${args[@]}" \
    : -np 1 bash -c 'kill -STOP $$; exec "$@"' rank1 "$LIDA" "${args[@]}"
  elapsed=$(( $(date +%s) - start ))
  echo "   ended after $elapsed s"
  expect_code 1 init
  expect_match "$(cat "$work/init.err")" "(^|"$'\n'")lida: error: rank 0: MPI_Init did not return within $limit s \(a rank of the job stopped, hung or lost before it joined; --rank-timeout\); ending this process"$'\n' "stderr"
  [ "$elapsed" -le $((limit + 20)) ] || fail "ended after $elapsed s (timeout $limit s)"
  [ ! -e "$work/out" ] || fail "an output directory was made"
  ;;

short-timeout)
  # --rank-timeout 1 on a sweep whose points and sweep.png are plotted: rank 0's writing and
  # plotting (over a second each with matplotlib) are not silence, since rank 0 keeps itself
  # alive meanwhile, and neither are the points' starts. The job completes, exit 0.
  run sweep -- timeout -k 5 120 "$MPIEXEC" "${mpi_flags[@]}" -np 2 "$LIDA" sweep \
    "$LIDA_SOURCE_DIR/config/sweeps/wolpert_mass.yaml" --mpi --threads 1 --rank-timeout 1 --progress none --out "$work/out"
  expect_code 0 sweep
  expect_match "$(cat "$work/sweep.out")" "sweep wolpert-believed-mass: 6/6 points"$'\n' "stdout"
  if grep -q "sent nothing" "$work/sweep.err"; then cat "$work/sweep.err"; fail "a rank was taken for silent"; fi
  [ "$(($(wc -l < "$work/out/sweep.csv") - 1))" -eq 6 ] || fail "sweep.csv does not have 6 rows"
  ;;

*)
  fail "unknown case $case_name"
  ;;
esac
echo "passed: $case_name"
[ -n "${KEEP:-}" ] || rm -rf "$work"
