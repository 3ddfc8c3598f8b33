#!/usr/bin/env bash
# Two builds of engine_drum_bench against each other, run at the same time on two cores.
#
# usage: bench/ab_compare.sh OLD_BENCH NEW_BENCH [ROUNDS] [CASE]
#   OLD_BENCH, NEW_BENCH: two engine_drum_bench binaries (copy the old one aside before
#   rebuilding); ROUNDS: an even number of rounds (default 6); CASE: a case of
#   drum_vs_liggghts.sh (default bi_C). STEPS (environment) sets the steps per run (default 1000).
#
# Why at the same time: on a shared or virtual machine the speed of one core drifts by 20-30 %
# over minutes, so two builds timed one after the other differ by more than most changes do.
# Run side by side, both see the same drift. The two cores are not alike either (here one ran
# 9 to 40 % faster than the other, varying by the minute), so the builds swap cores every
# round, and each pair of rounds gives one ratio: the geometric mean of its two new/old ratios,
# in which the cores' difference cancels. Their mean is the figure to quote. Two copies of one
# build gave 0.994 +- 0.010 and 1.004 +- 0.017 on this project's 2-core machine with runs of
# 3 s or more (1000 steps of bi_C), but once 1.040, probably as the cores' difference changed
# between the two rounds of each pair: trust only a ratio that repeats over two calls. Runs
# under a second are far noisier. Two runs share the last-level cache, so a change in memory
# traffic shows a little more here than in a run alone; and the faster build finishes first and
# leaves the slower one the machine to itself for its last moments, which pulls the ratio a
# little towards 1.
#
# Every run also prints its state_hash: the script says whether the two builds ended in the same
# state in every round (bit-identical stepping), which a pure speed change must keep.
# Needs two cores. The bed is the LIGGGHTS fill of CASE when there is one
# (bench/liggghts/run_reference.sh CASE, as drum_vs_liggghts.sh does), else drumix's own: the
# study's job of that drum and bed (bench/jobs/full_bi_C.json, full_bi_fill.json for bi_plain,
# and the mono_ ones likewise) filled and settled once by build/bench/thread_scaling_bench
# (THREAD_SCALING_BENCH to use another) and kept under build/bench-work/drumix/CASE/; for a *_C
# case its meshes are made from jobs/drums/C.json by bench/liggghts/decks/make_geometry.py, the
# very paddles of the jobs.
set -euo pipefail
(($# >= 2)) || { sed -n '4,7p' "$0" >&2; exit 2; }
for b in "$1" "$2"; do [[ -x $b ]] || { echo "ab_compare: no binary $b" >&2; exit 2; }; done
# The binaries as given from the caller's folder; the fills are found from the repository's.
old=$(realpath "$1")
new=$(realpath "$2")
rounds=${3:-6}
case=${4:-bi_C}
steps=${STEPS:-1000}
cd "$(dirname "$0")/.."
work=${DRUMIX_BENCH_WORK:-build/bench-work}
(($(nproc) >= 2)) || { echo "ab_compare: needs two cores" >&2; exit 2; }
((rounds >= 2 && rounds % 2 == 0)) || { echo "ab_compare: ROUNDS must be even" >&2; exit 2; }
bed_dir=$work/liggghts/$case
dump=$bed_dir/settled_$case.dump
bed="LIGGGHTS' fill"
if [[ ! -f $dump ]]; then
  bed_dir=$work/drumix/$case
  dump=$bed_dir/settled.dump
  bed="drumix's own fill"
  case $case in
    bi_C) job=bench/jobs/full_bi_C.json ;;
    bi_plain) job=bench/jobs/full_bi_fill.json ;;
    mono_C) job=bench/jobs/full_mono_C.json ;;
    mono_plain) job=bench/jobs/full_mono_fill.json ;;
    *) echo "ab_compare: no case $case" >&2; exit 2 ;;
  esac
  if [[ ! -f $dump ]]; then
    filler=${THREAD_SCALING_BENCH:-build/bench/thread_scaling_bench}
    [[ -x $filler ]] || { echo "ab_compare: no $filler to fill the bed" >&2; exit 2; }
    mkdir -p "$bed_dir"
    if [[ $case == *_C ]]; then
      (cd "$bed_dir" && python3 "$OLDPWD/bench/liggghts/decks/make_geometry.py" 0.0065 \
        "$OLDPWD/jobs/drums/C.json" >/dev/null)
    fi
    echo "ab_compare: filling and settling $job once (a minute or two)" >&2
    "$filler" "$job" --threads 1 --rotate 0 --write-dump "$dump.partial" >/dev/null
    mv "$dump.partial" "$dump"
  fi
fi
args=("$case" --steps "$steps" --from-dump "$dump")
[[ $case == *_C ]] && args+=(--meshes "$bed_dir")
echo "ab_compare: $case from $bed ($dump)" >&2

out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
field() { sed -n "s/.*$1=\([^ ]*\).*/\1/p" "$2"; }
ratios=()
hashes=same
for ((r = 0; r < rounds; ++r)); do
  old_core=$((r % 2))
  taskset -c "$old_core" "$old" "${args[@]}" >"$out/old" 2>&1 &
  taskset -c "$((1 - old_core))" "$new" "${args[@]}" >"$out/new" 2>&1 &
  wait
  a=$(field particle_steps_per_cpu_s "$out/old")
  b=$(field particle_steps_per_cpu_s "$out/new")
  if [[ -z $a || -z $b ]]; then
    echo "ab_compare: a run failed:" >&2
    cat "$out/old" "$out/new" >&2
    exit 1
  fi
  ha=$(field state_hash "$out/old")
  hb=$(field state_hash "$out/new")
  [[ $ha == "$hb" ]] || hashes=different
  ratio=$(awk -v a="$a" -v b="$b" 'BEGIN { print b / a }')
  echo "round $((r + 1)): old=$a (core $old_core) new=$b (core $((1 - old_core))) new/old=$ratio"
  ratios+=("$ratio")
done
printf '%s\n' "${ratios[@]}" | awk -v hashes="$hashes" \
  -v case="$case" -v steps="$steps" '
  { r[NR] = $1 }
  END {
    pairs = ""; sum = 0; sumsq = 0; n = 0
    for (k = 1; k < NR; k += 2) {
      g = sqrt(r[k] * r[k + 1]); pairs = pairs sprintf(" %.4f", g)
      sum += g; sumsq += g * g; ++n
    }
    mean = sum / n
    var = n > 1 ? (sumsq - n * mean * mean) / (n - 1) : 0
    sd = var > 0 ? sqrt(var) : 0
    printf "ab_compare %s steps=%d core_paired_ratios=%s", case, steps, pairs
    printf " mean_new_over_old=%.4f sd=%.4f state_hash=%s\n", mean, sd, hashes
  }'
