#!/bin/bash
# Runs a drumix study on a Slurm allocation with Open MPI, and survives the time limit.
#
#   sbatch --export=ALL,STUDY=jobs/paper.json scripts/slurm/drumix.sbatch
#
# Rank 0 coordinates and writes results/<study>/study.sqlite; every other rank runs one job at a
# time (so --ntasks = 1 + the number of jobs in flight): on --cpus-per-task threads when that is
# above 1, else on its share of the node's free cores, growing onto the cores of finished jobs
# once no job waits. Without MPI, scripts/slurm/drumix-srun.sbatch runs each job as a step. Run it
# from the project folder on a filesystem every node sees: job files go to
# results/<study>/jobs/<id>/.
#
# Before the time limit Slurm sends SIGTERM to this script (--signal=B:TERM@120, two minutes
# ahead: a checkpoint of the study's largest bed takes well under a second, a chunk of steps a few
# seconds); it is passed to mpirun, which forwards it to every rank: each worker checkpoints its
# job and stops, rank 0 marks the jobs interrupted and exits 0. Then, if anything is left, the
# script requeues itself, and the next run resumes every interrupted job from its checkpoint.
# After a node failure Slurm requeues it (--requeue) and the same happens from the last periodic
# checkpoint (every 5 simulated seconds; --checkpoint-every).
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
RANKS=${SLURM_NTASKS:-2}
MPIRUN_ARGS=${MPIRUN_ARGS:-}     # e.g. --oversubscribe, --bind-to core
DRUMIX_ARGS=${DRUMIX_ARGS:-}     # e.g. --checkpoint-every 10 --retries 2
# Threads of each job: Slurm's --cpus-per-task. Above 1 it is fixed (--threads-per-job) and each
# rank is bound to as many cores (Open MPI binds a rank to one core by default, where its
# threads would share it). At 1 (the default) the ranks are left unbound and rank 0 shares the
# node's cores: one each while jobs wait, and once no job waits the cores of finished jobs go to
# the jobs still running on the node (the tail of a study is where its wall time goes).
THREADS=${SLURM_CPUS_PER_TASK:-1}
if ((THREADS > 1)); then
  MPIRUN_ARGS="--map-by slot:PE=$THREADS $MPIRUN_ARGS"
  THREAD_ARGS="--threads-per-job $THREADS"
else
  MPIRUN_ARGS="--bind-to none $MPIRUN_ARGS"
  THREAD_ARGS=""
fi

terminated=0
# The launch line (tests run it as it is): mpirun in the background, so that this shell can
# take Slurm's SIGTERM and pass it on.
mpirun -n "$RANKS" $MPIRUN_ARGS "$DRUMIX" run "$STUDY" $THREAD_ARGS $DRUMIX_ARGS &
mpirun_pid=$!
trap 'terminated=1; kill -TERM "$mpirun_pid" 2>/dev/null' TERM INT
wait "$mpirun_pid"
status=$?
# `wait` returns early when the trap runs: wait for mpirun itself.
while kill -0 "$mpirun_pid" 2>/dev/null; do wait "$mpirun_pid"; status=$?; done

if ((terminated)); then
  echo "drumix.sbatch: stopped by a signal; jobs were checkpointed"
  if [[ -n "${SLURM_JOB_ID:-}" ]] && command -v scontrol >/dev/null; then
    scontrol requeue "$SLURM_JOB_ID" && echo "drumix.sbatch: requeued $SLURM_JOB_ID"
  fi
  exit 0
fi
exit "$status"
