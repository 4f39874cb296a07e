#!/bin/sh
# Regenerates bed-lab/, the synthetic "lab" bed record of bed-example.toml: the small bed
# (bed-small.toml) run by `bpmcal bed` with the material it names (bed-lab-material.toml:
# sigma_c 3e8 Pa, kn 1e13 N/m3, contact shear modulus 3e10 Pa) and the mass scale the calibration's wave-speed rule gives that
# material. Only the lab-format files are kept (bedtests.toml, index.csv, curves/, products/,
# feeds/). A twin record: the same particles as the calibration's bed test.
# Usage: sh data/calibration/regenerate_bed_lab.sh [path/to/bpmcal]
set -eu
cd "$(dirname "$0")/../.."   # the repository root: the record's provenance names the spec relative to it
here=data/calibration
bin=${1:-build/bpmcal}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$bin" bed "$here/bed-small.toml" --out "$tmp/run" --quiet
rm -rf "$here/bed-lab"
mkdir -p "$here/bed-lab"
cp -r "$tmp/run/bedtests.toml" "$tmp/run/index.csv" "$tmp/run/curves" "$tmp/run/products" "$tmp/run/feeds" "$here/bed-lab/"
"$bin" bed --check "$here/bed-lab"
