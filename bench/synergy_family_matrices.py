#!/usr/bin/python3
"""Matrices of the synergy benchmark family (bench/synergy_family.py; docs/synergies.md §7).

    /usr/bin/python3 bench/synergy_family_matrices.py --out DIR --kinds planted,collinear \
        --sizes 1000,10000 [--rows 16] [--seed 2026]

writes DIR/<kind>_16x<n>.h5 (dataset /A, 16 x n float64, rows = muscles) and the same
matrix as DIR/<kind>_16x<n>.npy, so that msk-synergies and scikit-learn read identical
numbers. Every matrix is drawn from numpy.random.default_rng(seed, kind, n): rerunning
gives the same bytes. The kinds (all 16 x n, non-negative):

  planted    well separated: W = U(0,1]^{16x4}, each column with 8 of its 16 entries
             zeroed (disjoint-ish supports), H = U(0,1] with 30 % zeros, plus 5 % Gaussian
             noise (sigma = 0.05 rms(WH)), clipped at 0 (the recipe of MakePlantedNnmf).
  collinear  U(0,1)^{16x4} . U(0,1)^{4xn} + 1 % Gaussian noise (sigma = 0.01 rms): all
             factors positive, columns of W nearly collinear (the case of issue 15).
  sparse     W = U(0,1) with 60 % zeros, H = U(0,1) with 90 % zeros: about 85 % of A is
             exactly 0; the non-zeros get 1 % multiplicative noise.
  heavytail  the planted factors without zeros plus Student-t noise with 1.5 degrees of
             freedom (infinite variance) at scale 0.05 rms(WH), clipped at 0.
  emg        EMG-like envelopes at 1 kHz: 4 drives made of random bursts (0.2-1.5 s,
             smooth on/off), each muscle's raw signal = sum_k W_ik drive_k(t) . N(0,1)
             plus 2 % background noise, full-wave rectified and low-pass filtered
             (2nd-order Butterworth, 6 Hz, filtfilt), clipped at 0.
"""
import argparse
import os
import zlib

import h5py
import numpy as np

KINDS = ("planted", "collinear", "sparse", "heavytail", "emg")


def rng_for(seed, kind, n):
    return np.random.default_rng([seed, zlib.crc32(kind.encode()), n])


def make(kind, m, n, seed):
    rng = rng_for(seed, kind, n)
    k = 4
    if kind == "planted":
        W = 1.0 - rng.random((m, k))
        for c in range(k):
            W[rng.permutation(m)[: m // 2], c] = 0.0
        H = 1.0 - rng.random((k, n))
        H[rng.random((k, n)) < 0.3] = 0.0
        clean = W @ H
        sigma = 0.05 * np.sqrt(np.mean(clean ** 2))
        return np.maximum(0.0, clean + sigma * rng.standard_normal((m, n)))
    if kind == "collinear":
        clean = rng.random((m, k)) @ rng.random((k, n))
        sigma = 0.01 * np.sqrt(np.mean(clean ** 2))
        return np.maximum(0.0, clean + sigma * rng.standard_normal((m, n)))
    if kind == "sparse":
        W = rng.random((m, k))
        W[rng.random((m, k)) < 0.6] = 0.0
        H = rng.random((k, n))
        H[rng.random((k, n)) < 0.9] = 0.0
        clean = W @ H
        return np.maximum(0.0, clean * (1.0 + 0.01 * rng.standard_normal((m, n))))
    if kind == "heavytail":
        clean = (1.0 - rng.random((m, k))) @ (1.0 - rng.random((k, n)))
        scale = 0.05 * np.sqrt(np.mean(clean ** 2))
        return np.maximum(0.0, clean + scale * rng.standard_t(1.5, size=(m, n)))
    if kind == "emg":
        from scipy.signal import butter, filtfilt
        fs = 1000.0
        drive = np.zeros((k, n))
        for c in range(k):
            t = int(rng.integers(0, 500))
            while t < n:
                length = int(rng.uniform(0.2, 1.5) * fs)
                ramp = np.sin(np.linspace(0.0, np.pi, length)) ** 2
                end = min(n, t + length)
                drive[c, t:end] += rng.uniform(0.3, 1.0) * ramp[: end - t]
                t = end + int(rng.uniform(0.1, 1.0) * fs)
        W = rng.random((m, k)) ** 2
        raw = (W @ drive) * rng.standard_normal((m, n)) + 0.02 * rng.standard_normal((m, n))
        b, a = butter(2, 6.0 / (fs / 2.0))
        env = filtfilt(b, a, np.abs(raw), axis=1, padlen=min(n - 1, 300))
        return np.maximum(0.0, env)
    raise SystemExit("unknown kind %s (known: %s)" % (kind, ", ".join(KINDS)))


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--out", required=True)
    p.add_argument("--kinds", default=",".join(KINDS))
    p.add_argument("--sizes", default="1000,10000,100000")
    p.add_argument("--rows", type=int, default=16)
    p.add_argument("--seed", type=int, default=2026)
    args = p.parse_args()
    os.makedirs(args.out, exist_ok=True)
    for kind in args.kinds.split(","):
        for n in (int(s) for s in args.sizes.split(",")):
            base = os.path.join(args.out, "%s_%dx%d" % (kind, args.rows, n))
            if os.path.exists(base + ".h5") and os.path.exists(base + ".npy"):
                continue
            A = np.ascontiguousarray(make(kind, args.rows, n, args.seed), dtype=np.float64)
            assert np.all(np.isfinite(A)) and A.min() >= 0.0 and A.max() > 0.0
            np.save(base + ".npy", A)
            with h5py.File(base + ".h5.tmp", "w") as f:
                f.create_dataset("A", data=A)
            os.replace(base + ".h5.tmp", base + ".h5")
            print("%s.h5  zeros %.1f %%  max/mean %.1f" % (base, 100.0 * np.mean(A == 0.0), A.max() / A.mean()))


if __name__ == "__main__":
    main()
