#!/usr/bin/env bash
# Configures and builds the release tree in build/ (parallel, ccache when present).
# With CI=true it configures the `ci` preset instead: the same tree in build/, with
# SMA_WERROR=ON, so a warning in our code fails the build.
set -euo pipefail
cd "$(dirname "$0")/.."
JOBS=${JOBS:-$(nproc)}
# ccache keys paths relative to the checkout, so another clone (CI, a worktree) hits the same cache.
export CCACHE_BASEDIR="${CCACHE_BASEDIR:-$PWD}"
if [[ "${CI:-}" == "true" ]]; then
  cmake --preset ci "$@"
else
  cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release "$@"
fi
cmake --build build -j "$JOBS"
