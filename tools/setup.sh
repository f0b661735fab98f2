#!/usr/bin/env bash
# Installs what lida needs on Debian 12, only what is missing. Idempotent; used by README
# and CI. Run as root (or with sudo available).
set -euo pipefail

packages=(
  build-essential cmake pkg-config
  libeigen3-dev libbullet-dev libyaml-cpp-dev libspdlog-dev libfmt-dev catch2 libcli11-dev
  liburdfdom-dev nlohmann-json3-dev
  python3 python3-matplotlib python3-numpy
  libedit-dev  # the step prompt's line editing (BSD licence)
)

missing=()
for p in "${packages[@]}"; do
  status=$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null || true)
  if [ "$status" != "install ok installed" ]; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages present"
  exit 0
fi

echo "setup: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
