#!/usr/bin/python3
"""scikit-learn's NMF on a matrix written by synergy_nnmf_bench --write_matrices.

Run with Debian's interpreter (/usr/bin/python3, package python3-sklearn), not
whatever python3 is first on PATH. Prints one JSON document on stdout:

  {"matrix": ..., "shape": [m, n], "rank": r, "tol": t, "sklearn": version,
   "threads": {...}, "results": [{"solver": "cd", "orientation": "A", "init": ...,
   "times_s": [...], "min_time_s": x, "cpu_times_s": [...], "min_cpu_time_s": x,
   "vaf": x, "n_iter": k, "converged": bool}, ...]}

Time = wall time (time.perf_counter) and CPU time of the process (all threads,
time.process_time) of NMF(...).fit_transform(X), the whole factorisation
including scikit-learn's initialisation, as msk's benchmark times the whole
msk::Nnmf call. VAF = 1 - ||A - W H||_F^2 / ||A||_F^2
(uncentered, as msk). Orientation "A" factorises the m x n matrix as msk does
(scikit-learn's W is m x r); "At" factorises its transpose, which is
sometimes faster for scikit-learn's solvers, so both are tried and the
fastest counts.
"""
import argparse
import json
import sys
import time
import warnings

import numpy as np
import sklearn
from sklearn.decomposition import NMF
from sklearn.exceptions import ConvergenceWarning


def thread_info():
    try:
        from threadpoolctl import threadpool_info
        return [{k: d.get(k) for k in ("internal_api", "num_threads", "version")}
                for d in threadpool_info()]
    except Exception as error:  # threadpoolctl is optional
        return [{"error": str(error)}]


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--matrix", required=True, help=".npy file (m x n, float64, >= 0)")
    parser.add_argument("--rank", type=int, default=4)
    parser.add_argument("--tol", type=float, default=1e-4)
    parser.add_argument("--max-iter", type=int, default=1000)
    parser.add_argument("--init", default="nndsvda",
                        help="scikit-learn init (its default for rank <= min(m, n): nndsvda)")
    parser.add_argument("--solvers", default="cd,mu")
    parser.add_argument("--orientations", default="A,At")
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()

    A = np.load(args.matrix)
    if A.ndim != 2 or not np.all(np.isfinite(A)) or A.min() < 0:
        sys.exit(f"{args.matrix}: expected a finite non-negative 2-D matrix")
    a2 = float(np.sum(A * A))
    results = []
    for solver in args.solvers.split(","):
        for orientation in args.orientations.split(","):
            X = np.ascontiguousarray(A if orientation == "A" else A.T)
            times, cpu_times, vaf, n_iter, converged = [], [], None, None, True
            for _ in range(args.repeats):
                model = NMF(n_components=args.rank, solver=solver, tol=args.tol,
                            max_iter=args.max_iter, init=args.init, random_state=0)
                with warnings.catch_warnings(record=True) as caught:
                    warnings.simplefilter("always", ConvergenceWarning)
                    start, start_cpu = time.perf_counter(), time.process_time()
                    W = model.fit_transform(X)
                    times.append(time.perf_counter() - start)
                    cpu_times.append(time.process_time() - start_cpu)
                converged = not any(issubclass(w.category, ConvergenceWarning) for w in caught)
                H = model.components_
                vaf = 1.0 - float(np.sum((X - W @ H) ** 2)) / a2
                n_iter = int(model.n_iter_)
            results.append({"solver": solver, "orientation": orientation, "init": args.init,
                            "times_s": times, "min_time_s": min(times),
                            "cpu_times_s": cpu_times, "min_cpu_time_s": min(cpu_times), "vaf": vaf,
                            "n_iter": n_iter, "converged": converged})
    json.dump({"matrix": args.matrix, "shape": list(A.shape), "rank": args.rank,
               "tol": args.tol, "sklearn": sklearn.__version__, "numpy": np.__version__,
               "threads": thread_info(), "results": results}, sys.stdout, indent=1)
    sys.stdout.write("\n")


if __name__ == "__main__":
    main()
