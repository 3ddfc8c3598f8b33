#!/usr/bin/env bash
# Job-level scaling of `mpirun drumix run`: one study run on 1 worker rank and then on W worker
# ranks (rank 0 coordinates and writes the database in both), back to back in one run.
#
# usage: bench/study_scaling.sh [STUDY.json] [--workers W] [--only W]
#   STUDY      default jobs/paper-scaled.json (20 jobs, ~0.9 core-hours)
#   --workers  worker ranks of the second run (default 2, this machine's cores)
#   --only W   run only the W-worker run (e.g. to redo one leg); no ratio then
#
# Each run starts from an empty results folder (its own work dir under
# $DRUMIX_BENCH_WORK/study-scaling, default build/bench-work/study-scaling), so every job runs
# whole, with the default sampling, snapshots and checkpoints of `drumix run`.
# Throughput is the study's particle-steps (sum over jobs of beads x steps, from
# `drumix plan --json`) per second of the run's wall time, i.e. makespan, tail included.
# Also printed per run: the CPU time of all ranks (user + system, /usr/bin/time), the
# particle-steps per CPU second (which foreign load does not lower), the largest peak RSS of a
# rank, and the mean 1-minute load average sampled every 10 s during the run (on a shared
# machine, a load above the rank count means others took cores from the run).
# Last line:
#   scaling workers=W throughput_ratio=R efficiency=E   (E = R / W; target E >= 0.90)
# exit 0 when E >= 0.90, 1 otherwise, 2 usage, 3 missing prerequisite.
set -euo pipefail
cd "$(dirname "$0")/.."
REPO=$(pwd)
drumix=${DRUMIX:-$REPO/build/drumix}
work=${DRUMIX_BENCH_WORK:-$REPO/build/bench-work}/study-scaling

die() { code=$1; shift; echo "study_scaling: $*" >&2; exit "$code"; }
[[ -x $drumix ]] || die 3 "build $drumix first (bash scripts/setup.sh, or cmake --build build)"
command -v mpirun >/dev/null || die 3 "mpirun not found (apt-get install openmpi-bin)"
command -v python3 >/dev/null || die 3 "python3 not found"
[[ -x /usr/bin/time ]] || die 3 "/usr/bin/time not found (apt-get install time)"

study=$REPO/jobs/paper-scaled.json workers=2 only=""
declare -A rate  # worker count -> particle-steps per second
while (($#)); do
  case "$1" in
    --workers) [[ $# -ge 2 ]] || die 2 "--workers needs a number"; workers=$2; shift ;;
    --only) [[ $# -ge 2 ]] || die 2 "--only needs a number"; only=$2; shift ;;
    -*) die 2 "unknown option $1" ;;
    *) study=$(realpath "$1") ;;
  esac
  shift
done
[[ $workers =~ ^[1-9][0-9]*$ ]] || die 2 "--workers must be a positive number"
[[ -z $only || $only =~ ^[1-9][0-9]*$ ]] || die 2 "--only must be a positive number"
[[ -f $study ]] || die 2 "$study: no such study file"

export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
particle_steps=$("$drumix" plan --json "$study" |
  python3 -c 'import json,sys; print(sum(j["particles"] * j["steps"] for j in json.load(sys.stdin)["jobs"]))')
echo "study $study: $particle_steps particle-steps"
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs)"

# run_study W: runs the study on W worker ranks, prints its figures and sets rate[W].
run_study() {
  local w=$1 dir=$work/workers-$1
  rm -rf "$dir" && mkdir -p "$dir"
  (while :; do cut -d' ' -f1 /proc/loadavg >>"$dir/load.txt"; sleep 10; done) &
  local sampler=$!
  local start end
  start=$(date +%s.%N)
  (cd "$dir" && /usr/bin/time -v -o time.txt mpirun -n $((w + 1)) --oversubscribe --bind-to none \
    "$drumix" run "$study" >run.out 2>run.err) || {
    kill "$sampler"
    die 1 "the $w-worker run failed; see $dir/run.err"
  }
  end=$(date +%s.%N)
  kill "$sampler"
  wall=$(python3 -c "print(f'{$end - $start:.1f}')")
  cpu=$(awk -F': ' '/User time/ {u=$2} /System time/ {s=$2} END {printf "%.1f", u + s}' "$dir/time.txt")
  rss_kib=$(awk -F': ' '/Maximum resident/ {print $2}' "$dir/time.txt")
  load=$(awk '{s += $1; n++} END {printf "%.2f", n ? s / n : 0}' "$dir/load.txt")
  local done_jobs
  done_jobs=$(cd "$dir" && "$drumix" status "$study" | grep -cE '^ +[0-9a-f]{16} .* done ' || true)
  local rate_cpu
  rate[$w]=$(python3 -c "print(f'{$particle_steps / $wall:.3e}')")
  rate_cpu=$(python3 -c "print(f'{$particle_steps / $cpu:.3e}')")
  echo "workers=$w wall_s=$wall cpu_s=$cpu jobs_done=$done_jobs throughput=${rate[$w]} particle-steps/s" \
    "per_cpu_s=$rate_cpu peak_rss_rank=$((rss_kib / 1024))MiB mean_load=$load"
}

if [[ -n $only ]]; then
  run_study "$only"
  exit 0
fi
run_study 1
run_study "$workers"
python3 - "${rate[1]}" "${rate[$workers]}" "$workers" <<'EOF'
import sys
one, many, w = float(sys.argv[1]), float(sys.argv[2]), int(sys.argv[3])
ratio = many / one
print(f"scaling workers={w} throughput_ratio={ratio:.3f} efficiency={ratio / w:.3f}")
sys.exit(0 if ratio / w >= 0.90 else 1)
EOF
