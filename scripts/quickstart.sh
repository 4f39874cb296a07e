#!/usr/bin/env bash
# Quick start, step 1: install what is missing, build Release, run the main job on shipped data.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$(nproc)" --target bpmcal
# The main job: calibrate the bond model against the shipped lab data set (README, "Main job").
# A second run continues the campaign from its store (nothing is simulated twice); a store made
# by another spec or program version is started over.
out=out/calibration
if [ -f "$out/campaign.sqlite" ]; then
  ./build/bpmcal calibrate data/spb/kallered-synthetic --out "$out" --resume ||
    ./build/bpmcal calibrate data/spb/kallered-synthetic --out "$out" --force
else
  ./build/bpmcal calibrate data/spb/kallered-synthetic --out "$out"
fi
