#!/usr/bin/env bash
# msk-sweep's grid points per second on 1 and 2 threads (issue 14: aim for >= 1.8x), on a
# 23-point sweep of ci.json (the shipped start, its 20 mm lattice within the mouth + 10 mm,
# one random set of 8 dysfunctional muscles; ci's short stages: a point is ~1 s of one core).
#
#   BUILD=build OUT=/tmp/sweep-bench bench/sweep_scaling.sh
#
# Steps: the upstream stages and msk-trials (high-precision) on ci.json into $OUT, then the
# sweep with --threads 1 and with --threads 2 (--force), each timed (wall and CPU). Writes
# $OUT/summary.json. Points are independent (one Arm per point, no shared state), so the
# speed-up is bounded by the cores the machine gives the run (read the load average printed
# with it: on a machine shared with other jobs the wall ratio understates it) and by the last
# points' tail (23 points of unequal length over 2 threads).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${BUILD:-build}"
OUT="${OUT:-$BUILD/bench/sweep_scaling}"
bin="$BUILD/bin"
for t in msk-movements msk-cmc msk-synergies msk-trials msk-sweep; do
  [ -x "$bin/$t" ] || { echo "sweep_scaling: $bin/$t not found; build first (make build)" >&2; exit 2; }
done
mkdir -p "$OUT"
model="$here/datasets/models/arm16.json"
exp="$OUT/ci-bench.json"
/usr/bin/python3 - "$here/datasets/experiments/ci.json" "$exp" <<'PY'
import json, sys
e = json.load(open(sys.argv[1]))
e["sweep"]["start_grid"]["lattice_step_mm"] = 20.0
e["sweep"]["start_grid"]["band_mm"] = 10.0
json.dump(e, open(sys.argv[2], "w"), indent=2)
PY
a=(--model "$model" --experiment "$exp" --quiet)
"$bin/msk-movements" "${a[@]}" --out "$OUT/movements.h5"
"$bin/msk-cmc" "${a[@]}" --in "$OUT/movements.h5" --out "$OUT/activations.h5"
"$bin/msk-synergies" "${a[@]}" --in "$OUT/activations.h5" "$OUT/movements.h5" --out "$OUT/synergies.h5"
"$bin/msk-trials" "${a[@]}" --condition high-precision --in "$OUT/synergies.h5" "$OUT/activations.h5" \
  --out "$OUT/high-precision.h5"
points=$("$bin/msk-sweep" "${a[@]}" --in "$OUT/synergies.h5" "$OUT/high-precision.h5" --out "$OUT/x.h5" --print-config |
         /usr/bin/python3 -c 'import json, sys; print(json.load(sys.stdin)["points"])')
calc() { /usr/bin/python3 -c "print(round($1, 3))"; }
declare -A wall cpu
for threads in 1 2; do
  load=$(cut -d' ' -f1 /proc/loadavg)
  /usr/bin/time -f '%e %U %S' -o "$OUT/time-$threads.txt" "$bin/msk-sweep" "${a[@]}" --in "$OUT/synergies.h5" \
    "$OUT/high-precision.h5" --out "$OUT/sweep-$threads.h5" --threads "$threads" --force
  read -r w u s < "$OUT/time-$threads.txt"
  wall[$threads]=$w
  cpu[$threads]=$(calc "$u + $s")
  echo "sweep_scaling: $threads thread(s): $points points in $w s wall ($(calc "$points / $w") points/s), CPU ${cpu[$threads]} s, load average before $load"
done
speedup=$(calc "${wall[1]} / ${wall[2]}")
echo "sweep_scaling: speed-up 2 vs 1 thread: ${speedup}x (wall)"
cat > "$OUT/summary.json" <<JSON
{"points": $points, "wall_s": {"1": ${wall[1]}, "2": ${wall[2]}}, "cpu_s": {"1": ${cpu[1]}, "2": ${cpu[2]}},
 "points_per_s": {"1": $(calc "$points / ${wall[1]}"), "2": $(calc "$points / ${wall[2]}")}, "speedup": $speedup}
JSON
