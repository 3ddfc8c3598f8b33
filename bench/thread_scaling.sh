#!/usr/bin/env bash
# Threads inside one job (issue 13): the study's largest bed (full-size drum, configuration C,
# bi-disperse, ~30 000 beads) filled and settled once, then 0.5 s of its rotation at 8 rpm from
# that same state on 1 and 2 threads (the machine's cores here) and on 3 (more threads than
# cores, to show it degrades gracefully). Prints rate, speed-up, efficiency, peak RSS and a hash
# of each final state; exits 1 if the states differ or the 2-thread efficiency is below 0.85.
#
# usage: bench/thread_scaling.sh [JOB.json] [--threads LIST] [--rotate SECONDS]
# About 6 minutes on 2 cores. Needs the Release build (scripts/setup.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
job=bench/jobs/full_bi_C.json
if [[ $# -gt 0 && "$1" != --* ]]; then
  job=$1
  shift
fi
bench=build/bench/thread_scaling_bench
[[ -x $bench ]] || cmake --build build --target thread_scaling_bench
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), load $(cut -d' ' -f1-3 /proc/loadavg)"
out=$("$bench" "$job" --threads 1,2,3 "$@") || status=$?
echo "$out"
[[ ${status:-0} -eq 0 ]] || exit "${status}"
efficiency=$(echo "$out" | awk '/^threads=2 /{for (i = 1; i <= NF; ++i) if ($i ~ /^efficiency=/) {split($i, a, "="); print a[2]}}')
if [[ -n "$efficiency" ]] && awk -v e="$efficiency" 'BEGIN { exit !(e < 0.85) }'; then
  echo "thread_scaling: efficiency on 2 threads $efficiency < 0.85"
  exit 1
fi
