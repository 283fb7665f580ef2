#!/usr/bin/env bash
# The cache's speed goal (issue 13): a second `make demo` with nothing to do takes < 1 s.
# Runs the demo once on the ci experiment into its own OUT (so a real out/ is left alone),
# then times REPS warm runs and prints each; fails when the best is 1 s or more.
set -euo pipefail
cd "$(dirname "$0")/.."
OUT=${OUT:-out-bench-warm} EXPERIMENT=${EXPERIMENT:-datasets/experiments/ci.json} REPS=${REPS:-3}
export OUT EXPERIMENT
make --no-print-directory demo > /dev/null
best=999999999999
for i in $(seq "$REPS"); do
  t0=$(date +%s%N)
  make --no-print-directory demo > /dev/null
  t=$(( $(date +%s%N) - t0 ))
  printf 'warm make demo: %d ms\n' $(( t / 1000000 ))
  (( t < best )) && best=$t
done
printf 'best of %d: %d ms (goal < 1000 ms)\n' "$REPS" $(( best / 1000000 ))
(( best < 1000000000 ))
