#!/usr/bin/env bash
# One shard of an msk-sweep, as a task of a Slurm job array (submit_sweep.sh submits it):
#   sbatch --array=0-$((N-1)) sweep_array.sbatch MSK_SWEEP SHARD_DIR ARGS...
# Task i of N runs  MSK_SWEEP ARGS... --shard i/N --out SHARD_DIR/sweep.shard-i-of-N.h5
# with --threads = the CPUs Slurm gave the task. A task that is killed (time limit,
# preemption) and requeued resumes from its checkpoint (SHARD_DIR/…h5.partial).
#SBATCH --job-name=msk-sweep
#SBATCH --requeue
set -euo pipefail
bin=$1 shards_dir=$2
shift 2
i=${SLURM_ARRAY_TASK_ID:?run as a task of a job array}
n=${SLURM_ARRAY_TASK_COUNT:?run as a task of a job array}
exec "$bin" "$@" --shard "$i/$n" --threads "${SLURM_CPUS_PER_TASK:-1}" \
  --out "$shards_dir/sweep.shard-$i-of-$n.h5" --quiet
