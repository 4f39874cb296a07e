#!/usr/bin/env bash
# Regenerates rock26mm.xyzr bit-identically: a bimodal bed packed to 0.58 in a cylinder, carved
# with data/shapes/rock_1.stl scaled to a 23.5 mm envelope height (26.0 mm over sphere surfaces).
# Usage: data/clusters/regenerate.sh [BPMCAL_BINARY] [OUTPUT_DIR]   (run from the repository root)
set -euo pipefail
bpmcal="$(realpath "${1:-build/bpmcal}")"
out="$(realpath "${2:-$(dirname "$0")}")"
shapes="$(realpath "$(dirname "$0")/../shapes")"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cd "$work"
cp "$shapes/rock_1.stl" rock_1.stl
"$bpmcal" pack --container cylinder:0.03,0.034 --solid-fraction 0.58 --unit 0.85e-3 --seed 26 --output bed26.xyzr
"$bpmcal" cluster --packing bed26.xyzr --shape rock_1.stl --size 0.0235 --size-of height \
  --output-xyzr rock26mm.xyzr
# The calibration's coarse rocks (data/calibration/default.toml): the five shapes carved from one
# coarser bed, each scaled to a 30 mm equivalent diameter (~190 spheres).
"$bpmcal" pack --container cylinder:0.03,0.034 --solid-fraction 0.58 --unit 1.6e-3 --seed 26 --output bed16.xyzr
for i in 1 2 3 4 5; do
  cp "$shapes/rock_$i.stl" "rock_$i.stl"
  "$bpmcal" cluster --packing bed16.xyzr --shape "rock_$i.stl" --size 0.030 --size-of eqdiam \
    --output-xyzr "coarse_rock_$i.xyzr"
done
mkdir -p "$out"
cp rock26mm.xyzr "$out/rock26mm.xyzr"
cp coarse_rock_?.xyzr "$out/"
