#!/usr/bin/env bash
# Quick start 2: install what is needed, build, and run the whole test suite headless.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
export QT_QPA_PLATFORM=offscreen
ctest --test-dir build --output-on-failure -j "${JOBS:-$(nproc)}" --timeout 600
