#!/usr/bin/env bash
# drumix run --launcher srun (scripts/slurm/drumix-srun.sbatch) on a real single-node Slurm
# (scripts/slurm/local-cluster.sh): a two-job study in one allocation of 2 CPUs, each job a step
# of its own. The allocation is cancelled while the jobs run (scancel: every step and the batch
# shell signalled, then killed); a second submission of the same script resumes and finishes the
# study. The database must then hold every job done, every sample time once, and the very values
# of an uninterrupted run of the same study with the local launcher.
#
# usage: srun_launcher_test.sh DRUMIX_BINARY SOURCE_DIR
# exit 0 pass, 1 fail, 77 skipped (not root: the cluster's daemons need root).
name=srun
# shellcheck source=tests/slurm/cluster_study.sh
source "$(dirname "$0")/cluster_study.sh"

export STUDY=study.json DRUMIX=$drumix DRUMIX_ARGS="--checkpoint-every 0.3"
submit() {
  sbatch --parsable --ntasks=2 --time=30 --chdir="$work/srun" --output="$work/srun/slurm-$1.log" \
    "$source_dir/scripts/slurm/drumix-srun.sbatch"
}
job_field() {  # JOB FIELD: one field of `scontrol show job`
  scontrol show job "$1" -o 2>/dev/null | tr ' ' '\n' | sed -n "s/^$2=//p"
}
wait_for() {  # SECONDS DESCRIPTION COMMAND...: polls COMMAND every 0.5 s
  local seconds=$1 what=$2
  shift 2
  for _ in $(seq $((seconds * 2))); do "$@" && return 0; sleep 0.5; done
  cat "$work"/srun/slurm-*.log >&2 || true
  fail "no $what after $seconds s"
}
db=$work/srun/results/srun/study.sqlite
sql() { sqlite3 "$db" "$1" 2>/dev/null || echo 0; }
sampling() { [[ -f $db ]] && (($(sql "SELECT COUNT(DISTINCT job) FROM samples") == 2)); }
in_state() { [[ $(job_field "$1" JobState) == "$2" ]]; }
not_running() { ! in_state "$1" RUNNING && ! in_state "$1" COMPLETING; }
ended() { [[ -z $(squeue -h -j "$1" -o %i 2>/dev/null) ]] || in_state "$1" CANCELLED; }

first=$(submit first)
echo "submitted Slurm job $first"
wait_for 120 "samples of both jobs in the database" sampling
steps=$(squeue -h -s -j "$first" -o %j | grep -c '^drumix:' || true)
((steps == 2)) || fail "expected each job as a step of its own, found $steps drumix steps"
grep -q "on srun step on " "$work/srun/slurm-first.log" || fail "the log names no srun step"
scancel "$first"
wait_for 60 "end of the cancelled allocation" not_running "$first"
# The script requeues itself after any SIGTERM, a cancel's as the time limit's: cancel that too.
scancel "$first" 2>/dev/null || true
wait_for 60 "end of the requeued job" ended "$first"
sleep 2
done_before=$(sql "SELECT COUNT(*) FROM jobs WHERE state = 'done'")
((done_before < 2)) || fail "both jobs finished before the cancel: nothing to resume"

second=$(submit second)
echo "submitted Slurm job $second to resume"
wait_for 180 "end of the resumed run" in_state "$second" COMPLETED
[[ $(job_field "$second" ExitCode) == 0:0 ]] || fail "the resumed run exited $(job_field "$second" ExitCode)"

# The uninterrupted reference, with the local launcher.
(cd "$work/reference" && "$drumix" run --jobs 1 study.json >run.log 2>&1) || fail "reference run failed"
reference=$work/reference/results/srun/study.sqlite

done_jobs=$(sql "SELECT COUNT(*) FROM jobs WHERE state = 'done'")
[[ $done_jobs == 2 ]] || fail "expected 2 done jobs, found $done_jobs"
times=$(sql "SELECT COUNT(DISTINCT job || ' ' || t) FROM samples")
[[ $times == 26 ]] || fail "expected 26 (job, time) samples, found $times"
count=$(sql "SELECT COUNT(*) FROM samples")
reference_count=$(sqlite3 "$reference" "SELECT COUNT(*) FROM samples")
[[ $count == "$reference_count" ]] || fail "$count samples against $reference_count uninterrupted"
equal=$(sql "ATTACH '$reference' AS ref;
  SELECT COUNT(*) FROM samples a JOIN ref.samples b USING (job, t, index_name, region)
  WHERE a.value = b.value")
[[ $equal == "$count" ]] || fail "only $equal of $count samples equal the uninterrupted run's"
resumed=$(sql "SELECT COUNT(*) FROM job_events WHERE event = 'samples_replaced' AND detail NOT LIKE 'from t = 0 s%'")
[[ $resumed -ge 1 ]] || fail "no job resumed from a checkpoint"

keep=0
echo "PASS: srun steps cancelled with their allocation, resumed and finished; $count samples equal the local run's"
