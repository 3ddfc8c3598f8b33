#!/usr/bin/env bash
# Runs every libFuzzer target of fuzz/ for SECONDS each (default 600), two at a time, on a corpus
# seeded from the shipped files (jobs/, fuzz/seeds/, fuzz/regressions/). Builds the fuzz preset
# first (clang-14 and libclang-rt-14-dev: `apt-get install clang-14 libclang-rt-14-dev`).
# A crash, sanitizer report or hang leaves its input as build-fuzz/findings/<target>/crash-*;
# copy it to fuzz/regressions/<target>/ so that tests/fuzz (fuzz_replay_tests) replays it forever.
# Exit code: 0 when no target found anything.
#   scripts/fuzz.sh [SECONDS] [TARGET...]
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-600}
shift || true
all=(study_loader job_loader drum_loader scene_loader particle_csv particle_dump checkpoint_reader)
targets=("${@:-${all[@]}}")
if ! command -v clang++-14 >/dev/null; then
  echo "fuzz: clang++-14 is missing: apt-get install clang-14 libclang-rt-14-dev" >&2
  exit 2
fi
# Leaks inside HDF5 itself on damaged files are known and not ours (fuzz/lsan.supp).
export LSAN_OPTIONS="suppressions=$PWD/fuzz/lsan.supp:${LSAN_OPTIONS:-}"
# The inputs are written to a scratch folder: named drums and materials come from jobs/.
export DRUMIX_LIBRARY_PATH=$PWD/jobs
cmake --preset fuzz >/dev/null
cmake --build --preset fuzz

corpus_of() {
  local target=$1 dir=build-fuzz/corpus/$1
  mkdir -p "$dir"
  case $target in
    study_loader) cp jobs/*.json "$dir/" ;;
    job_loader) cp jobs/demo-job.json jobs/calibration/*-bi.json jobs/calibration/*-mono.json "$dir/" ;;
    drum_loader) cp jobs/drums/*.json "$dir/" ;;
    scene_loader) cp jobs/scenes/*.json "$dir/" ;;
  esac
  for extra in fuzz/seeds/"$target" fuzz/regressions/"$target"; do
    [[ -d $extra ]] && cp -r "$extra"/. "$dir/"
  done
  echo "$dir"
}

run_one() {
  local target=$1 findings=build-fuzz/findings/$1
  mkdir -p "$findings"
  local corpus
  corpus=$(corpus_of "$target")
  # -rss_limit_mb: a reader that needs more than 2 GB for a file of a few kB is a finding too.
  if build-fuzz/fuzz/fuzz_"$target" "$corpus" -max_total_time="$seconds" -timeout=10 \
      -rss_limit_mb=2048 -max_len=65536 -artifact_prefix="$findings/" -print_final_stats=1 \
      >"build-fuzz/findings/$target.log" 2>&1; then
    echo "fuzz: $target: nothing found in ${seconds} s ($(grep -o 'stat::number_of_executed_units: [0-9]*' "build-fuzz/findings/$target.log" | awk '{print $2}') runs)"
  else
    echo "fuzz: $target: FOUND something: build-fuzz/findings/$target.log, $findings/" >&2
    return 1
  fi
}

status=0
pids=()
for target in "${targets[@]}"; do
  run_one "$target" &
  pids+=($!)
  if ((${#pids[@]} == 2)); then
    wait "${pids[0]}" || status=1
    pids=("${pids[@]:1}")
  fi
done
for pid in "${pids[@]}"; do wait "$pid" || status=1; done
exit $status
