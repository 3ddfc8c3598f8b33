#!/usr/bin/env bash
# Instructions per step of engine_drum_bench builds, counted by valgrind's cachegrind: a
# measure of a change's work that does not drift with the machine.
#
# usage: bench/instructions_per_step.sh BENCH [BENCH ...]
#   BENCH: engine_drum_bench binaries. CASE (environment) picks the bed of a drum_vs_liggghts.sh
#   case (default bi_C): LIGGGHTS' stored fill, else drumix's own that bench/ab_compare.sh
#   fills; STEPS the steps of the shorter run (default 100).
#
# Why: on this project's virtual machine a core's speed drifts 20-30 % within minutes, while an
# instruction count is exact and repeats to the instruction: it shows where a change adds work.
# Each binary runs STEPS and 2 x STEPS steps from the same bed; the difference, divided by STEPS,
# is the cost of a step without the loading and the first build. Fewer instructions is not
# always less time (a cache miss or a stall costs more than many instructions: forcing Eigen
# inline once took 1 % off the count and added 1 % to the time), so the verdict on a speed
# change is bench/ab_compare.sh's, which times two builds time-sliced on one core to 0.2 %.
# Each run takes about 15 s per 100 steps of bi_C (cachegrind runs ~50 times slower). Prints,
# per binary: instructions per step, per particle-step, and the state hash of the longer run.
set -euo pipefail
(($# >= 1)) || { sed -n '4,7p' "$0" >&2; exit 2; }
command -v valgrind >/dev/null || { echo "instructions_per_step: needs valgrind (apt-get install valgrind)" >&2; exit 2; }
binaries=()
for b in "$@"; do
  [[ -x $b ]] || { echo "instructions_per_step: no binary $b" >&2; exit 2; }
  binaries+=("$(realpath "$b")")
done
case=${CASE:-bi_C}
steps=${STEPS:-100}
cd "$(dirname "$0")/.."
work=${DRUMIX_BENCH_WORK:-build/bench-work}
# The bed: LIGGGHTS' fill of CASE where there is one, else drumix's own, as ab_compare.sh keeps
# it (run that once to make it).
bed_dir=$work/liggghts/$case
dump=$bed_dir/settled_$case.dump
if [[ ! -f $dump ]]; then
  bed_dir=$work/drumix/$case
  dump=$bed_dir/settled.dump
fi
[[ -f $dump ]] || { echo "instructions_per_step: no fill of $case in $work/liggghts/$case (bench/liggghts/run_reference.sh) or $work/drumix/$case (bench/ab_compare.sh makes it)" >&2; exit 2; }
args=("$case" --from-dump "$dump")
[[ $case == *_C ]] && args+=(--meshes "$bed_dir")

out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
field() { sed -n "s/.*$1=\([^ ]*\).*/\1/p" "$2"; }
# Instructions of one run: cachegrind's total of the program's instructions.
count() {
  valgrind --tool=cachegrind --cache-sim=no --cachegrind-out-file="$out/cg" \
    "$1" "${args[@]}" --steps "$2" >"$out/run" 2>"$out/log" ||
    { echo "instructions_per_step: a run failed:" >&2; cat "$out/run" "$out/log" >&2; exit 1; }
  sed -n 's/^summary: *\([0-9]*\).*/\1/p' "$out/cg"
}
for b in "${binaries[@]}"; do
  short=$(count "$b" "$steps")
  long=$(count "$b" $((2 * steps)))
  particles=$(field particles "$out/run")
  awk -v b="$b" -v s="$short" -v l="$long" -v n="$steps" -v p="$particles" \
    -v h="$(field state_hash "$out/run")" -v c="$case" 'BEGIN {
      per_step = (l - s) / n
      printf "%s case=%s instructions_per_step=%.4g instructions_per_particle_step=%.1f state_hash=%s\n",
             b, c, per_step, per_step / p, h }'
done
