#!/usr/bin/env bash
# Installs what lida needs on Debian 12, only what is missing. Idempotent; used by README and CI.
# Run as root (or with sudo available).
#   tools/setup.sh --main   what the main job (tools/run.sh) needs: the compiler, CMake, the
#                           libraries lida links, and Python with matplotlib for the plots
#   tools/setup.sh          all of that, and what the tests, the Python package and the viewer
#                           need, and the viewer's JavaScript libraries (npm ci in viewer/)
set -euo pipefail

main_only=false
case "${1:-}" in
  --main) main_only=true ;;
  "") ;;
  *) echo "usage: tools/setup.sh [--main]" >&2; exit 2 ;;
esac

packages=(
  build-essential cmake pkg-config
  libeigen3-dev libbullet-dev libyaml-cpp-dev libspdlog-dev libfmt-dev libcli11-dev
  liburdfdom-dev nlohmann-json3-dev
  libedit-dev  # the step prompt's line editing (BSD licence)
  libcpp-httplib-dev  # the live view's HTTP server (lida run --view)
  python3 python3-matplotlib  # the plots of an experiment
)
if ! $main_only; then
  packages+=(
    catch2 ccache strace python3-numpy
    # the lida Python package (python/, docs/python.md): pybind11, the headers, its tests and examples
    pybind11-dev python3-dev python3-pytest python3-pandas python3-scipy
    # the viewer page (viewer/, bundled with Node.js at build time) and its tests in a real browser
    nodejs chromium chromium-driver python3-selenium
  )
fi

missing=()
for p in "${packages[@]}"; do
  status=$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null || true)
  if [ "$status" != "install ok installed" ]; then
    missing+=("$p")
  fi
done

# npm comes with Debian's nodejs as a package of its own, and inside other builds of Node.js.
if ! $main_only && ! command -v npm > /dev/null; then missing+=(npm); fi

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages present"
else
  echo "setup: installing ${missing[*]}"
  SUDO=""
  if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

if $main_only; then exit 0; fi

# The viewer's JavaScript libraries, exactly as viewer/package-lock.json pins them. Skipped when
# viewer/node_modules holds that lock's install already (npm ci would delete and fetch them
# again, which fails offline).
viewer="$(cd "$(dirname "$0")/.." && pwd)/viewer"
if cmp -s "$viewer/package-lock.json" "$viewer/node_modules/.lida-installed-lock"; then
  echo "setup: viewer/node_modules up to date"
else
  echo "setup: npm ci in viewer/"
  (cd "$viewer" && npm ci --no-audit --no-fund --loglevel=error)
  cp "$viewer/package-lock.json" "$viewer/node_modules/.lida-installed-lock"
fi
