#!/usr/bin/env bash
# package.deb_contents (tests/package/CMakeLists.txt): BUILD SOURCE VERSION.
set -euo pipefail
build=$1 source=$2 version=$3

if ! command -v dpkg-deb > /dev/null; then
  echo "dpkg-deb is not installed: the Debian package cannot be inspected here"
  exit 77
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failed=0 passed=0
check() {  # check DESCRIPTION COMMAND...
  local what=$1
  shift
  if "$@"; then
    passed=$((passed + 1))
  else
    echo "FAILED: $what" >&2
    failed=$((failed + 1))
  fi
}

if ! cpack -G DEB --config "$build/CPackConfig.cmake" -B "$work" > "$work/cpack.log" 2>&1; then
  cat "$work/cpack.log" >&2
  echo "FAILED: cpack -G DEB" >&2
  exit 1
fi
deb="$work/lida_${version}_$(dpkg --print-architecture).deb"
if [ ! -f "$deb" ]; then
  echo "FAILED: cpack made no $deb; it made: $(ls "$work")" >&2
  exit 1
fi
files=$(dpkg-deb -c "$deb" | awk '{print $6}' | sed 's|^\./|/|')
has() { grep -qxF "$1" <<< "$files"; }

for f in /usr/bin/lida /usr/lib/liblida.so /usr/lib/liblida_experiment.so \
         /usr/lib/lida/plugins/libdemo_pilot.so /usr/lib/lida/plugins/libdemo_eta.so \
         /usr/lib/cmake/lida/lidaConfig.cmake /usr/lib/cmake/lida/lidaConfigVersion.cmake \
         /usr/lib/cmake/lida/lidaTargets.cmake /usr/lib/cmake/lida/LidaPlugin.cmake \
         /usr/include/lida/agent.hpp /usr/include/lida/plugin.hpp /usr/include/lida/bundled_files.hpp \
         /usr/share/lida/youbot/youbot_arm.urdf /usr/share/lida/youbot/plot_pose.py \
         /usr/share/lida/plots/dong2015.py /usr/share/lida/plots/wolpert1995.py /usr/share/lida/plots/sweep.py \
         /usr/share/doc/lida/copyright; do
  check "the package holds $f" has "$f"
done
# Every shipped configuration file, at its place under share/lida/config.
while IFS= read -r f; do
  check "the package holds /usr/share/lida/$f" has "/usr/share/lida/$f"
done < <(cd "$source" && find config -name '*.yaml' | sort)
check "the package holds the paper" has /usr/share/lida/config/experiments/paper.yaml
if grep -q '^LIDA_PYTHON:BOOL=ON' "$build/CMakeCache.txt"; then
  check "the Python package is in /usr/lib/python3/dist-packages/lida" has /usr/lib/python3/dist-packages/lida/__init__.py
  check "the extension is in /usr/lib/python3/dist-packages/lida" \
    grep -qE '^/usr/lib/python3/dist-packages/lida/_lida\.cpython-[0-9]+-.*\.so$' <<< "$files"
  check "no other copy of the Python package" bash -c '! grep -E "/lida/__init__\.py$" <<< "$1" | grep -vqx /usr/lib/python3/dist-packages/lida/__init__.py' _ "$files"
fi
check "every file lies under /usr, none under /usr/local" bash -c '! grep -vE "^/(usr/.*)?$" <<< "$1" && ! grep -q "^/usr/local" <<< "$1"' _ "$files"

depends=$(dpkg-deb -f "$deb" Depends)
recommends=$(dpkg-deb -f "$deb" Recommends)
echo "Depends: $depends"
echo "Recommends: $recommends"
for p in libbullet libc6 libstdc++6 libyaml-cpp libspdlog liburdfdom python3 python3-numpy python3-matplotlib; do
  check "Depends names $p" grep -q "\\b$p" <<< "$depends"
done
for p in libyaml-cpp-dev libspdlog-dev libfmt-dev nlohmann-json3-dev libeigen3-dev cmake; do
  check "Recommends names $p" grep -q "\\b$p\\b" <<< "$recommends"
done
check "the package is named lida, version $version" test "$(dpkg-deb -f "$deb" Package Version | tr '\n' ' ')" = "Package: lida Version: $version "
check "prerm removes the Python bytecode" bash -c 'dpkg-deb --ctrl-tarfile "$1" | tar -xO ./prerm | grep -q "dist-packages/lida/__pycache__"' _ "$deb"

echo "$passed passed, $failed failed"
[ "$failed" = 0 ]
