#!/usr/bin/python3
"""The synergy solver's benchmark family against scikit-learn (docs/synergies.md §7).

    /usr/bin/python3 bench/synergy_family.py --build build [--before DIR] --out OUT \
        [--kinds planted,collinear,sparse,heavytail,emg] [--sizes 1000,10000,100000]
        [--ranks 2,4,8] [--big 1000000:collinear,planted:4] [--rounds 3]

Run with Debian's /usr/bin/python3 (python3-sklearn, h5py). Takes 25-40 min for the default
family on a shared 2-core VM. Per case (kind x size x rank):

1. Matrices: bench/synergy_family_matrices.py writes OUT/matrices/<kind>_16x<n>.{h5,npy}
   (same numbers in both files).
2. scikit-learn's configuration: every one of {cd, mu} x {16xn, nx16} x {random, nndsvda}
   (tol 1e-4 = its default, max_iter 1000, random_state 0) runs once in one process;
   the fastest fit_transform counts. For the --big sizes only cd is tried (mu was never
   the fastest at 10^5, see the calibration files).
3. REPS interleaved rounds, each: msk-synergies as a process, msk::Nnmf in-process
   ($BUILD/bench/synergy_nnmf_bench --factorise, the same options as the CLI: tolerance
   1e-6, 1 restart, 1 thread, seed 1) and the same call at --tolerance=1e-4 (scikit-learn's
   tol), the same three for the --before binaries if given, and scikit-learn's chosen
   configuration (in a python process started once, which imports sklearn once: reads the
   .h5 with h5py, fit_transform, writes W and H to .h5, as msk-synergies reads and writes).
   From round 2 on, a call that took < 0.1 s in round 1 is repeated 5 times in its process
   and the minimum taken; a case whose msk call takes > 5 s gets one round only. Medians
   over the rounds. In round 1 only, scikit-learn also runs as a fresh process
   (this script with --sklearn-worker) for the process time.
   - "call" time: msk::Nnmf (incl. input checks, starts, direct VAF) vs fit_transform (incl.
     its initialisation): the solver alone, the same way on both sides.
   - "process" time: the whole process (msk-synergies --in-matrix F:/A --rank k --restarts 1
     --threads 1 --out X, incl. HDF5 read/write and provenance) vs the whole python process
     (interpreter start and the import of numpy/h5py/sklearn included: 1-8 s on the shared
     VM, which the call ratio does not count), round 1 only.
4. VAF of both (uncentered, 1 - ||A - WH||^2/||A||^2); the ratio stands only where msk's VAF
   >= scikit-learn's (column "msk VAF >= sk").

Results: OUT/results.json (every timing) and OUT/table.md (the table of docs/synergies.md).
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))


# ----------------------------------------------------------------- scikit-learn worker
def sklearn_fit(A, rank, solver, orientation, init):
    import warnings
    import numpy as np
    from sklearn.decomposition import NMF
    from sklearn.exceptions import ConvergenceWarning
    X = np.ascontiguousarray(A if orientation == "A" else A.T)
    model = NMF(n_components=rank, solver=solver, tol=1e-4, max_iter=1000, init=init, random_state=0)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", ConvergenceWarning)
        start = time.perf_counter()
        W = model.fit_transform(X)
        elapsed = time.perf_counter() - start
    H = model.components_
    vaf = 1.0 - float(np.sum((X - W @ H) ** 2)) / float(np.sum(X * X))
    converged = not any(issubclass(w.category, ConvergenceWarning) for w in caught)
    if orientation == "At":
        W, H = H.T, W.T
    return W, H, {"solver": solver, "orientation": orientation, "init": init, "fit_s": elapsed,
                  "vaf": vaf, "n_iter": int(model.n_iter_), "converged": converged}


def server():
    """Reads JSON requests (one a line) on stdin, answers one JSON line each."""
    import h5py
    for line in sys.stdin:
        req = json.loads(line)
        with h5py.File(req["matrix"], "r") as f:
            A = f["A"][()]
        if req.get("calibrate"):
            out = []
            for solver in req["solvers"].split(","):
                for orientation in ("A", "At"):
                    for init in ("random", "nndsvda"):
                        out.append(sklearn_fit(A, req["rank"], solver, orientation, init)[2])
        else:
            fits = [sklearn_fit(A, req["rank"], req["solver"], req["orientation"], req["init"])
                    for _ in range(req.get("reps", 1))]
            W, H, out = fits[-1]
            out["fit_s"] = min(f[2]["fit_s"] for f in fits)
            with h5py.File(req["out"], "w") as f:
                f.create_dataset("W", data=W)
                f.create_dataset("H", data=H)
                f.attrs["vaf"] = out["vaf"]
        sys.stdout.write(json.dumps(out) + "\n")
        sys.stdout.flush()


def worker(args):
    import h5py
    with h5py.File(args.matrix, "r") as f:
        A = f["A"][()]
    if args.calibrate:
        out = []
        for solver in args.solvers.split(","):
            for orientation in ("A", "At"):
                for init in ("random", "nndsvda"):
                    out.append(sklearn_fit(A, args.rank, solver, orientation, init)[2])
        json.dump(out, sys.stdout)
        return
    W, H, info = sklearn_fit(A, args.rank, args.solver, args.orientation, args.init)
    with h5py.File(args.out, "w") as f:
        f.create_dataset("W", data=W)
        f.create_dataset("H", data=H)
        f.attrs["vaf"] = info["vaf"]
    json.dump(info, sys.stdout)


# ----------------------------------------------------------------- driver
def run(cmd, env=None):
    start = time.perf_counter()
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)
    elapsed = time.perf_counter() - start
    if p.returncode != 0:
        raise SystemExit("failed (%d): %s\n%s" % (p.returncode, " ".join(cmd), p.stderr[-2000:]))
    return elapsed, p.stdout


def msk_process(binary, h5, rank, out):
    t, _ = run([binary, "--in-matrix", h5 + ":/A", "--rank", str(rank), "--restarts", "1", "--threads", "1",
                "--out", out, "--force", "--quiet"])
    return t


def msk_call(bench, npy, rank, tolerance=None, reps=1):
    cmd = [bench, "--factorise=" + npy, "--rank=%d" % rank, "--reps=%d" % reps]
    if tolerance:
        cmd.append("--tolerance=%g" % tolerance)
    _, text = run(cmd)
    return json.loads(text)


class Server:
    def __init__(self, script):
        self.p = subprocess.Popen(["/usr/bin/python3", script, "--sklearn-server"], stdin=subprocess.PIPE,
                                  stdout=subprocess.PIPE, text=True)

    def ask(self, **req):
        self.p.stdin.write(json.dumps(req) + "\n")
        self.p.stdin.flush()
        line = self.p.stdout.readline()
        if not line:
            raise SystemExit("the scikit-learn server died")
        return json.loads(line)


def fmt_s(x):
    return "%.3g s" % x if x >= 1 else "%.3g ms" % (1e3 * x)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--sklearn-worker", action="store_true", help=argparse.SUPPRESS)
    p.add_argument("--sklearn-server", action="store_true", help=argparse.SUPPRESS)
    p.add_argument("--calibrate", action="store_true", help=argparse.SUPPRESS)
    p.add_argument("--matrix"), p.add_argument("--rank", type=int), p.add_argument("--solver")
    p.add_argument("--orientation"), p.add_argument("--init"), p.add_argument("--solvers", default="cd,mu")
    p.add_argument("--build", default="build")
    p.add_argument("--before", help="directory with msk-synergies and synergy_nnmf_bench of an older build")
    p.add_argument("--out", default=None)
    p.add_argument("--kinds", default="planted,collinear,sparse,heavytail,emg")
    p.add_argument("--sizes", default="1000,10000,100000")
    p.add_argument("--ranks", default="2,4,8")
    p.add_argument("--big", default="1000000:collinear,planted:4",
                   help="SIZE:KIND,KIND:RANK,RANK (only cd tried for scikit-learn); '' for none")
    p.add_argument("--rounds", type=int, default=3)
    args = p.parse_args()
    if args.sklearn_worker:
        return worker(args)
    if args.sklearn_server:
        return server()

    out = args.out or os.path.join(args.build, "bench", "synergy_family")
    mats = os.path.join(out, "matrices")
    os.makedirs(mats, exist_ok=True)
    sides = {"after": (os.path.join(args.build, "bin", "msk-synergies"),
                       os.path.join(args.build, "bench", "synergy_nnmf_bench"))}
    if args.before:
        sides["before"] = (os.path.join(args.before, "msk-synergies"), os.path.join(args.before, "synergy_nnmf_bench"))
    cases = [(k, int(n), int(r), "cd,mu") for n in args.sizes.split(",") for k in args.kinds.split(",")
             for r in args.ranks.split(",")]
    if args.big:
        size, kinds, ranks = args.big.split(":")
        cases += [(k, int(size), int(r), "cd") for k in kinds.split(",") for r in ranks.split(",")]
    by_size = {}
    for k, n, _, _ in cases:
        by_size.setdefault(n, set()).add(k)
    for n, kinds in sorted(by_size.items()):
        subprocess.run(["/usr/bin/python3", os.path.join(HERE, "synergy_family_matrices.py"), "--out", mats,
                        "--kinds", ",".join(sorted(kinds)), "--sizes", str(n)], check=True)

    results_path = os.path.join(out, "results.json")
    results = json.load(open(results_path)) if os.path.exists(results_path) else {}
    me = os.path.abspath(__file__)
    sk = Server(me)
    for kind, n, rank, solvers in cases:
        key = "%s/%d/%d" % (kind, n, rank)
        if key in results and results[key].get("done"):
            continue
        base = os.path.join(mats, "%s_16x%d" % (kind, n))
        h5, npy = base + ".h5", base + ".npy"
        print("== %s: scikit-learn calibration (%s)" % (key, solvers), file=sys.stderr, flush=True)
        calib = sk.ask(matrix=h5, rank=rank, solvers=solvers, calibrate=True)
        best = min(calib, key=lambda c: c["fit_s"])
        entry = {"kind": kind, "n": n, "rank": rank, "calibration": calib, "sklearn_config": best,
                 "rounds": []}
        # Short calls: the minimum of `reps` calls in the same process per round (a single
        # call of a few ms is at the mercy of the scheduler on the shared VM).
        # Round 1 calls once; later rounds repeat a call 5 times if it took < 0.1 s in round 1.
        # A case whose msk call takes > 5 s (over-parameterised ranks at tolerance 1e-6) gets
        # one round only: its ratio is far below 1 whatever the noise.
        short = {}

        def reps_for(what):
            return 5 if short.get(what) else 1
        rounds = args.rounds
        rnd = 0
        while rnd < rounds:
            row = {}
            for side, (cli, bench) in sides.items():
                row[side + "_process_s"] = msk_process(cli, h5, rank, os.path.join(out, "msk_out.h5"))
                call = msk_call(bench, npy, rank, reps=reps_for(side))
                row[side + "_call_s"] = call["time_s"]
                row[side + "_vaf"] = call["vaf"]
                row[side + "_info"] = call
                call = msk_call(bench, npy, rank, 1e-4, reps=reps_for(side + "4"))
                row[side + "_tol4_call_s"] = call["time_s"]
                row[side + "_tol4_vaf"] = call["vaf"]
                row[side + "_tol4_info"] = call
            info = sk.ask(matrix=h5, rank=rank, solver=best["solver"], orientation=best["orientation"],
                          init=best["init"], out=os.path.join(out, "sk_out.h5"), reps=reps_for("sk"))
            row["sklearn_call_s"] = info["fit_s"]
            row["sklearn_vaf"] = info["vaf"]
            if rnd == 0:
                t, _ = run(["/usr/bin/python3", me, "--sklearn-worker", "--matrix", h5, "--rank", str(rank),
                            "--solver", best["solver"], "--orientation", best["orientation"],
                            "--init", best["init"], "--out", os.path.join(out, "sk_out.h5")])
                entry["sklearn_process_s"] = t
            if rnd == 0:
                for side in sides:
                    short[side] = row[side + "_call_s"] < 0.1
                    short[side + "4"] = row[side + "_tol4_call_s"] < 0.1
                short["sk"] = row["sklearn_call_s"] < 0.1
                if max(row[side + "_call_s"] for side in sides) > 5.0:
                    rounds = 1
            entry["rounds"].append(row)
            rnd += 1
            print("   round %d: %s" % (rnd, {k: round(v, 4) for k, v in row.items() if k.endswith("_s")}),
                  file=sys.stderr, flush=True)
        med = {}
        for k in entry["rounds"][0]:
            if k.endswith("_s"):
                med[k] = statistics.median(r[k] for r in entry["rounds"])
        med["sklearn_process_s"] = entry["sklearn_process_s"]
        # msk's process time in round 1 too, to compare like with like.
        for side in sides:
            med[side + "_process1_s"] = entry["rounds"][0][side + "_process_s"]
        entry["median"] = med
        entry["done"] = True
        results[key] = entry
        json.dump(results, open(results_path + ".tmp", "w"), indent=1)
        os.replace(results_path + ".tmp", results_path)
    write_table(results, os.path.join(out, "table.md"), "before" in sides)


def write_table(results, path, with_before):
    b = " (before)" if with_before else ""
    lines = ["| kind | 16×n | rank | msk call | scikit-learn call, config | ratio" + b
             + " | VAF msk / scikit-learn | msk at tol 1e-4: ratio" + b + ", VAF | process ratio |",
             "| --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    for key, e in sorted(results.items(), key=lambda kv: (kv[1]["n"], kv[1]["kind"], kv[1]["rank"])):
        m, c = e["median"], e["sklearn_config"]
        vaf_msk = e["rounds"][0]["after_vaf"]
        vaf_t4 = e["rounds"][0]["after_tol4_vaf"]
        vaf_sk = statistics.median(r["sklearn_vaf"] for r in e["rounds"])
        cfg = "%s %s %s" % (c["solver"], "16×n" if c["orientation"] == "A" else "n×16", c["init"])

        def ratio(side, what):
            return m["sklearn_call_s"] / m[side + what]

        def mark(v):
            return "" if v >= vaf_sk else " ✗"
        rb = " (%.1f×)" % ratio("before", "_call_s") if with_before else ""
        r4b = " (%.1f×)" % ratio("before", "_tol4_call_s") if with_before else ""
        lines.append("| %s | 10^%d | %d | %s | %s, %s | **%.1f×**%s%s | %.7f / %.7f | %.1f×%s, %.7f%s | %.1f× |" % (
            e["kind"], len(str(e["n"])) - 1, e["rank"], fmt_s(m["after_call_s"]), fmt_s(m["sklearn_call_s"]), cfg,
            ratio("after", "_call_s"), rb, mark(vaf_msk), vaf_msk, vaf_sk,
            ratio("after", "_tol4_call_s"), r4b, vaf_t4, mark(vaf_t4),
            m["sklearn_process_s"] / m["after_process1_s"]))
    open(path, "w").write("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
