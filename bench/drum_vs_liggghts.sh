#!/usr/bin/env bash
# drumix against LIGGGHTS-PUBLIC 3.8.0 on the same rotating drum, in one run, one core each.
#
# usage: bench/drum_vs_liggghts.sh [CASE ...]   (default: mono_plain bi_plain; also mono_C, bi_C)
#
# For each CASE: bench/liggghts/run_reference.sh fills the drum with LIGGGHTS once (cached) and
# times NTIME rotation steps at 8 rpm; then build/bench/engine_drum_bench rotates the very bed
# LIGGGHTS settled (its settled_CASE.dump) for the same number of steps. Prints both result
# lines and one summary line:
#   ratio CASE drumix_over_liggghts=R drumix_over_liggghts_cpu=RC
# R from wall-clock rates, RC from CPU-time rates (the fair one where the machine is loaded: the
# wall clock then also counts the time other processes had the core).
# Needs liggghts (apt-get install liggghts) and a Release build (scripts/setup.sh).
# NTIME: 2000 steps for mono, 1000 for bi (override with DRUMIX_BENCH_NTIME).
set -euo pipefail
cd "$(dirname "$0")/.."
work=${DRUMIX_BENCH_WORK:-build/bench-work}
bench=build/bench/engine_drum_bench
[[ -x $bench ]] || { echo "drum_vs_liggghts: build first (scripts/setup.sh)" >&2; exit 3; }
cases=("$@")
((${#cases[@]})) || cases=(mono_plain bi_plain)
status=0
for case in "${cases[@]}"; do
  case "$case" in
    mono_*) steps=${DRUMIX_BENCH_NTIME:-2000} ;;
    bi_*) steps=${DRUMIX_BENCH_NTIME:-1000} ;;
    *) echo "drum_vs_liggghts: unknown case '$case'" >&2; exit 2 ;;
  esac
  reference=$(DRUMIX_BENCH_WORK=$work bench/liggghts/run_reference.sh "$case" "$steps")
  echo "$reference"
  # Configuration C takes LIGGGHTS' own drum, shaft and paddle meshes, so both engines see the
  # very same walls; the plain drum uses drumix's analytic cylinder and end disks.
  meshes=()
  [[ $case == *_C ]] && meshes=(--meshes "$work/liggghts/$case")
  ours=$("$bench" "$case" --steps "$steps" \
         --from-dump "$work/liggghts/$case/settled_$case.dump" "${meshes[@]}")
  echo "$ours"
  rate() { sed -n 's/.*particle_steps_per_s=\([^ ]*\).*/\1/p' <<<"$1"; }
  cpu_rate() { sed -n 's/.*particle_steps_per_cpu_s=\([^ ]*\).*/\1/p' <<<"$1"; }
  ratio=$(awk -v a="$(rate "$ours")" -v b="$(rate "$reference")" 'BEGIN { printf "%.2f", a / b }')
  cpu_ratio=$(awk -v a="$(cpu_rate "$ours")" -v b="$(cpu_rate "$reference")" \
    'BEGIN { if (a > 0 && b > 0) printf "%.2f", a / b; else printf "n/a" }')
  echo "ratio $case drumix_over_liggghts=$ratio drumix_over_liggghts_cpu=$cpu_ratio"
  awk -v r="$ratio" 'BEGIN { exit !(r >= 3) }' || status=1
done
exit $status
