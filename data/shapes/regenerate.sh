#!/usr/bin/env bash
# Regenerates rock_1.stl .. rock_5.stl bit-identically.
# Usage: data/shapes/regenerate.sh [BPMCAL_BINARY] [OUTPUT_DIR]
# (defaults: build/bpmcal and this folder). The test suite runs it into a temporary folder and
# compares the bytes with the shipped files.
set -euo pipefail
bpmcal="${1:-build/bpmcal}"
out="${2:-$(dirname "$0")}"
mkdir -p "$out"
#      seed elongation flatness facets
rocks=("1 0.80 0.75 14"
       "2 0.70 0.60 12"
       "3 0.90 0.80 18"
       "4 0.60 0.70 10"
       "5 0.75 0.50 16")
for r in "${rocks[@]}"; do
  read -r seed elong flat facets <<<"$r"
  "$bpmcal" shape --rock --seed "$seed" --elongation "$elong" --flatness "$flat" --facets "$facets" \
    --max-cut 0.25 --subdivision 4 --output "$out/rock_$seed.stl" >/dev/null
done
