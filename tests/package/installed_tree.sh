#!/usr/bin/env bash
# package.installed_tree (tests/package/CMakeLists.txt): BUILD SOURCE [PYTHON_INSTALL_DIR].
# An installed lida runs from any folder and from wherever its prefix is moved to, and reads
# nothing of the tree it was built from.
set -euo pipefail
build=$1 source=$2 python_dir=${3:-}

work=$(mktemp -d)  # outside the source and the build tree, which strace watches
trap 'rm -rf "$work"' EXIT
failed=0 passed=0
check() {  # check DESCRIPTION COMMAND...
  local what=$1
  shift
  if "$@" > "$work/out.txt" 2>&1; then
    passed=$((passed + 1))
  else
    echo "FAILED: $what" >&2
    sed 's/^/    /' "$work/out.txt" >&2
    failed=$((failed + 1))
  fi
}
# Runs a command (under strace when it is there) and fails when it looked at any path in the
# source or the build tree.
no_tree() {
  if ! command -v strace > /dev/null; then
    "$@"
    return
  fi
  strace -f -qq -e trace=%file -o "$work/strace.log" "$@"
  if grep -F -e "\"$source/" -e "\"$build/" "$work/strace.log"; then
    echo "looked into the source or the build tree"
    return 1
  fi
}

cmake --install "$build" --prefix "$work/prefix" > "$work/install.log"
mkdir -p "$work/elsewhere"
cd "$work/elsewhere"

python_demo() {  # python_demo PREFIX
  PYTHONPATH="$1/$python_dir" no_tree /usr/bin/python3 -B -c "import lida; assert lida.__file__.startswith('$1/'), \
lida.__file__; assert lida.Agent('$1/share/lida/config/agents/demo.yaml').run(20) == 20"
}

run_checks() {  # run_checks PREFIX
  local prefix=$1 lida=$1/bin/lida data=$1/share/lida
  local n=0
  while IFS= read -r f; do
    check "$prefix: lida validate $f" no_tree "$lida" validate "$f"
    n=$((n + 1))
  done < <(find "$data/config" -name '*.yaml' | sort)
  check "$prefix: config files were installed" test "$n" -gt 0
  check "$prefix: the lifting agent (the bundled URDF, in the world and the body schema)" \
    no_tree "$lida" run "$data/config/agents/lifting.yaml" --ticks 5
  check "$prefix: the demo plugin by name from lib/lida/plugins" \
    no_tree "$lida" run "$data/config/agents/plugin_demo.yaml" --ticks 20
  check "$prefix: a sweep's plot script from share/lida/plots" test -f "$data/plots/sweep.py"
  if [ -n "$python_dir" ]; then
    check "$prefix: the Python package runs the demo agent" python_demo "$prefix"
  fi
}

run_checks "$work/prefix"
# Moved elsewhere, the installation finds its files where it now is.
mv "$work/prefix" "$work/moved"
run_checks "$work/moved"

# Without the bundled youBot files, the world and the body schema say what is missing.
rm -rf "$work/moved/share/lida/youbot"
expect_error() {  # expect_error FILE TEXT
  local code=0
  "$work/moved/bin/lida" validate "$1" > "$work/err.txt" 2>&1 || code=$?
  cat "$work/err.txt"
  [ "$code" = 2 ] && grep -qF "$2" "$work/err.txt"
}
check "a missing bundled URDF is a configuration error naming the folder" expect_error \
  "$work/moved/share/lida/config/worlds/youbot.yaml" \
  "world.params.urdf: no URDF file 'youbot_arm.urdf' (tried $work/moved/share/lida/config/worlds/youbot_arm.urdf, youbot_arm.urdf; the bundled youBot files' folder $work/moved/share/lida/youbot is missing)"
check "the body schema's missing URDF too" expect_error "$work/moved/share/lida/config/agents/lifting.yaml" \
  "params.urdf: no URDF file 'youbot_arm.urdf' (tried $work/moved/share/lida/youbot/youbot_arm.urdf)"

echo "$passed passed, $failed failed"
[ "$failed" = 0 ]
