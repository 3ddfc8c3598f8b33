#!/usr/bin/env bash
# The committed results databases (results/<study>/study.sqlite) open, hold the study their
# folder names and no other, and give their committed report byte for byte: a reader who clones the
# project can query and report the reference results without rerunning them.
# Usage: committed_results.sh DRUMIX RESULTS_DIR
set -euo pipefail
drumix=$1
results=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
checked=0
# Every committed report comes with the database it was written from, or nobody can query it.
if git -C "$results" rev-parse --git-dir >/dev/null 2>&1; then
  for report in $(git -C "$results" ls-files -- '*/report/*' | cut -d/ -f1 | sort -u); do
    if ! git -C "$results" ls-files --error-unmatch "$report/study.sqlite" >/dev/null 2>&1; then
      echo "FAIL: results/$report/report is committed without its database results/$report/study.sqlite"
      exit 1
    fi
  done
fi
for db in "$results"/*/study.sqlite; do
  [[ -f $db ]] || continue
  folder=$(dirname "$db")
  study=$(basename "$folder")
  # In a checkout, only the databases git holds: a study run here (the demo) is not committed.
  if git -C "$results" rev-parse --git-dir >/dev/null 2>&1 &&
    ! git -C "$results" ls-files --error-unmatch "$study/study.sqlite" >/dev/null 2>&1; then
    continue
  fi
  names=$("$drumix" query --csv --db "$db" "SELECT name FROM studies ORDER BY name" | tail -n +2)
  if [[ $names != "$study" ]]; then
    echo "FAIL: $db should hold study '$study' alone; it holds: $(tr '\n' ' ' <<<"$names")"
    exit 1
  fi
  jobs=$("$drumix" query --csv --db "$db" \
    "SELECT COUNT(*) FROM study_jobs WHERE study = '$study'" | tail -1)
  ((jobs > 0)) || { echo "FAIL: $db lists no job of study '$study'"; exit 1; }
  # The report writes into a copy of the folder, so that nothing it would add is missed.
  mkdir -p "$work/$study"
  cp "$db" "$work/$study/study.sqlite"
  "$drumix" report --db "$work/$study/study.sqlite" --out "$work/$study/report" >/dev/null
  for file in "$work/$study/report"/*; do
    name=$(basename "$file")
    if ! cmp -s "$file" "$folder/report/$name"; then
      echo "FAIL: $folder/report/$name is not what drumix report writes from $db"
      diff <(head -c 4000 "$folder/report/$name" 2>/dev/null) <(head -c 4000 "$file") | head -20 || true
      exit 1
    fi
  done
  echo "ok: $study ($jobs jobs): its report is reproduced from its database"
  checked=$((checked + 1))
done
((checked > 0)) || { echo "FAIL: no committed database under $results"; exit 1; }
