#!/usr/bin/env python3
"""coarsening_figure.py OUT.png RUN_DIR... [--from T]: the band wavelength
L = 2 pi / <k> of several runs (seeds) against t, on a logarithmic t axis,
with the seed mean over their common times and the logarithmic and power-law
fits of that mean (studies/2026-12-16-coarsening/coarsening_fit.py computes L and the fits the
same way: ten samples a decade, least squares, RSS of L itself, AIC).

Prints, per run and for the mean, the fits over T_from <= t (default 2500,
the paper's first Fig. 5 time) and which fits better. Needs numpy and
matplotlib (Debian's python3-numpy, python3-matplotlib).
"""
import argparse
import csv
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from coarsening_fit import fit, wavelengths  # noqa: E402


def load(run):
    rho = np.load(os.path.join(run, "rho_y.npy"))
    with open(os.path.join(run, "timeseries.csv")) as f:
        rows = list(csv.DictReader(f))
    n = min(len(rows), rho.shape[0])
    t = np.array([float(r["t"]) for r in rows[:n]])
    return t, wavelengths(rho[:n].astype(np.float64))


def thin(t, t_from):
    """Indices of the samples nearest to ten log-spaced times a decade."""
    idx = np.flatnonzero(t >= t_from)
    if len(idx) < 4:
        return idx
    want = np.geomspace(t[idx[0]], t[idx[-1]],
                        int(10 * math.log10(t[idx[-1]] / t[idx[0]])) + 1)
    return np.unique([idx[int(np.argmin(np.abs(t[idx] - w)))] for w in want])


def describe(name, t, L, t_from):
    sel = thin(t, t_from)
    sel = sel[np.isfinite(L[sel])]
    if len(sel) < 4:
        print(f"{name}: fewer than 4 samples from t = {t_from:g}")
        return None
    f = fit(t[sel], L[sel])
    (a, b), rss_l, r2_l = f["log"]
    (c, alpha), rss_p, r2_p = f["power"]
    daic = len(sel) * math.log(rss_l / rss_p) if rss_l > 0 and rss_p > 0 else math.nan
    verdict = ("indistinguishable" if abs(daic) < 2
               else "power fits better" if daic > 0 else "log fits better")
    print(f"{name}: {len(sel)} samples, t = {t[sel][0]:.0f}..{t[sel][-1]:.0f}: "
          f"log b = {b:.2f} (R^2 {r2_l:.3f}), power alpha = {alpha:.3f} "
          f"(R^2 {r2_p:.3f}), AIC(log) - AIC(power) = {daic:.1f}: {verdict}")
    return f, sel


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("png")
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--from", dest="t_from", type=float, default=2500)
    ap.add_argument("--title", default="band wavelength against time")
    a = ap.parse_args()
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    series = [(run, *load(run)) for run in a.runs]
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for run, t, L in series:
        ax.plot(t[t > 0], L[t > 0], lw=0.6, alpha=0.45, color="grey")
        describe(os.path.basename(os.path.normpath(run)) or run, t, L, a.t_from)
    # The mean over the times every run has.
    common = series[0][1]
    for _, t, _ in series[1:]:
        common = np.intersect1d(common, t)
    Ls = np.array([np.interp(common, t, L) for _, t, L in series])
    mean = Ls.mean(axis=0)
    label = f"mean of {len(series)} run{'s' if len(series) > 1 else ''}"
    ax.plot(common[common > 0], mean[common > 0], color="black", lw=1.5,
            label=label)
    got = describe(label, common, mean, a.t_from)
    if got is not None:
        f, sel = got
        tt = np.geomspace(common[sel][0], common[sel][-1], 200)
        (la, lb), _, r2l = f["log"]
        (pc, pa), _, r2p = f["power"]
        ax.plot(tt, la + lb * np.log(tt), "--", color="tab:blue",
                label=f"log: {la:.1f} + {lb:.2f} ln t (R² {r2l:.3f})")
        ax.plot(tt, pc * tt ** pa, ":", color="tab:red", lw=2,
                label=f"power: {pc:.2f} t^{pa:.3f} (R² {r2p:.3f})")
    ax.set_xscale("log")
    ax.set_xlabel("t (steps)")
    ax.set_ylabel("wavelength 2π/<k> (cells)")
    ax.set_title(a.title, fontsize=10)
    ax.legend(fontsize=8, loc="upper left")
    fig.tight_layout()
    fig.savefig(a.png, dpi=110)
    return 0


if __name__ == "__main__":
    sys.exit(main())
