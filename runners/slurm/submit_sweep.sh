#!/usr/bin/env bash
# Submits an msk-sweep to Slurm: a job array of N shards, then a merge job that runs once
# every shard has succeeded (README.md beside this file).
#
#   submit_sweep.sh --shards N --out OUT [--cpus-per-task C] [--bin MSK_SWEEP] [--wait]
#                   [--sbatch "EXTRA SBATCH ARGS"] -- MSK_SWEEP_ARGS...
#
# MSK_SWEEP_ARGS are msk-sweep's own (--model, --experiment, --in; not --out, --shard or
# --threads). Shards go to OUT's folder as sweep.shard-i-of-N.h5, logs to OUT's folder
# logs/. Prints the two job ids. --wait blocks until the merge job has ended and exits with
# its exit code (sbatch --wait).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
shards='' out='' cpus=1 wait='' extra=''
bin="$here/../../build/bin/msk-sweep"
while [ $# -gt 0 ]; do
  case "$1" in
    --shards) shards=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --cpus-per-task) cpus=$2; shift 2 ;;
    --bin) bin=$2; shift 2 ;;
    --wait) wait=--wait; shift ;;
    --sbatch) extra=$2; shift 2 ;;
    --) shift; break ;;
    *) echo "submit_sweep.sh: unknown argument $1 (see the header of $0)" >&2; exit 2 ;;
  esac
done
[[ "$shards" =~ ^[1-9][0-9]*$ ]] || { echo "submit_sweep.sh: --shards N expected (N >= 1), got '$shards'" >&2; exit 2; }
[ -n "$out" ] || { echo "submit_sweep.sh: --out OUT expected" >&2; exit 2; }
[ -x "$bin" ] || { echo "submit_sweep.sh: $bin is not an executable msk-sweep (--bin)" >&2; exit 2; }
bin=$(realpath "$bin")
out=$(realpath -m "$out")
dir=$(dirname "$out")
mkdir -p "$dir/logs"
# Refuse bad arguments here rather than in N failed tasks: the configuration must print.
"$bin" "$@" --out "$out" --shard "0/$shards" --print-config > /dev/null

# shellcheck disable=SC2086  # $extra is a list of sbatch arguments
array=$(sbatch --parsable $extra --array="0-$((shards - 1))" --cpus-per-task="$cpus" \
  --output="$dir/logs/shard-%a.log" "$here/sweep_array.sbatch" "$bin" "$dir" "$@")
array=${array%%;*}
# shellcheck disable=SC2086
merge=$(sbatch --parsable $extra $wait --dependency="afterok:$array" --kill-on-invalid-dep=yes \
  --output="$dir/logs/merge.log" "$here/sweep_merge.sbatch" "$bin" "$dir" "$shards" "$out")
echo "shards: job $array (array 0-$((shards - 1))), merge: job ${merge%%;*}"
