#!/usr/bin/env bash
# Two builds of engine_drum_bench against each other, time-sliced on one core.
#
# usage: bench/ab_compare.sh OLD_BENCH NEW_BENCH [ROUNDS] [CASE]
#   OLD_BENCH, NEW_BENCH: two engine_drum_bench binaries (copy the old one aside before
#   rebuilding); ROUNDS: rounds (default 3), each giving one new/old ratio per core; CASE: a case
#   of drum_vs_liggghts.sh (default bi_C). STEPS (environment) sets the steps per run (default
#   1000; for mono_plain, whose step is four times shorter, give 20000).
#
# Why on one core: on a shared or virtual machine the speed of a core drifts by 20-30 % over
# minutes, and the two cores drift apart by as much (here one ran 9 to 40 % faster than the
# other, varying by the minute), so two builds timed one after the other, or side by side on two
# cores, differ by more than most changes do (two copies of one build gave ratios from 0.78 to
# 1.04 that way). Here, in every round, both builds run at once pinned to the same core, and the
# kernel alternates between them every few milliseconds: both see the same core at the same
# moments, and each one's speed is its particle-steps per second of its own CPU time. The same
# is done at the same time on the second core, with its own pair of runs, so a round gives two
# ratios; the figure to quote is the mean of all of them, with their standard deviation. Two
# copies of one build gave 1.001 +- 0.002 (mono plain, 20000 steps) and 1.000 +- 0.002 (bi C,
# 3000 steps) this way (2026-12-25). Each switch between the two runs costs both some of their
# cache, so the rates are lower than a run alone, and a change in memory traffic shows a little
# more here than alone. The run that finishes first leaves the other the core for its last
# moments, which pulls a ratio a little towards 1.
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
rounds=${3:-3}
case=${4:-bi_C}
steps=${STEPS:-1000}
cd "$(dirname "$0")/.."
work=${DRUMIX_BENCH_WORK:-build/bench-work}
(($(nproc) >= 2)) || { echo "ab_compare: needs two cores" >&2; exit 2; }
[[ $rounds =~ ^[1-9][0-9]*$ ]] || { echo "ab_compare: ROUNDS must be a positive whole number, not '$rounds'" >&2; exit 2; }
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
for ((r = 1; r <= rounds; ++r)); do
  # Both builds on core 0, and both again on core 1.
  for core in 0 1; do
    taskset -c "$core" "$old" "${args[@]}" >"$out/old$core" 2>&1 &
    taskset -c "$core" "$new" "${args[@]}" >"$out/new$core" 2>&1 &
  done
  wait
  line="round $r:"
  for core in 0 1; do
    a=$(field particle_steps_per_cpu_s "$out/old$core")
    b=$(field particle_steps_per_cpu_s "$out/new$core")
    if [[ -z $a || -z $b ]]; then
      echo "ab_compare: a run failed:" >&2
      cat "$out/old$core" "$out/new$core" >&2
      exit 1
    fi
    [[ $(field state_hash "$out/old$core") == "$(field state_hash "$out/new$core")" ]] ||
      hashes=different
    ratio=$(awk -v a="$a" -v b="$b" 'BEGIN { print b / a }')
    line+=" core $core old=$a new=$b new/old=$ratio"
    ratios+=("$ratio")
  done
  echo "$line"
done
printf '%s\n' "${ratios[@]}" | awk -v hashes="$hashes" -v case="$case" -v steps="$steps" '
  { r[NR] = $1; sum += $1 }
  END {
    mean = sum / NR
    for (k = 1; k <= NR; ++k) { all = all sprintf(" %.4f", r[k]); ss += (r[k] - mean) ^ 2 }
    sd = NR > 1 ? sqrt(ss / (NR - 1)) : 0
    printf "ab_compare %s steps=%d ratios=%s", case, steps, all
    printf " mean_new_over_old=%.4f sd=%.4f state_hash=%s\n", mean, sd, hashes
  }'
