#!/usr/bin/env bash
# Quick start, step 1: install what is missing, build Release, run the main job on shipped data.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$(nproc)" --target bpmcal
# The main job. Until the calibration loop lands this is the settling benchmark (issue 2).
./build/bpmcal bench settle --particles data/bench/settle_bed.xyzr
