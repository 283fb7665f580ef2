#!/usr/bin/env bash
# Joins the shard files of a finished job array into one sweep.h5 (submit_sweep.sh submits
# it with --dependency=afterok:<array job>):
#   sbatch sweep_merge.sbatch MSK_SWEEP SHARD_DIR N OUT
#SBATCH --job-name=msk-sweep-merge
set -euo pipefail
bin=$1 shards_dir=$2 n=$3 out=$4
files=()
for ((i = 0; i < n; i++)); do files+=("$shards_dir/sweep.shard-$i-of-$n.h5"); done
exec "$bin" merge --in "${files[@]}" --out "$out" --quiet
