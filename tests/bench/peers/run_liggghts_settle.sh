#!/usr/bin/env bash
# Times LIGGGHTS 3.8 on the settle benchmark (see liggghts_settle.in); prints particle-steps/s,
# from its own loop time, the median of REPEAT runs. Needs Debian's `liggghts` package (not a build dependency).
# Usage: bash tests/bench/peers/run_liggghts_settle.sh [STEPS] [REPEAT]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../../.." && pwd)
steps=${1:-5000}
repeat=${2:-3}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# atom_style granular data line: id type diameter density x y z
awk 'BEGIN{n=0} {n++; l[n]=sprintf("%d 1 %.10e 2630 %s %s %s", n, 2*$4, $1, $2, $3)}
     END{print "LIGGGHTS data file: data/bench/settle_bed.xyzr\n"; print n " atoms"; print "1 atom types\n";
         print "-0.0605 0.0605 xlo xhi"; print "-0.0605 0.0605 ylo yhi"; print "-0.001 0.06 zlo zhi\n";
         print "Atoms\n"; for(i=1;i<=n;i++) print l[i]}' "$root/data/bench/settle_bed.xyzr" > "$work/settle.data"
cp "$here/liggghts_settle.in" "$work/"
cd "$work"
n=$(wc -l < "$root/data/bench/settle_bed.xyzr")
rates=()
for ((k = 0; k < repeat; k++)); do
  liggghts -var steps "$steps" -in liggghts_settle.in -log none -echo none > out.txt
  # LIGGGHTS's own "Loop time": the time stepping alone, as bpmcal's bench reports it.
  loop=$(awk '/^Loop time of/{print $4}' out.txt)
  rates+=("$(echo "$n * $steps / $loop" | bc -l)")
done
printf '%s\n' "${rates[@]}" | sort -g | awk -v n="$n" -v s="$steps" '{a[NR]=$1} END{printf "LIGGGHTS 3.8: %d spheres x %d steps, median of %d runs: %.3g particle-steps/s (one core)\n", n, s, NR, a[int((NR+1)/2)]}'
