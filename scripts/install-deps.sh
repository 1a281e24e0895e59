#!/usr/bin/env bash
# Installs every Debian 12 package SMA SelfSense needs to build, run and test.
# Everything comes from Debian's archive by name; nothing else is downloaded.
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
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends "${PACKAGES[@]}"
