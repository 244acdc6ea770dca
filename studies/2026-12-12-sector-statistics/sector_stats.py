#!/usr/bin/python3
"""sector_stats.py: the statistics of studies/2026-12-12-sector-statistics/sector-study.sh.

    sector_stats.py [--early] DIR MODE [MODE ...]

DIR/MODE/seed*/ hold one drumca run each (timeseries.csv, profile_h.csv,
h_xy.npy, rho_y.npy, run.json). The first MODE is the reference (serial).
--early: runs of 100 steps; only the samples t = 50 and 100 are compared.

For every quantity it prints, per mode, the mean and the standard deviation
over the seeds (ddof 1), and for every other mode the difference of the
means from the reference, Delta, and z = Delta / sqrt(sd_ref^2 / n_ref +
sd^2 / n), the difference in units of its own standard error (Welch). With 8
seeds per mode a |z| above about 2.1 is two-sided p < 0.05 (t with about 14
degrees of freedom); among the ~40 comparisons printed, two such are what
chance alone gives. The runs of one seed share their initial state (stream
0) in every mode, which makes the modes positively correlated at early
times and this z conservative there.
"""
import glob
import json
import os
import sys

import numpy as np


def load_run(path):
    ts = np.genfromtxt(os.path.join(path, "timeseries.csv"), delimiter=",",
                       names=True)
    prof = np.genfromtxt(os.path.join(path, "profile_h.csv"), delimiter=",",
                         names=True)
    with open(os.path.join(path, "run.json")) as f:
        info = json.load(f)
    return {"ts": ts, "profile": prof["h_mean"], "info": info,
            "h_xy": np.load(os.path.join(path, "h_xy.npy")),
            "rho_y": np.load(os.path.join(path, "rho_y.npy"))}


def load_mode(root, mode):
    paths = sorted(glob.glob(os.path.join(root, mode, "seed*")),
                   key=lambda p: int(p.rsplit("seed", 1)[1]))
    if not paths:
        sys.exit(f"sector_stats: no runs under {os.path.join(root, mode)}")
    return [load_run(p) for p in paths]


def at(run, column, t):
    ts = run["ts"]
    i = np.nonzero(ts["t"] == t)[0]
    if len(i) != 1:
        sys.exit(f"sector_stats: no sample at t = {t}")
    return float(ts[column][i[0]])


def window_mean(run, column, t_from, t_to):
    """The mean of a time-series column over the samples t_from < t <= t_to."""
    ts = run["ts"]
    sel = (ts["t"] > t_from) & (ts["t"] <= t_to)
    return float(np.mean(ts[column][sel]))


def z_score(ref, other):
    se = np.sqrt(np.var(ref, ddof=1) / len(ref) +
                 np.var(other, ddof=1) / len(other))
    d = float(np.mean(other) - np.mean(ref))
    if se > 0:
        return d, d / se
    return d, (0.0 if d == 0 else float("inf"))


def n_sectors(runs):
    return int(runs[0]["info"]["parameters"].get("sectors", 0))


def label_of(runs):
    k = n_sectors(runs)
    if not k:
        return "serial"
    ny = int(runs[0]["info"]["parameters"]["ny"])
    return f"K={k} (w={ny // k})"


def slab_colour(ny, k):
    """The colour (0 even, 1 odd) of the slab holding each y in the k-slab
    layout of drumca_sim_set_sectors: slab i is [i ny / k, (i + 1) ny / k)."""
    starts = np.array([i * ny // k for i in range(k)])
    return (np.searchsorted(starts, np.arange(ny), side="right") - 1) % 2


def colour_contrast(run, k, t_from):
    """Odd slabs minus even slabs of the k-slab layout: of rho(y) averaged
    over the samples t >= t_from (rho_y.npy), of the column height averaged
    over x and the same samples (h_xy.npy), and of h_xy at each x; then the
    fraction of those samples whose spectral peak m* (k_star = 2 pi m* / ny)
    is k / 2, the period 2 ny / k of the colours (NaN for an odd k)."""
    ts, h = run["ts"], run["h_xy"]
    sel = ts["t"] >= t_from
    rho = run["rho_y"][sel].mean(axis=0)
    ny = h.shape[1]
    odd = slab_colour(ny, k) == 1
    hy = h.mean(axis=0)
    out = [rho[odd].mean() - rho[~odd].mean(), hy[odd].mean() - hy[~odd].mean()]
    out += [h[x][odd].mean() - h[x][~odd].mean() for x in range(h.shape[0])]
    m_star = np.rint(ts["k_star"][sel] * ny / (2 * np.pi))
    out.append(np.mean(m_star == k // 2) if k % 2 == 0 else np.nan)
    return np.array(out)


def table(data, modes, labels, quantities):
    ref = modes[0]
    head = f"{'quantity':<28}" + "".join(f"{labels[m]:>22}" for m in modes)
    head += "".join(f"{'Delta ' + labels[m].split()[0]:>13}{'z':>7}"
                    for m in modes[1:])
    print(head)
    print("-" * len(head))
    for name, fmt, fn in quantities:
        vals = {m: np.array([fn(r) for r in data[m]]) for m in modes}
        line = f"{name:<28}"
        for m in modes:
            cell = (fmt.format(np.mean(vals[m])) + " +- " +
                    fmt.format(np.std(vals[m], ddof=1)))
            line += f"{cell:>22}"
        for m in modes[1:]:
            d, z = z_score(vals[ref], vals[m])
            line += f"{fmt.format(d):>13}{z:>7.2f}"
        print(line)


def main():
    args = sys.argv[1:]
    early = bool(args) and args[0] == "--early"
    args = args[1:] if early else args
    if len(args) < 2:
        sys.exit(__doc__)
    root, modes = args[0], args[1:]
    data = {m: load_mode(root, m) for m in modes}
    ref = modes[0]
    p = data[ref][0]["info"]["parameters"]
    steps, every = int(p["steps"]), int(p["sample-every"])
    per_sample = every * int(p["r"]) * int(p["nx"]) * int(p["ny"])
    half = int(p["average-from"])
    labels = {m: label_of(data[m]) for m in modes}

    # Every run must be the same drum; only these may differ.
    free = {"seed", "sectors", "threads", "out"}
    same = {k: v for k, v in p.items() if k not in free}
    for m in modes:
        for r in data[m]:
            q = r["info"]["parameters"]
            if {k: v for k, v in q.items() if k not in free} != same:
                sys.exit(f"sector_stats: the runs under {root} differ in "
                         f"more than seed, sectors and threads")
    print(f"drum: {p['nx']} x {p['ny']} x {p['nz']}, h0 {p['h0']} (fill "
          f"{p['fill']}), faa {p['faa']} fab {p['fab']} fbb {p['fbb']}, "
          f"r {p['r']}, lambda {p['lambda']}, friction-side "
          f"{p['friction-side']}, self-term {p['self-term']}, end-wall "
          f"{p['end-wall']}, engine {p['engine']}")
    print("seeds per mode: " +
          ", ".join(f"{labels[m]} {len(data[m])}" for m in modes))
    print(f"accepted/sample: accepted slides in the {every} steps before the "
          f"sample ({per_sample} attempts)")
    print("mean +- sd over seeds; Delta = mean - serial mean; z = Delta / its "
          "standard error\n")

    if early:
        table(data, modes, labels, [
            ("radial_index t=50", "{:.5f}", lambda r: at(r, "radial_index", 50)),
            ("radial_index t=100", "{:.5f}",
             lambda r: at(r, "radial_index", 100)),
            ("surface_b_fraction t=100", "{:.4f}",
             lambda r: at(r, "surface_b_fraction", 100)),
            ("accepted/sample t=50", "{:.0f}", lambda r: at(r, "accepted", 50)),
            ("accepted/sample t=100", "{:.0f}",
             lambda r: at(r, "accepted", 100)),
        ])
        return

    table(data, modes, labels, [
        ("radial_index t=100", "{:.4f}", lambda r: at(r, "radial_index", 100)),
        ("radial_index t=1000", "{:.4f}", lambda r: at(r, "radial_index", 1000)),
        ("radial_index t=3000", "{:.4f}", lambda r: at(r, "radial_index", 3000)),
        (f"radial_index mean t>{half}", "{:.4f}",
         lambda r: window_mean(r, "radial_index", half, steps)),
        ("axial_index t=1000", "{:.4f}", lambda r: at(r, "axial_index", 1000)),
        ("axial_index t=3000", "{:.4f}", lambda r: at(r, "axial_index", 3000)),
        (f"axial_index mean t>{half}", "{:.4f}",
         lambda r: window_mean(r, "axial_index", half, steps)),
        (f"k_star mean t>{half}", "{:.4f}",
         lambda r: window_mean(r, "k_star", half, steps)),
        ("n_bands t=1000", "{:.2f}", lambda r: at(r, "n_bands", 1000)),
        ("n_bands t=3000", "{:.2f}", lambda r: at(r, "n_bands", 3000)),
        (f"accepted/sample t={every}", "{:.0f}",
         lambda r: at(r, "accepted", every)),
        (f"accepted/sample t>{half}", "{:.1f}",
         lambda r: window_mean(r, "accepted", half, steps)),
        ("acceptance rate (1e-3)", "{:.5f}",
         lambda r: 1e3 * r["info"]["accepted"] / r["info"]["attempts"]),
    ])

    # The profile, x by x.
    prof = {m: np.array([r["profile"] for r in data[m]]) for m in modes}
    nx = prof[ref].shape[1]
    print(f"\nprofile h(x) (profile_h.csv: the mean over y and over the "
          f"samples t >= {half})")
    head = f"{'x':>3}" + "".join(f"{labels[m]:>22}" for m in modes)
    head += "".join(f"{'Delta ' + labels[m].split()[0]:>13}{'z':>7}"
                    for m in modes[1:])
    print(head)
    print("-" * len(head))
    zs = {m: [] for m in modes[1:]}
    for x in range(nx):
        line = f"{x:>3}"
        for m in modes:
            col = prof[m][:, x]
            cell = f"{np.mean(col):.3f} +- {np.std(col, ddof=1):.3f}"
            line += f"{cell:>22}"
        for m in modes[1:]:
            d, z = z_score(prof[ref][:, x], prof[m][:, x])
            zs[m].append(z)
            line += f"{d:>13.3f}{z:>7.2f}"
        print(line)
    for m in modes[1:]:
        diff = np.mean(prof[m], axis=0) - np.mean(prof[ref], axis=0)
        sd_ref = np.std(prof[ref], axis=0, ddof=1)
        xm = int(np.argmax(np.abs(diff)))
        zabs = np.abs(np.array(zs[m]))
        xz = int(np.argmax(zabs))
        ratio = abs(diff[xm]) / sd_ref[xm] if sd_ref[xm] > 0 else float("inf")
        print(f"{labels[m]}: max_x |Delta| = {abs(diff[xm]):.3f} at x = {xm} "
              f"(serial seed sd there {sd_ref[xm]:.3f}, ratio {ratio:.2f}); "
              f"max_x |z| = {zabs[xz]:.2f} at x = {xz}")

    # The slab colours: odd minus even slabs, in the layout of each sector
    # mode, for serial (the control: no y is special there) and that mode.
    for m in modes[1:]:
        k = n_sectors(data[m])
        if k < 2:
            continue
        c = {mm: np.array([colour_contrast(r, k, half) for r in data[mm]])
             for mm in (ref, m)}
        print(f"\nslab colours, {labels[m]}: odd slabs minus even slabs of "
              f"its layout (time averages over t >= {half})")
        head = (f"{'quantity':<22}{labels[ref]:>22}{labels[m]:>22}"
                f"{'Delta':>10}{'z':>7}")
        print(head)
        print("-" * len(head))
        names = (["rho(y)", "h, mean over x"] +
                 [f"h_xy at x = {x}" for x in range(nx)] +
                 [f"fraction m* = {k // 2}"])
        for j, name in enumerate(names):
            a, b = c[ref][:, j], c[m][:, j]
            if np.all(np.isnan(b)) or (not np.any(a) and not np.any(b)):
                continue  # an odd k; columns that are always empty
            d, z = z_score(a, b)
            sa = f"{np.mean(a):+.4f} +- {np.std(a, ddof=1):.4f}"
            sb = f"{np.mean(b):+.4f} +- {np.std(b, ddof=1):.4f}"
            print(f"{name:<22}{sa:>22}{sb:>22}{d:>+10.4f}{z:>7.2f}")


if __name__ == "__main__":
    main()
