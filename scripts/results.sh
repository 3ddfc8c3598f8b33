#!/usr/bin/env bash
# Produces the committed results, or goes on with them: runs each study to its end (a study
# interrupted by a time limit or a kill resumes where it stopped: `drumix run` is exact on
# resume), writes its report into results/<study>/report/, and records how it was produced:
# every invocation adds a line to results/<study>/report/runs.tsv (start, end, commit, machine,
# jobs done before and after), from which results/README.md is rewritten.
#
# Usage: scripts/results.sh [STUDY...]   (default: paper-scaled paper; names of jobs/*.json)
#        scripts/results.sh --readme        (only rewrite results/README.md)
# Builds nothing: run scripts/setup.sh first. Extra arguments for `drumix run` go in
# DRUMIX_RUN_ARGS (e.g. DRUMIX_RUN_ARGS="--jobs 1").
set -euo pipefail
cd "$(dirname "$0")/.."

drumix=build/drumix
[[ -x $drumix ]] || { echo "results: $drumix is missing: run scripts/setup.sh" >&2; exit 2; }
readme_only=false
if [[ "${1:-}" == "--readme" ]]; then
  readme_only=true
  shift
fi
studies=("$@")
((${#studies[@]})) || studies=(paper-scaled paper)
$readme_only && studies=()

commit=$(git rev-parse --short HEAD 2>/dev/null || echo unknown)
# Uncommitted changes outside results/ mean the numbers do not come from the commit alone.
if [[ -n $(git status --porcelain -- . ':!results' 2>/dev/null) ]]; then commit="$commit+changes"; fi
cpu=$(lscpu 2>/dev/null | sed -n 's/^Model name: *//p' | head -1)
memory_gib=$(awk '/MemTotal/ {printf "%.0f", $2 / 1048576}' /proc/meminfo)
machine="$(nproc) cores, ${cpu:-unknown CPU}, ${memory_gib} GiB"

done_jobs() {
  local db=results/$1/study.sqlite
  [[ -f $db ]] || { echo 0; return; }
  local sql="SELECT COUNT(*) FROM study_jobs sj JOIN jobs j ON j.id = sj.job WHERE sj.study = '$1' AND j.state = 'done'"
  # `drumix query` refuses a database of an older drumix: that one is brought to this one's schema
  # first, as `drumix run` would; an up-to-date one is only read.
  if ! $drumix query --csv --db "$db" "$sql" >/dev/null 2>&1; then $drumix upgrade --db "$db" >&2; fi
  $drumix query --csv --db "$db" "$sql" | tail -1
}

for study in "${studies[@]}"; do
  file=jobs/$study.json
  [[ -f $file ]] || { echo "results: $file does not exist" >&2; exit 2; }
  report=results/$study/report
  mkdir -p "$report"
  before=$(done_jobs "$study")
  start=$(date -u +%FT%TZ)
  started=$(date +%s)
  status=0
  # shellcheck disable=SC2086  # DRUMIX_RUN_ARGS is a list of options
  $drumix run "$file" ${DRUMIX_RUN_ARGS:-} || status=$?
  end=$(date -u +%FT%TZ)
  after=$(done_jobs "$study")
  [[ -f $report/runs.tsv ]] ||
    printf 'start\tend\twall_s\tcommit\tmachine\tjobs_done_before\tjobs_done_after\texit\n' >"$report/runs.tsv"
  printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$start" "$end" $(($(date +%s) - started)) "$commit" \
    "$machine" "$before" "$after" "$status" >>"$report/runs.tsv"
  $drumix report "$file"
  if ((status != 0)); then
    echo "results: drumix run $file stopped with exit code $status; rerun this script to go on" >&2
    exit "$status"
  fi
done

# results/README.md: the findings (results/findings.md, written by hand from the reports), then
# what each study folder holds and how it was produced.
{
  [[ -f results/findings.md ]] && { cat results/findings.md; echo; }
  cat <<'EOF'
# How the committed results were produced

Reports and results databases of the shipped studies, produced by `scripts/results.sh` (which
runs `drumix run` and `drumix report` on each study and records every invocation in the study's
`report/runs.tsv`). Each `results/<study>/study.sqlite` is committed, so that `drumix query --db
results/<study>/study.sqlite "..."` and `drumix report --db results/<study>/study.sqlite --out DIR`
work right after cloning, with no rerun; the test `committed_results` checks that each one
reproduces its committed report byte for byte. Job folders, checkpoints and snapshots stay out of
git: rerun the script on a clone to rebuild them (it resumes an interrupted study).

Each `results/<study>/report/` holds the report that `drumix report` writes (docs/formats.md):
`cases.*` (every job), `block_N_cases.*` and `block_N_factors.*` (per design block: means over
the replicates with 95 % intervals, each factor's % change against its reference level and
whether it stands out of the run-to-run noise, and the change of the final and largest index),
`comparison.*` (the published findings beside ours, with a verdict), and the figures
`block_N_index_vs_time.{png,svg}` and `block_N_mean_vs_<factor>.{png,svg}`.
The commit and machine of each run are below; a run of the engine after a change that moves the
numbers (docs/fill.md, docs/contact-models.md) must be followed by a rerun of these studies. An
invocation killed before its end records no row: "jobs done before" counts what earlier ones
finished. A row with as many jobs done before as after is a report rewritten by that commit.

EOF
  for folder in results/*/report; do
    [[ -f $folder/runs.tsv ]] || continue
    study=$(basename "$(dirname "$folder")")
    total=$($drumix query --csv --db "results/$study/study.sqlite" \
      "SELECT COUNT(*) || ' jobs, ' || SUM(j.state = 'done') || ' done, ' || printf('%.2f', COALESCE(SUM(j.wall_seconds), 0) / 3600.0) || ' job-hours of wall time' FROM study_jobs sj JOIN jobs j ON j.id = sj.job WHERE sj.study = '$study'" 2>/dev/null | tail -1 | tr -d '"' || echo "its database is not committed (run before databases were; rerun the study to rebuild it)")
    echo "## $study"
    echo
    size=$(du -k "results/$study/study.sqlite" 2>/dev/null | cut -f1 || true)
    echo "\`jobs/$study.json\`: $total. Command: \`scripts/results.sh $study\`.${size:+ Database: $size KiB.}"
    echo
    echo "| start (UTC) | end (UTC) | wall [s] | commit | machine | jobs done before | after | exit |"
    echo "|---|---|---|---|---|---|---|---|"
    tail -n +2 "$folder/runs.tsv" | awk -F'\t' '{printf "| %s | %s | %s | %s | %s | %s | %s | %s |\n", $1, $2, $3, $4, $5, $6, $7, $8}'
    echo
  done
} >results/README.md.tmp
mv results/README.md.tmp results/README.md
echo "results: wrote results/README.md"
