#!/usr/bin/env bash
# The full twin experiment of issue 6 (a benchmark, not a ctest case: about 5 minutes on 2 cores).
#
# 1. "Lab" records at known parameters: the shipped calibrated material (data/materials/
#    kallered-synthetic-bpm.toml: its pruned templates, resting poses, protocol and mass scale)
#    runs 116 virtual SPB tests, as many as the lab set, at heights drawn from the lab set, with
#    another batch seed than the calibration's, so the calibration sees other rocks, sizes and
#    poses than the records were made from.
# 2. The main job's spec (data/calibration/default.toml, only the data set changed) calibrates
#    those records back (TESTS and STIFFNESS below change its plan and targets).
# 3. The table: each parameter's truth, its recovered value, the calibration's standard error,
#    the error in per cent and in standard errors, and in the total error that adds the spread
#    the fixed parameters' ranges put on each active value (the calibration's fixed_range_error:
#    a parameter the screening fixed at its centre may sit anywhere in its range, and the active
#    ones trade with it). The issue asks the identifiable parameters back within 10 %.
#
# Usage: bash tests/bench/twin_calibration.sh [BPMCAL_BINARY] [OUT_DIR] [LAB_SEED]   (from anywhere;
#        LAB_SEED: the batch seed of the "lab" records, default 4242; SPEC=FILE in the environment:
#        another spec than data/calibration/default.toml, kept in data/calibration/ so that its
#        "../" paths resolve the same; TESTS=N: N virtual tests per parameter set instead of
#        the spec's; STIFFNESS=W: the median secant stiffness as one more target, of weight W.
#        LIBRARY=DIR: the truth is DIR's kallered-synthetic-bpm record instead of the shipped one;
#        FIX_INACTIVE=1: the parameters the material's calibration fixed by screening are fixed
#        at their true values, the others calibrated. MIN_EFFECT=X: the screening's threshold
#        (0 with FIX_INACTIVE=1: the material's active parameters all fitted). LAB=N: N "lab"
#        records instead of the lab set's 116 (how the recovery improves with more data).
#        TABLE_ONLY=1: print the table and verdict of the finished run in OUT_DIR again.
#        FIX=a,b: parameters a and b fixed at their true values as well (known from elsewhere).
#        docs/validation.md, "Twins", has the runs)
#
# Verdict (the last line; exit status 2 when it fails): an active parameter whose total error
# (the standard error and the fixed-range spread together) puts its 95 % interval within
# +-10 % (1.96 total / value <= 0.10) is identifiable to 10 % by the calibration's own account,
# and must come back within 10 % of the truth; every other active parameter must lie within two
# of its total errors of the truth (else the calibration understated its uncertainty). A value
# at an end of its range counts as the latter (a bound, not an estimate).
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
bin=$(realpath "${1:-$root/build/bpmcal}")
out=$(realpath -m "${2:-$root/out/twin}")
library="$(realpath "${LIBRARY:-$root/data/materials}")"  # LIBRARY=DIR: another truth of that name
seed="${3:-4242}"
mkdir -p "$out"

if [ -z "${TABLE_ONLY:-}" ]; then  # TABLE_ONLY=1: only the table and verdict of a finished OUT_DIR
# Truth: the material record's [parameters] values (name = value lines of its calibrated set).
"$bin" library show kallered-synthetic-bpm --library "$library" > "$out/truth.txt"

lab_tests="${LAB:-116}"
echo "1/2: $lab_tests 'lab' records from the material (batch seed $seed)"
"$bin" spb --material kallered-synthetic-bpm --library "$library" --tests "$lab_tests" --seed "$seed" \
  --heights-from "$root/data/spb/kallered-synthetic" --out "$out/lab" --force --quiet

# The default spec with the twin records as its data set; its other paths made absolute.
sed -e "s|^dataset = .*|dataset = \"$out/lab\"|" -e "s|\"\.\./|\"$root/data/|g" \
    -e "s|^base = \"base.toml\"|base = \"$root/data/calibration/base.toml\"|" \
    -e "s|^name = .*|name = \"twin\"|" \
    "${SPEC:-$root/data/calibration/default.toml}" > "$out/spec.toml"
if [ -n "${FIX_INACTIVE:-}" ]; then
  # The parameters the material's own calibration fixed by screening (standard error "unknown")
  # are fixed at their true values: the twin then asks only whether the parameters the data
  # identified come back, without the re-screening choosing others to compensate.
  awk '/^## Calibrated parameters/ { on = 1; next } /^## / { on = 0 }
       on && split($0, c, "|") >= 5 { gsub(/ /, "", c[2]); gsub(/ /, "", c[3]); gsub(/ /, "", c[4]);
                                      if (c[4] == "unknown") print c[2], c[3] }' "$out/truth.txt" |
  while read -r name value; do
    grep -q "^$name = {" "$out/spec.toml" || { echo "the spec has no parameter $name" >&2; exit 1; }
    sed -i "s|^$name = {[^}]*}|$name = { value = $value }|" "$out/spec.toml"
  done
fi
if [ -n "${FIX:-}" ]; then
  # FIX=a,b: these parameters are fixed at their true values too (known from elsewhere).
  for name in ${FIX//,/ }; do
    value=$(awk -v n="$name" '/^## Calibrated parameters/ { on = 1; next } /^## / { on = 0 }
            on && split($0, c, "|") >= 5 { gsub(/ /, "", c[2]); gsub(/ /, "", c[3]); if (c[2] == n) print c[3] }' "$out/truth.txt")
    [ -n "$value" ] || { echo "the truth has no parameter $name" >&2; exit 1; }
    grep -q "^$name = {" "$out/spec.toml" || { echo "the spec has no parameter $name" >&2; exit 1; }
    sed -i "s|^$name = {[^}]*}|$name = { value = $value }|" "$out/spec.toml"
  done
fi
if [ -n "${MIN_EFFECT:-}" ]; then
  # MIN_EFFECT=0 with FIX_INACTIVE=1: every parameter the material's calibration identified is
  # fitted, whatever this screening's verdict (the fit stages' twin, without model selection).
  sed -i "s|^min_effect = [0-9.e+-]*|min_effect = $MIN_EFFECT|" "$out/spec.toml"
  grep -q "^min_effect = $MIN_EFFECT\b" "$out/spec.toml" || { echo "could not set min_effect = $MIN_EFFECT in the spec" >&2; exit 1; }
fi
if [ -n "${TESTS:-}" ]; then
  sed -i "s|^tests = [0-9]*|tests = $TESTS|" "$out/spec.toml"
  grep -q "^tests = $TESTS\b" "$out/spec.toml" || { echo "could not set tests = $TESTS in the spec" >&2; exit 1; }
fi
if [ -n "${STIFFNESS:-}" ]; then
  grep -q '^median_stiffness' "$out/spec.toml" && { echo "the spec already weighs median_stiffness" >&2; exit 1; }
  # after the last target of the shipped spec's table (the objective sums in the order measured)
  anchor='^strength_distance'
  grep -q "$anchor" "$out/spec.toml" || anchor='^\[targets\]'
  sed -i "/$anchor/a median_stiffness = $STIFFNESS" "$out/spec.toml"
fi

echo "2/2: calibrating them back with $out/spec.toml"
"$bin" calibrate --spec "$out/spec.toml" --out "$out/calibration" --no-best --force > "$out/calibrate.log" 2>&1 \
  || { tail -5 "$out/calibrate.log"; exit 1; }
fi
sed -n '/^Calibrated/,/^  mass scale/p' "$out/calibrate.log"

# Recovered values and standard errors from the calibration's table; truth from the record's
# "Calibrated parameters" table (| name | value | standard error | unit |).
echo
printf '%-18s %12s %12s %10s %8s %8s %10s %9s\n' parameter truth recovered "std err" "error" "err/se" "fixed rng" "err/total"
awk -v truth="$out/truth.txt" '
  BEGIN {
    while ((getline l < truth) > 0) {
      if (l ~ /^## Calibrated parameters/) { in_t = 1; continue }
      if (l ~ /^## /) in_t = 0
      if (in_t && split(l, c, "|") >= 5) { gsub(/ /, "", c[2]); gsub(/ /, "", c[3]); if (c[3] ~ /^[-0-9.eE+]+$/) t[c[2]] = c[3] }
    }
  }
  /^  parameter/ { on = 1; next }
  /^  mass scale/ || /^  the active values/ || /^  note:/ { on = 0 }
  on && ($1 in t) {
    # columns: name value unit std_error fixed_ranges screening...; total: both errors together
    name = $1; val = $2; se = $4; fr = $5
    err = 100 * (val - t[name]) / t[name]
    if (se == "-") printf "%-18s %12.4g %12.4g %10s %7.1f%% %8s %10s %9s  fixed\n", name, t[name], val, "-", err, "-", "-", "-"
    else {
      tot = (fr == "-") ? se : sqrt(se * se + fr * fr)
      printf "%-18s %12.4g %12.4g %10.2g %7.1f%% %8.2f %10s %9.2f  active\n", name, t[name], val, se, err, (val - t[name]) / se, fr, (val - t[name]) / tot
      rel = 1.96 * tot / (val < 0 ? -val : val)
      aerr = err < 0 ? -err : err
      z = (val - t[name]) / tot; z = z < 0 ? -z : z
      # a value at the end of its range is a bound: its standard error assumes it could move on
      if (rel <= 0.10 && $0 !~ /end of its range/) {
        ++n_id
        if (aerr > 10) { ++n_fail; ++n_miss; why = why sprintf("; %s is identifiable to 10 %% (95 %% within %.1f %%) but missed by %.1f %%", name, 100 * rel, err) }
      } else {
        ++n_other
        others = others sprintf(" %s (95 %% within %.0f %%)", name, 100 * rel)
        if (z > 2) { ++n_fail; why = why sprintf("; %s missed by %.1f total errors", name, (val - t[name]) / tot) }
      }
    }
  }
  # "  ridge: A and B (correlation R): the data fix A x B^E = V within S %, ...": the combination
  # the calibration says the data fix, against the same combination of the truths.
  /^  ridge:/ {
    a = $2; b = $4; e = ""; v = ""; rs = ""
    for (i = 1; i <= NF; ++i) {
      if ($i ~ /\^/) { split($i, q, "^"); e = q[2] }
      if ($i == "=") v = $(i + 1)
      if ($i == "within" && rs == "") rs = $(i + 1)
    }
    if ((a in t) && (b in t) && e != "") {
      tv = t[a] * t[b] ^ e
      ridge[++nr] = sprintf("%-40s %12.4g %12.4g %7.1f%% %8s%%", a " x " b "^" e, tv, v, 100 * (v / tv - 1), rs)
    }
  }
  END {
    if (nr > 0) {
      printf "\n%-40s %12s %12s %8s %9s\n", "ridge (the combination the data fix)", "truth", "recovered", "error", "rel se"
      for (i = 1; i <= nr; ++i) print ridge[i]
    }
    printf "\ntwin verdict: %s: %d active parameter(s) identifiable to 10 %%, recovered within 10 %%: %d;", \
           n_fail ? "FAIL" : "PASS", n_id + 0, n_id - n_miss
    printf " %d not identifiable to 10 %%%s, within two total errors: %s%s\n", n_other + 0, \
           n_other ? ":" others : "", n_fail ? "not all" : "all", why
    exit n_fail ? 2 : 0
  }
  ' "$out/calibrate.log"

