#!/usr/bin/env bash
# README command (1): install what is missing, build (release), and run the
# main job: the paper's 5-vehicle worst case (high density, congestion
# control, 175 m) through the channel emulator, then the best case, and
# print both reports. Results in out/worst and out/best.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
scripts/setup.sh
cmake --preset release >/dev/null
cmake --build --preset release --target platoon channel-emulator vehicle-agent
for case in worst best; do
  build/release/bin/platoon run "scenarios/$case.textproto" --out "out/$case" "$@"
done
