#!/usr/bin/env bash
# scripts/slurm/drumix.sbatch on a real single-node Slurm (scripts/slurm/local-cluster.sh): a
# two-job study submitted with sbatch on 2 tasks (rank 0 and one worker), stopped midway as Slurm
# stops a job at its time limit (SIGTERM to the batch shell, `scancel -b --signal=TERM`), requeues
# itself, and on its second start finishes the study. The database must then hold every job done,
# every sample time once, and the very values of an uninterrupted run of the same study.
#
# usage: slurm_cluster_test.sh DRUMIX_BINARY SOURCE_DIR
# exit 0 pass, 1 fail, 77 skipped (not root: the cluster's daemons need root).
name=slurm
# shellcheck source=tests/slurm/cluster_study.sh
source "$(dirname "$0")/cluster_study.sh"

# The template's own #SBATCH lines, with what a 2-core machine needs on the command line.
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
export STUDY=study.json DRUMIX=$drumix DRUMIX_ARGS="--checkpoint-every 0.3"
job=$(sbatch --parsable --ntasks=2 --time=30 --chdir="$work/slurm" --output="$work/slurm/slurm.log" \
  "$source_dir/scripts/slurm/drumix.sbatch")
echo "submitted Slurm job $job"
db=$work/slurm/results/slurm/study.sqlite

job_field() {  # FIELD: one field of `scontrol show job`
  scontrol show job "$job" -o 2>/dev/null | tr ' ' '\n' | sed -n "s/^$1=//p"
}
wait_for() {  # SECONDS DESCRIPTION COMMAND...: polls COMMAND every 0.5 s
  local seconds=$1 what=$2
  shift 2
  for _ in $(seq $((seconds * 2))); do "$@" && return 0; sleep 0.5; done
  cat "$work/slurm/slurm.log" >&2 || true
  fail "no $what after $seconds s (Slurm job $job: $(job_field JobState))"
}
sampling() {
  [[ -f $db ]] && [[ $(sqlite3 "$db" "SELECT COUNT(*) FROM samples" 2>/dev/null || echo 0) -gt 0 ]]
}
in_state() { [[ $(job_field JobState) == "$1" ]]; }

# Stop it once the first job is sampling its rotation, as Slurm does before the time limit.
wait_for 120 "sample in the database" sampling
scancel -b --signal=TERM "$job"
wait_for 60 "requeue" in_state PENDING
[[ $(job_field Restarts) == 1 ]] || fail "the job was not requeued once (Restarts=$(job_field Restarts))"
grep -q "drumix.sbatch: stopped by a signal" "$work/slurm/slurm.log" || fail "no stop message in the log"
grep -q "drumix.sbatch: requeued $job" "$work/slurm/slurm.log" || fail "no requeue message in the log"
interrupted=$(sqlite3 "$db" "SELECT COUNT(*) FROM jobs WHERE state = 'interrupted'")
[[ $interrupted == 1 ]] || fail "expected 1 interrupted job after the SIGTERM, found $interrupted"

# Slurm holds a requeued job for ~2 minutes; an operator's `StartTime=now` skips the wait. Not at
# once, though: slurmd revokes the killed run's credential and refuses any credential of the same
# job made within that second (it compares whole seconds), so a restart inside it fails with "Job
# credential revoked". Two seconds put the new credential past the revocation.
sleep 2
scontrol update JobId="$job" StartTime=now
wait_for 180 "end of the requeued run" in_state COMPLETED
[[ $(job_field ExitCode) == 0:0 ]] || fail "the requeued run exited $(job_field ExitCode)"

# The uninterrupted reference, with the local executor.
(cd "$work/reference" && "$drumix" run --jobs 1 study.json >run.log 2>&1) || fail "reference run failed"
reference=$work/reference/results/slurm/study.sqlite

done_jobs=$(sqlite3 "$db" "SELECT COUNT(*) FROM jobs WHERE state = 'done'")
[[ $done_jobs == 2 ]] || fail "expected 2 done jobs, found $done_jobs"
# 3 s sampled every 0.25 s: 13 sample times per job, each once (the primary key forbids twins).
times=$(sqlite3 "$db" "SELECT COUNT(DISTINCT job || ' ' || t) FROM samples")
[[ $times == 26 ]] || fail "expected 26 (job, time) samples, found $times"
count=$(sqlite3 "$db" "SELECT COUNT(*) FROM samples")
reference_count=$(sqlite3 "$reference" "SELECT COUNT(*) FROM samples")
[[ $count == "$reference_count" ]] || fail "$count samples against $reference_count uninterrupted"
# Every value equal to the uninterrupted run's, as doubles (SQL = on REAL is exact).
equal=$(sqlite3 "$db" "ATTACH '$reference' AS ref;
  SELECT COUNT(*) FROM samples a JOIN ref.samples b USING (job, t, index_name, region)
  WHERE a.value = b.value")
[[ $equal == "$count" ]] || fail "only $equal of $count samples equal the uninterrupted run's"
resumed=$(sqlite3 "$db" "SELECT COUNT(*) FROM job_events WHERE event = 'samples_replaced' AND detail NOT LIKE 'from t = 0 s%'")
[[ $resumed -ge 1 ]] || fail "no job resumed from a checkpoint"

keep=0
echo "PASS: sbatch run stopped by SIGTERM, requeued and finished; $count samples equal the uninterrupted run's"
