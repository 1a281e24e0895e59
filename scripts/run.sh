#!/usr/bin/env bash
# Quick start 1: install what is needed, build, and run the main job on the simulated rig.
# Until the operator GUI lands this is the headless full-transformation scenario
# (thesis Fig. 3.6/3.7) with its summary; the recording goes to build/thesis-full.csv.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
exec build/app/smasense-cli simulate --params thesis-table-3.1 --system spring --waveform thesis-full \
  --out build/thesis-full.csv "$@"
