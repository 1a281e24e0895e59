#!/usr/bin/env bash
# Installs every Debian 12 package SMA SelfSense needs to build, run and test.
# Everything comes from Debian's archive by name; nothing else is downloaded. When every package
# is installed already it says so and leaves apt alone (so scripts/run.sh starts at once the
# second time); --force runs apt-get anyway (e.g. to pull updates).
set -euo pipefail
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
PACKAGES=(
  cmake ninja-build g++ ccache pkg-config
  qt6-base-dev qt6-charts-dev qt6-serialport-dev qt6-svg-dev libqt6opengl6-dev
  libeigen3-dev libspdlog-dev libgtest-dev libgmock-dev libbenchmark-dev
  nlohmann-json3-dev libcli11-dev libboost-math1.81-dev
  xvfb xauth python3
  gcc-avr avr-libc arduino-core-avr simavr libsimavr-dev
)
if [[ "${1:-}" != "--force" ]]; then
  # One dpkg-query for all (a package it does not know is missing too).
  installed=$(dpkg-query -W -f='${Package} ${Status}\n' "${PACKAGES[@]}" 2> /dev/null | awk '/ install ok installed$/{print $1}' || true)
  missing=()
  for p in "${PACKAGES[@]}"; do grep -qx "$p" <<< "$installed" || missing+=("$p"); done
  if [[ ${#missing[@]} -eq 0 ]]; then
    echo "install-deps.sh: all ${#PACKAGES[@]} packages are installed (--force to run apt-get anyway)"
    exit 0
  fi
  echo "install-deps.sh: missing: ${missing[*]}"
fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends "${PACKAGES[@]}"
