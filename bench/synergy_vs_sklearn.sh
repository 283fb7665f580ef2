#!/usr/bin/env bash
# msk's unconstrained NNMF against scikit-learn's NMF on the same planted
# matrices (16 x 10^4 and 16 x 10^5, rank 4, tolerance 1e-4).
#
#   BUILD=build REPS=5 bench/synergy_vs_sklearn.sh
#
# Needs $BUILD/bench/synergy_nnmf_bench (cmake --build $BUILD --target
# synergy_nnmf_bench) and Debian's python3-sklearn, run with /usr/bin/python3.
# Steps: the bench writes the matrices as .npy; then REPS interleaved rounds,
# each timing msk::Nnmf once (Google Benchmark, one thread, one restart) and
# scikit-learn's solvers cd and mu once (bench/sklearn_nmf.py, both
# orientations, default threads and one thread); the minimum wall time of each configuration
# and of CPU time is compared: ratio = fastest scikit-learn configuration / msk,
# in wall time and in CPU time (the CPU ratio is the one that stays put on a
# machine shared with other jobs; read the wall ratio on an idle one). msk's
# iterations print as "full+coarse" ("6+30c": 6 on all columns after 30 on
# the coarse start, which run on every 8th column). Results go
# to $OUT (default $BUILD/bench/synergy_vs_sklearn): msk_<round>.json, sklearn_*_<round>.json,
# summary.json. docs/synergies.md explains the comparison.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
BUILD="${BUILD:-build}"
REPS="${REPS:-5}"
OUT="${OUT:-$BUILD/bench/synergy_vs_sklearn}"
PY=/usr/bin/python3
bench="$BUILD/bench/synergy_nnmf_bench"
if [ ! -x "$bench" ]; then
  echo "synergy_vs_sklearn: $bench not found; build it: cmake --build $BUILD --target synergy_nnmf_bench" >&2
  exit 2
fi
"$PY" -c 'import sklearn' 2>/dev/null || { echo "synergy_vs_sklearn: $PY has no sklearn (apt install python3-sklearn)" >&2; exit 2; }
mkdir -p "$OUT"

echo "== matrices" >&2
"$bench" --write_matrices="$OUT" >&2

# Interleaved rounds: msk once, then scikit-learn once, REPS times, so that
# both sides sample the same stretch of time (on a shared VM the speed of the
# machine drifts by 2x within minutes; timing one side after the other made
# the ratio swing 3-7x between runs on 16 Dec 2026). Minimum over the rounds.
for r in $(seq 1 "$REPS"); do
  echo "== round $r/$REPS: msk" >&2
  "$bench" --benchmark_filter='^BM_NnmfHals/' --benchmark_repetitions=1 \
    --benchmark_out="$OUT/msk_$r.json" --benchmark_out_format=json >&2
  for n in 10000 100000; do
    echo "== round $r/$REPS: scikit-learn, n = $n" >&2
    "$PY" "$here/sklearn_nmf.py" --matrix "$OUT/planted_16x$n.npy" --repeats 1 \
      > "$OUT/sklearn_${n}_default_threads_$r.json"
    OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 MKL_NUM_THREADS=1 \
      "$PY" "$here/sklearn_nmf.py" --matrix "$OUT/planted_16x$n.npy" --repeats 1 \
      > "$OUT/sklearn_${n}_1_thread_$r.json"
  done
done

"$PY" - "$OUT" "$REPS" <<'EOF'
import json, os, sys
out, reps = sys.argv[1], int(sys.argv[2])
msk_rounds = [json.load(open(os.path.join(out, "msk_%d.json" % r))) for r in range(1, reps + 1)]
msk = msk_rounds[0]
runs = {}
for b in (b for m in msk_rounds for b in m["benchmarks"]):
    if b.get("run_type") != "iteration":
        continue
    name = b["run_name"]
    scale = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}[b["time_unit"]]
    r = runs.setdefault(name, {"wall": [], "cpu": [], "vaf": b["vaf"],
                               "iterations": "%d+%dc" % (b["iterations"], b.get("coarse_iterations", 0))})
    r["wall"].append(b["real_time"] * scale)
    r["cpu"].append(b["cpu_time"] * scale)
summary = {"machine": msk.get("context", {}), "sizes": {}}
print()
print("%-8s %-34s %10s %10s %13s %8s" % ("n", "configuration", "wall s", "cpu s", "VAF", "iter"))
for n in (10000, 100000):
    rows = []
    for name, r in sorted(runs.items()):
        if "/n:%d/" % n in name:
            init = "nndsvda" if "nndsvda:1" in name else "random"
            rows.append({"who": "msk", "config": "msk hals, %s start, 1 thread" % init,
                         "wall": min(r["wall"]), "cpu": min(r["cpu"]), "vaf": r["vaf"],
                         "iterations": r["iterations"]})
    for threads in ("default_threads", "1_thread"):
        merged = {}
        for rnd in range(1, reps + 1):
            sk = json.load(open(os.path.join(out, "sklearn_%d_%s_%d.json" % (n, threads, rnd))))
            for r in sk["results"]:
                key = (r["solver"], r["orientation"])
                if key not in merged:
                    merged[key] = dict(r)
                else:
                    merged[key]["min_time_s"] = min(merged[key]["min_time_s"], r["min_time_s"])
                    merged[key]["min_cpu_time_s"] = min(merged[key]["min_cpu_time_s"], r["min_cpu_time_s"])
        for r in merged.values():
            rows.append({"who": "sklearn",
                         "config": "sklearn %s %s, %s" % (r["solver"], r["orientation"], threads.replace("_", " ")),
                         "wall": r["min_time_s"], "cpu": r["min_cpu_time_s"], "vaf": r["vaf"],
                         "iterations": str(r["n_iter"]), "converged": r["converged"]})
    for row in rows:
        print("%-8d %-34s %10.4f %10.4f %13.9f %8s" % (n, row["config"], row["wall"], row["cpu"],
                                                       row["vaf"], row["iterations"]))
    sklearn_rows = [r for r in rows if r["who"] == "sklearn"]
    sk_wall = min(sklearn_rows, key=lambda r: r["wall"])
    sk_cpu = min(sklearn_rows, key=lambda r: r["cpu"])
    msk_default = next(r for r in rows if r["config"].startswith("msk hals, random"))
    msk_svd = next(r for r in rows if r["config"].startswith("msk hals, nndsvda"))
    entry = {"rows": rows, "fastest_sklearn_wall": sk_wall["config"],
             "fastest_sklearn_cpu": sk_cpu["config"]}
    for key, m in (("msk_random_start", msk_default), ("msk_nndsvda_start", msk_svd)):
        entry[key] = {"wall_ratio": sk_wall["wall"] / m["wall"], "cpu_ratio": sk_cpu["cpu"] / m["cpu"],
                      "vaf_msk": m["vaf"], "vaf_sklearn": max(sk_wall["vaf"], sk_cpu["vaf"]),
                      "vaf_equal_or_better": m["vaf"] >= max(sk_wall["vaf"], sk_cpu["vaf"])}
    summary["sizes"][str(n)] = entry
    print("%-8d fastest scikit-learn: %s (wall), %s (CPU)" % (n, sk_wall["config"], sk_cpu["config"]))
    for key, label in (("msk_random_start", "random start"), ("msk_nndsvda_start", "NNDSVDa start")):
        e = entry[key]
        print("%-8d msk (%s): %.1fx faster in wall time, %.1fx in CPU time; VAF msk %.9f vs sklearn %.9f -> %s" % (
            n, label, e["wall_ratio"], e["cpu_ratio"], e["vaf_msk"], e["vaf_sklearn"],
            "equal or better" if e["vaf_equal_or_better"] else "WORSE"))
    print()
json.dump(summary, open(os.path.join(out, "summary.json"), "w"), indent=1)
print("summary: %s" % os.path.join(out, "summary.json"))
EOF
