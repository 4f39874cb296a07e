#!/usr/bin/env bash
# Regenerates rock26mm_coarse.xyzr bit-identically: the recipe of data/clusters/rock26mm.xyzr
# (a bimodal bed packed to 0.58 in a cylinder, carved with data/shapes/rock_1.stl scaled to a
# 23.5 mm envelope height) with a nominal fraction radius of 1.6 mm instead of 0.85 mm:
# 169 spheres instead of 1,131, a coarse meta-particle for small bed tests.
# Usage: data/bed/regenerate_coarse.sh [BPMCAL_BINARY] [OUTPUT_DIR]   (run from the repository root)
set -euo pipefail
bpmcal="$(realpath "${1:-build/bpmcal}")"
out="$(realpath "${2:-$(dirname "$0")}")"
shapes="$(realpath "$(dirname "$0")/../shapes")"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cd "$work"
cp "$shapes/rock_1.stl" rock_1.stl
"$bpmcal" pack --container cylinder:0.03,0.034 --solid-fraction 0.58 --unit 1.6e-3 --seed 26 --output bed.xyzr
"$bpmcal" cluster --packing bed.xyzr --shape rock_1.stl --size 0.0235 --size-of height \
  --output-xyzr rock26mm_coarse.xyzr
mkdir -p "$out"
cp rock26mm_coarse.xyzr "$out/rock26mm_coarse.xyzr"
