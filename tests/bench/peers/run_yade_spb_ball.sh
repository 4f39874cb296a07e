#!/usr/bin/env bash
# Times Yade 2023.02a on SPB benchmark case (b) (see yade_spb_ball.py); prints particle-steps/s of
# the time stepping, the median of REPEAT runs, one core. Needs Debian's `yade` package (not a build
# dependency). DT defaults to the step `bpmcal bench spb --case ball` reports for this cluster.
# Usage: bash tests/bench/peers/run_yade_spb_ball.sh [STEPS] [REPEAT] [DT]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../../.." && pwd)
steps=${1:-20000}
repeat=${2:-3}
dt=${3:-5.49e-7}
rates=()
for ((k = 0; k < repeat; k++)); do
  line=$(BALL="$root/data/bench/spb_ball_40mm.xyzr" STEPS="$steps" DT="$dt" OMP_NUM_THREADS=1 \
         yade -j1 -n -x "$here/yade_spb_ball.py" 2>/dev/null | grep '^yade:')
  echo "  $line"
  rates+=("$(echo "$line" | awk '{print $(NF-1)}')")
done
printf '%s\n' "${rates[@]}" | sort -g | awk '{a[NR]=$1} END{printf "Yade 2023.02a: median of %d runs: %.4g particle-steps/s (one core)\n", NR, a[int((NR+1)/2)]}'
