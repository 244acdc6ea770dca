#!/usr/bin/env python3
"""coarsening_fit.py RUN_DIR [--from T] [--to T]: the band wavelength of a
run against time, fitted to a logarithm and to a power law.

The wavelength of each sample of rho_y.npy is 2 pi / <k>, <k> the mean
wavenumber of the power spectrum of rho(y) - mean (k > 0, weighted by the
power): unlike k* (the spectrum's maximum, which only takes the values
2 pi m / ny) it changes smoothly as bands merge. The fits, over the samples
with T_from <= t <= T_to (default: from 2500, the paper's first Fig. 5
time, to the last sample):

  log:   L = a + b ln t          (least squares in L)
  power: L = c t^alpha           (least squares in ln L)

Both are judged in the same currency, the residual sum of squares of L
itself, with R^2 and the Akaike information criterion (two parameters
each, so the AIC difference is n ln(RSS_log / RSS_power)); the one with the
lower RSS fits better, and an AIC difference under 2 means the data do not
tell them apart. The samples, evenly spaced in t, are thinned to the ten
nearest to logarithmically spaced times a decade (--every-sample: all), so
each decade weighs alike; neighbouring samples are correlated, so read the
AIC as a ranking, not a probability. Prints a table of L(t) at logarithmically spaced times and
the two fits; --csv FILE writes t, L, n_bands for a figure.

Needs numpy (Debian's python3-numpy).
"""
import argparse
import csv
import math
import sys

import numpy as np


def wavelengths(rho):
    """2 pi / <k> for each row of rho (samples x ny)."""
    ny = rho.shape[1]
    dev = rho - rho.mean(axis=1, keepdims=True)
    power = np.abs(np.fft.rfft(dev, axis=1)) ** 2
    k = 2 * math.pi * np.arange(power.shape[1]) / ny
    power, k = power[:, 1:], k[1:]
    total = power.sum(axis=1)
    mean_k = np.where(total > 0, (power * k).sum(axis=1) / np.where(total > 0, total, 1), np.nan)
    return 2 * math.pi / mean_k


def fit(t, L):
    """The two fits: dict of name -> (params, rss, r2)."""
    out = {}
    lt = np.log(t)
    b, a = np.polyfit(lt, L, 1)
    pred = a + b * lt
    out["log"] = ((a, b), float(((L - pred) ** 2).sum()))
    alpha, lnc = np.polyfit(lt, np.log(L), 1)
    pred = math.exp(lnc) * t ** alpha
    out["power"] = ((math.exp(lnc), alpha), float(((L - pred) ** 2).sum()))
    tss = float(((L - L.mean()) ** 2).sum())
    return {name: (p, rss, 1 - rss / tss if tss > 0 else float("nan"))
            for name, (p, rss) in out.items()}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("run")
    ap.add_argument("--from", dest="t_from", type=float, default=2500)
    ap.add_argument("--to", dest="t_to", type=float, default=math.inf)
    ap.add_argument("--csv")
    ap.add_argument("--every-sample", action="store_true",
                    help="fit every sample, not 10 a decade")
    a = ap.parse_args()
    rho = np.load(f"{a.run}/rho_y.npy")
    with open(f"{a.run}/timeseries.csv") as f:
        rows = list(csv.DictReader(f))
    n = min(len(rows), rho.shape[0])
    t = np.array([float(r["t"]) for r in rows[:n]])
    bands = np.array([float(r["n_bands"]) for r in rows[:n]])
    L = wavelengths(rho[:n].astype(np.float64))
    if a.csv:
        with open(a.csv, "w") as f:
            f.write("t,wavelength,n_bands\n")
            for ti, li, bi in zip(t, L, bands):
                f.write(f"{ti:.0f},{li:.6g},{bi:.0f}\n")
    print(f"{a.run}: {n} samples, t = {t[0]:.0f} .. {t[-1]:.0f}, ny = {rho.shape[1]}")
    print(f"{'t':>10} {'wavelength':>11} {'n_bands':>8}")
    for target in [10 ** (e / 4) for e in range(8, 28)]:
        i = int(np.argmin(np.abs(t - target)))
        if abs(t[i] - target) <= 0.2 * target:
            print(f"{t[i]:10.0f} {L[i]:11.2f} {bands[i]:8.0f}")
    sel = (t >= a.t_from) & (t <= a.t_to) & np.isfinite(L)
    if sel.sum() >= 4 and not a.every_sample:
        # Samples are evenly spaced in t, so a fit over all of them is
        # ruled by the last decade; the samples nearest to 10 times a
        # decade weigh each decade alike.
        idx = np.flatnonzero(sel)
        want = np.geomspace(t[idx[0]], t[idx[-1]],
                            int(10 * math.log10(t[idx[-1]] / t[idx[0]])) + 1)
        keep = np.unique([idx[int(np.argmin(np.abs(t[idx] - w)))] for w in want])
        sel = np.zeros_like(sel)
        sel[keep] = True
    if sel.sum() < 4:
        print("fewer than 4 samples in the fit window", file=sys.stderr)
        return 2
    fits = fit(t[sel], L[sel])
    m = int(sel.sum())
    print(f"fits over {t[sel][0]:.0f} <= t <= {t[sel][-1]:.0f} ({m} samples):")
    (a0, b0), rss_log, r2_log = fits["log"]
    (c0, alpha), rss_pow, r2_pow = fits["power"]
    print(f"  log:   L = {a0:.3f} + {b0:.3f} ln t        RSS {rss_log:.4g}  R^2 {r2_log:.4f}")
    print(f"  power: L = {c0:.3f} t^{alpha:.4f}          RSS {rss_pow:.4g}  R^2 {r2_pow:.4f}")
    daic = m * math.log(rss_log / rss_pow) if rss_pow > 0 and rss_log > 0 else float("nan")
    better = "power" if daic > 0 else "log"
    verdict = "indistinguishable (|dAIC| < 2)" if abs(daic) < 2 else f"{better} fits better"
    print(f"  AIC(log) - AIC(power) = {daic:.2f}: {verdict}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
