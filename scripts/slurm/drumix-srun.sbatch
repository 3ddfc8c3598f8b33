#!/bin/bash
# Runs a drumix study inside one Slurm allocation, each job a step of its own, and survives the
# time limit. No MPI: the coordinator runs here, in the batch step, writes
# results/<study>/study.sqlite, and starts every job as
#   srun --nodes=1 --ntasks=1 --cpus-per-task=T --exact --nodelist=NODE drumix worker ...
# on free cores of the allocation's nodes (drumix run --launcher srun; docs/cluster.md). Jobs of
# different sizes get different thread counts, fixed for each step; a lost node costs only the
# jobs running on it, which are retried from their checkpoints.
#
#   sbatch --export=ALL,STUDY=jobs/paper.json scripts/slurm/drumix-srun.sbatch
#
# Run it from the project folder on a filesystem every node sees: job files go to
# results/<study>/jobs/<id>/.
#
# Before the time limit Slurm sends SIGTERM to this script (--signal=B:TERM@120); it passes it to
# drumix, which stops every step at a checkpoint and marks its job interrupted. Then, if anything
# is left, the script requeues itself and the next run resumes each interrupted job from its
# checkpoint. After a node failure Slurm requeues it (--requeue) and the same happens from the
# last periodic checkpoint (every 5 simulated seconds; --checkpoint-every).
#
#SBATCH --job-name=drumix
#SBATCH --nodes=1
#SBATCH --ntasks=16
#SBATCH --cpus-per-task=1
#SBATCH --time=24:00:00
#SBATCH --signal=B:TERM@120
#SBATCH --requeue
#SBATCH --open-mode=append
#SBATCH --output=drumix-%x-%j.log
set -uo pipefail

STUDY=${STUDY:-jobs/paper.json}
DRUMIX=${DRUMIX:-build/drumix}
DRUMIX_ARGS=${DRUMIX_ARGS:-}  # e.g. --checkpoint-every 10 --retries 2

terminated=0
# The launch line (tests run it as it is): in the background, so that this shell can take
# Slurm's SIGTERM and pass it on.
"$DRUMIX" run --launcher srun "$STUDY" $DRUMIX_ARGS &
drumix_pid=$!
trap 'terminated=1; kill -TERM "$drumix_pid" 2>/dev/null' TERM INT
wait "$drumix_pid"
status=$?
# `wait` returns early when the trap runs: wait for drumix itself.
while kill -0 "$drumix_pid" 2>/dev/null; do wait "$drumix_pid"; status=$?; done

if ((terminated)); then
  echo "drumix-srun.sbatch: stopped by a signal; jobs were checkpointed"
  if [[ -n "${SLURM_JOB_ID:-}" ]] && command -v scontrol >/dev/null; then
    scontrol requeue "$SLURM_JOB_ID" && echo "drumix-srun.sbatch: requeued $SLURM_JOB_ID"
  fi
  exit 0
fi
exit "$status"
