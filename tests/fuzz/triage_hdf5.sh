#!/bin/bash
# Sorts the artifacts of fuzz_hdf5_bundle and fuzz_cluster_h5 (README.md, "The HDF5 targets").
# Those targets read in process, where the product reads in a forked child, so libhdf5's own
# defects on damaged files (a segfault, a heap overflow, an endless loop) end them as crashes and
# timeouts. An artifact is "contained" when both:
#   1. replayed in process, the first frame of its report outside the sanitizer and libFuzzer
#      runtime, the allocator and libc is in libhdf5 (no bpmcal frame above libhdf5's); and
#   2. replayed through the product's forked reader (BPMCAL_FUZZ_HDF5_FORK=1), the parser refuses
#      it through the input-error channel (the target returns; rc 0);
#      or, for an out-of-memory artifact, the allocation is made inside H5Fopen: libhdf5 sizes a
#      metadata cache entry by the damaged superblock (2 to 21 GB seen) before any bpmcal check can
#      run, in the product too; there glibc maps it lazily and the open fails in ~0.1 s and ~20 MB.
#      Replayed with -malloc_limit_mb=1024 -rss_limit_mb=4096, so that the allocation's own stack
#      is reported (under ASan the resident size can pass 2 GB before the largest request).
# Anything else is a finding. Usage: triage_hdf5.sh FUZZ_BINARY ARTIFACT...; prints one line per
# artifact; exit status 1 when any is a finding. TRIAGE_TIMEOUT_S (default 10): the replay's -timeout.
set -u
bin=$1
shift
timeout_s=${TRIAGE_TIMEOUT_S:-10}
findings=0
for a in "$@"; do
  log=$(mktemp)
  limits=(-rss_limit_mb=2048)
  case $(basename "$a") in *oom-*) limits=(-rss_limit_mb=4096 -malloc_limit_mb=1024) ;; esac
  "$bin" -timeout="$timeout_s" "${limits[@]}" "$a" >"$log" 2>&1
  replay_rc=$?
  # The first decisive frame after the first ERROR/runtime-error line: "libhdf5", "bpmcal FUNC", or "none".
  # Runtime frames (the sanitizers' interceptors, libFuzzer, the allocator) carry no source line,
  # only "(BINARY+0xOFFSET)"; bpmcal's carry an absolute source path and line; libc's a relative one.
  top=$(awk '
    /ERROR:|runtime error:/ { inreport = 1 }
    inreport && /^ *#[0-9]+ 0x/ {
      func_name = ""
      if (match($0, / in [^ ]+/)) func_name = substr($0, RSTART + 4, RLENGTH - 4)
      if ($0 ~ /\([^)]*libhdf5[^)]*\)/) { print "libhdf5 " (func_name == "" ? "(no symbol)" : func_name); exit }
      if ($0 ~ / \/[^ ]+:[0-9]+/) { print "bpmcal " func_name; exit }
    }' "$log")
[ -n "$top" ] || top="none"
  BPMCAL_FUZZ_HDF5_FORK=1 "$bin" "$a" >/dev/null 2>&1
  forked_rc=$?
  why="the product's child refuses it"
  # An out-of-memory report with H5Fopen below the allocation, and no bpmcal frame above it.
  if grep -q 'libFuzzer: out-of-memory (malloc(' "$log" &&
     awk '/out-of-memory/ {r = 1} r && / in bpmcal::/ {exit 1} r && / in H5Fopen / {found = 1; exit 0} END {exit !found}' "$log"; then
    forked_rc=0
    top="libhdf5 H5Fopen"
    why="an allocation sized by the damaged superblock, which the product survives"
  fi
  if [ "$replay_rc" -ne 0 ] && [ "${top%% *}" = libhdf5 ] && [ "$forked_rc" -eq 0 ]; then
    echo "contained (libhdf5 defect, top frame ${top#libhdf5 }; $why): $a"
  elif [ "$replay_rc" -eq 0 ]; then
    echo "FINDING (does not reproduce alone in process; forked replay rc $forked_rc): $a"
    findings=1
  else
    echo "FINDING (in-process rc $replay_rc, top frame: $top; forked replay rc $forked_rc): $a"
    sed -n '/ERROR:\|runtime error:/,/^$/p' "$log" | head -n 20
    findings=1
  fi
  rm -f "$log"
done
exit "$findings"
