#!/usr/bin/env bash
# Quick start 1: install what is needed, build, and run the app - the operator GUI (smasense) on
# the simulated rig. Extra arguments go to smasense (e.g. --start --speed 5; see --help).
# Without a display (SSH, CI) it runs the same session headless instead (smasense-cli run),
# recording into build/sessions/.
# A second start is instant: install-deps.sh leaves apt alone when every package is there, and an
# existing build/ is only brought up to date by ninja (a quarter second when nothing changed; it
# re-runs CMake itself when a CMakeLists.txt changed) instead of configured afresh by build.sh.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
if [[ -f build/build.ninja && -x build/app/smasense && -x build/app/smasense-cli ]]; then
  cmake --build build -j "${JOBS:-$(nproc)}" > build/run-sh-build.log || { cat build/run-sh-build.log >&2; exit 1; }
else
  bash scripts/build.sh
fi
if [[ -n "${DISPLAY:-}" || -n "${WAYLAND_DISPLAY:-}" ]]; then
  exec build/app/smasense --rig simulated "$@"
fi
echo "run.sh: no display (DISPLAY/WAYLAND_DISPLAY unset): running the session headless with smasense-cli run" >&2
mkdir -p build/sessions
exec build/app/smasense-cli run --rig simulated --waveform thesis-full --filter selfsense --speed 10 \
  --out "build/sessions/run-$(date +%Y%m%d-%H%M%S).csv" "$@"
