#!/usr/bin/env bash
# Checks lida's Debian package as a user meets it (docs/install.md): installs the .deb that
# `cpack -G DEB` made in a build folder with apt, runs a reduced paper experiment from another
# directory, builds a `lida new-plugin` project against the installed package and runs it,
# imports the Python package, then removes the package and checks that its files are gone.
# Every step prints its time; the first failing one stops the script, says which step failed
# and removes the package again. Run as root, with no other lida installed under /usr.
#
#   tools/deb_check.sh [BUILD_DIR]      (default: build)
set -Eeuo pipefail

build=${1:-build}
root=$(cd "$(dirname "$0")/.." && pwd)
[ -d "$build" ] || { echo "deb_check: no build folder $build" >&2; exit 2; }
build=$(cd "$build" && pwd)
if [ "$(id -u)" != 0 ]; then
  echo "deb_check: installing a package needs root" >&2
  exit 2
fi

step=""
step_start=0
script_start=$(date +%s%N)
installed=0
work=""

seconds_since() { awk -v a="$1" -v b="$(date +%s%N)" 'BEGIN { printf "%.1f", (b - a) / 1e9 }'; }
begin() {
  step=$1
  step_start=$(date +%s%N)
  echo "== deb_check: $step"
}
done_step() { echo "   ok: $step ($(seconds_since "$step_start") s)"; }
fail() {
  echo "deb_check: FAILED: $step: $*" >&2
  exit 1
}

# Runs a command under strace when it is there, and fails the step when the command (or a child,
# such as a plot script) looked at any path in the source tree or the build folder, even one that
# does not exist: the installed package must not depend on them.
traced() {
  if [ "$have_strace" = 0 ]; then
    "$@"
    return
  fi
  local log="$work/strace.log"
  strace -f -qq -e trace=%file -o "$log" "$@"
  if grep -F -e "\"$root/" -e "\"$build/" "$log" > "$work/strace-tree.log"; then
    head -n 5 "$work/strace-tree.log" >&2
    fail "$1 looked into $root or $build"
  fi
}
have_strace=0
command -v strace > /dev/null && have_strace=1

on_exit() {
  local code=$?
  if [ "$code" != 0 ]; then
    [ -n "$step" ] && echo "deb_check: FAILED in step '$step' (exit $code) after $(seconds_since "$step_start") s" >&2
    if [ "$installed" = 1 ]; then
      echo "deb_check: removing the package again" >&2
      apt-get purge -y -qq lida > /dev/null 2>&1 || echo "deb_check: apt-get purge -y lida failed too" >&2
    fi
  fi
  [ -n "$work" ] && rm -rf "$work"
  exit "$code"
}
trap on_exit EXIT

export DEBIAN_FRONTEND=noninteractive
# The checks use the installed package only: nothing from the environment points elsewhere.
unset PYTHONPATH LIDA_PLUGIN_PATH LIDA_PLOTS_DIR LIDA_PYTHON
work=$(mktemp -d /tmp/lida-deb-check.XXXXXX)
cd "$work"

begin "the package file"
version=$(sed -n 's/^CMAKE_PROJECT_VERSION:STATIC=//p' "$build/CMakeCache.txt" 2> /dev/null || true)
[ -n "$version" ] || fail "$build/CMakeCache.txt names no CMAKE_PROJECT_VERSION: is $build a configured lida build folder?"
deb="$build/lida_${version}_$(dpkg --print-architecture).deb"
[ -f "$deb" ] || fail "no $deb: make it first (cd $build && cpack -G DEB)"
depends=$(dpkg-deb -f "$deb" Depends)
echo "   $deb"
echo "   Depends: $depends"
grep -q "libc6" <<< "$depends" || fail "the Depends line has no libc6: dpkg-shlibdeps did not run"
if [ -e /usr/bin/lida ] && ! dpkg -S /usr/bin/lida > /dev/null 2>&1; then
  fail "/usr/bin/lida exists and belongs to no package: another lida is installed under /usr"
fi
done_step

begin "apt-get install $deb"
installed=1
if ! apt-get install -y -qq "$deb" > "$work/apt.log" 2>&1; then
  # A missing dependency may only be missing from apt's lists.
  echo "   apt-get install failed; updating the package lists and trying again"
  apt-get update -qq > /dev/null 2>&1 || true
  apt-get install -y -qq "$deb" > "$work/apt.log" 2>&1 || { tail -n 30 "$work/apt.log" >&2; fail "apt-get install failed"; }
fi
[ "$(dpkg-query -W -f='${Status}' lida 2> /dev/null)" = "install ok installed" ] || fail "dpkg does not list lida as installed"
for f in /usr/bin/lida /usr/lib/cmake/lida/lidaConfig.cmake /usr/share/lida/config/experiments/paper.yaml \
         /usr/share/lida/youbot/youbot_arm.urdf /usr/lib/python3/dist-packages/lida/__init__.py; do
  [ -f "$f" ] || fail "$f is missing after the install"
done
[ "$(command -v lida)" = /usr/bin/lida ] || fail "lida on PATH is $(command -v lida), not /usr/bin/lida"
done_step

begin "every shipped configuration file validates from $work"
n=0
while IFS= read -r f; do
  out=$(lida validate "$f" 2>&1) || { echo "$out" >&2; fail "lida validate $f"; }
  n=$((n + 1))
done < <(find /usr/share/lida/config -name '*.yaml' | sort)
[ "$n" -gt 0 ] || fail "no configuration files under /usr/share/lida/config"
echo "   $n files valid"
done_step

begin "the demo plugin from /usr/lib/lida/plugins"
out=$(traced lida run /usr/share/lida/config/agents/plugin_demo.yaml --ticks 50 2>&1) || { echo "$out" >&2; fail "lida run plugin_demo.yaml"; }
grep -q "^ran 50 ticks" <<< "$out" || { echo "$out" >&2; fail "plugin_demo.yaml did not run 50 ticks"; }
done_step

plot_flag=(--no-plots)
if /usr/bin/python3 -c "import matplotlib" 2> /dev/null; then plot_flag=(); fi
begin "a reduced paper experiment from $work (${plot_flag[*]:-with plots})"
[ "$have_strace" = 1 ] && echo "   under strace: no access to $root or $build"
traced lida experiment /usr/share/lida/config/experiments/paper.yaml --out "$work/paper" \
  --set protocol.params.blocks=2 --set protocol.params.sequences=2 --progress none "${plot_flag[@]}" \
  > "$work/paper.txt" 2>&1 || { tail -n 30 "$work/paper.txt" >&2; fail "lida experiment paper.yaml"; }
[ -s "$work/paper/summary.json" ] || fail "no $work/paper/summary.json"
if [ ${#plot_flag[@]} = 0 ]; then
  for png in fig2.png fig3.png; do
    [ -s "$work/paper/$png" ] || { tail -n 30 "$work/paper.txt" >&2; fail "no $png: the plot script did not draw"; }
  done
fi
echo "   $(ls "$work/paper" | tr '\n' ' ')"
done_step

begin "a lida new-plugin project built against the installed package and run"
lida new-plugin deb_counter --dir "$work/plugins" > /dev/null
(
  cd "$work/plugins/deb_counter"
  cmake -S . -B build > "$work/plugin-cmake.txt" 2>&1 || { cat "$work/plugin-cmake.txt" >&2; exit 1; }
  grep -q "lida" build/CMakeCache.txt
  lida_dir=$(sed -n 's/^lida_DIR:PATH=//p' build/CMakeCache.txt)
  [ "$lida_dir" = /usr/lib/cmake/lida ] || { echo "find_package(lida) found $lida_dir, not /usr/lib/cmake/lida" >&2; exit 1; }
  cmake --build build -j"$(nproc)" > "$work/plugin-build.txt" 2>&1 || { cat "$work/plugin-build.txt" >&2; exit 1; }
  lida validate deb_counter.yaml > /dev/null
  run=$(lida run deb_counter.yaml 2>&1)
  grep -q "\[info\] \[lida.counter\] \[tick 100 cycle 0\] run 10: count 10" <<< "$run" || { echo "$run" >&2; exit 1; }
  grep -q "^ran 100 ticks" <<< "$run" || { echo "$run" >&2; exit 1; }
) || fail "the plugin project did not configure, build or run as expected"
done_step

begin "import lida with /usr/bin/python3 from $work"
out=$(traced /usr/bin/python3 -c '
import lida, sys
assert lida.__file__ == "/usr/lib/python3/dist-packages/lida/__init__.py", lida.__file__
print(lida.Agent("/usr/share/lida/config/agents/demo.yaml").run(50))' 2>&1) || { echo "$out" >&2; fail "the Python package"; }
[ "$out" = 50 ] || fail "lida.Agent(demo.yaml).run(50) printed '$out', expected 50"
done_step

begin "apt-get remove lida"
apt-get remove -y -qq lida > "$work/apt.log" 2>&1 || { tail -n 30 "$work/apt.log" >&2; fail "apt-get remove failed"; }
installed=0
[ ! -e /usr/bin/lida ] || fail "/usr/bin/lida is still there"
for d in /usr/share/lida /usr/lib/lida /usr/lib/cmake/lida /usr/include/lida /usr/lib/python3/dist-packages/lida; do
  [ ! -e "$d" ] || fail "$d is still there after the removal"
done
# Removed, dpkg keeps the package's record (its maintainer scripts) until it is purged.
dpkg --purge lida > /dev/null 2>&1 || fail "dpkg --purge lida"
[ -z "$(dpkg-query -W -f='${Status}' lida 2> /dev/null)" ] || fail "dpkg still lists lida after the purge"
done_step

echo "== deb_check passed in $(seconds_since "$script_start") s"
