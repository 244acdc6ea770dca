#!/usr/bin/env python3
"""mechanism.py RUN_DIR... [options]: the segregation mechanism, measured
(issue 12, item 5; studies/2026-12-16-mechanism/README.md).

Reads `drumca run` directories (one per seed) that hold timeseries.csv,
rho_y.npy and lattice snapshots sigma_<t>.npy at a regular spacing
(studies/2026-12-16-mechanism/mechanism_runs.sh makes them), and prints:

(i)  The dynamic angle against the local composition. The dynamic angle of
     slice y is the least-squares slope s(y) = -d h / d x of h(x, y) over the
     whole width (cells per cell; the angle is atan s), the mean surface
     slope across the drum. Beside it the end-to-end slope
     (h(0,y) - h(Nx-1,y)) / (Nx-1).
     - time-averaged: in windows of --angle-window steps between
       --angle-from and --angle-to, s(y) averaged over the window's
       snapshots and rho(y) over its rho_y rows; the (window, slice) pairs
       are binned by rho; per seed the bin means, the B-rich minus A-rich
       difference (rho > phi + 0.1 against rho < phi - 0.1) and the
       regression ds/drho; mean +- s.e. over the seeds;
     - instantaneous: at the snapshot nearest the time the bands first
       appear (the first sample from which the axial index stays >=
       --onset for five samples), and at a few fixed early times, the
       correlation of s(y) with rho(y) over the slices, ds/drho and the
       B-rich minus A-rich difference (phi +- 0.05).
     - a check: the same relation from the run's own time average h_xy.npy
       (over its --average-from window), against rho(y) averaged over the
       same samples, and the mean profile h(x) of the B-rich and the
       A-rich slices.

(ii) An effective axial diffusion coefficient D(rho). With B(y, t) and N(y, t)
     the B grains and all grains of slice y, counted exactly in the
     snapshots, the continuity equation with closed end walls gives the
     mean flux through the interface y + 1/2 over a window [ta, tb]:

         J_B(y + 1/2) = - sum_{y' <= y} (B(y', tb) - B(y', ta)) / (tb - ta)

     (grains per step), and J_N likewise from N. The flux of B relative to
     the mean motion of the grains is J = J_B - rho J_N, and

         J = - D(rho) N d rho / d y

     with N the grains per slice (so D is in cells^2 per step), d rho / d y
     = rho(y+1) - rho(y) averaged over the window's rho_y rows and rho, N at
     the interface averaged likewise. D is a regression through the origin
     of J on -N d rho/dy over the (window, interface) pairs of each rho bin,
     per seed; the table gives the mean +- s.e. over seeds and a bootstrap
     over the (seed, window) blocks (68 % interval). Both rho and J can be
     coarse-grained with a Gaussian of --smooth cells (several values: the
     sign of D can depend on the scale); interfaces within max(5, 3 sigma)
     cells of the end walls are left out.

     The same from rho_y.npy alone (B = rho Nx h0, J_N = 0: the estimate
     that needs no snapshots) is printed beside the exact one.

     D(k) beside it: for the cosine modes of the closed drum,
     a_m = sum_y (rho - <rho>) cos(pi m (y + 1/2) / Ny), the growth rate
     sigma_m = regression of (a_m(tb) - a_m(ta)) / (tb - ta) on the window
     mean of a_m, and D(k_m) = - sigma_m / k_m^2, k_m = pi m / Ny.

     A check against the engine's flux sums (flux_b.npy, flux_a.npy, over
     the run's --average-from window, when the run has snapshots at both
     ends of it): sum_x flux_b[1] is the mean net dy of the B slides that
     leave slice y, R(y) - L(y), a drift; the interface flux is
     R(y) - L(y + 1). The difference between the continuity flux and the
     drift interpolated to the interface is the diffusive part
     -(1/2) d(R + L)/dy that the flux files cannot give.

--figures DIR writes dynamic_angle_vs_rho.png and diffusion_vs_rho.png.
Needs numpy; matplotlib for the figures.
"""
import argparse
import glob
import json
import math
import os
import re
import sys
import warnings

import numpy as np

warnings.filterwarnings("ignore", message="Mean of empty slice")


# ---------------------------------------------------------------- loading

class Run:
    def __init__(self, path):
        self.path = path
        with open(os.path.join(path, "run.json")) as f:
            self.meta = json.load(f)
        p = self.meta["parameters"]
        self.nx, self.ny, self.nz = p["nx"], p["ny"], p["nz"]
        self.seed = p["seed"]
        self.average_from = p["average-from"]
        self.steps = self.meta.get("steps_done", p["steps"])
        self.ts = np.genfromtxt(os.path.join(path, "timeseries.csv"),
                                delimiter=",", names=True)
        self.t = self.ts["t"].astype(int)
        self.rho_y = np.load(os.path.join(path, "rho_y.npy")).astype(float)
        n = min(len(self.t), self.rho_y.shape[0])
        self.t, self.rho_y, self.ts = self.t[:n], self.rho_y[:n], self.ts[:n]
        snaps = {}
        for fn in glob.glob(os.path.join(path, "sigma_*.npy")):
            m = re.search(r"sigma_(\d+)\.npy$", fn)
            if m:
                snaps[int(m.group(1))] = fn
        self.snap_t = np.array(sorted(snaps), dtype=int)
        self._snap_files = [snaps[t] for t in self.snap_t]
        self._loaded = False

    def load_snapshots(self):
        """h (ns, nx, ny), B and N per slice (ns, ny), slopes (ns, ny)."""
        if self._loaded:
            return
        hs, bs = [], []
        for fn in self._snap_files:
            s = np.load(fn)
            hs.append((s > 0).sum(axis=2))
            bs.append((s == 2).sum(axis=2))
        self.h = np.array(hs, dtype=float)          # (ns, nx, ny)
        bcol = np.array(bs, dtype=float)
        self.B = bcol.sum(axis=1)                   # (ns, ny)
        self.N = self.h.sum(axis=1)                 # (ns, ny)
        self.slope = lsq_slope(self.h)              # (ns, ny)
        self.drop = (self.h[:, 0, :] - self.h[:, -1, :]) / (self.nx - 1)
        self.phi = self.B[0].sum() / self.N[0].sum()
        self._loaded = True

    def rows(self, ta, tb):
        """rho_y rows with ta <= t <= tb."""
        sel = (self.t >= ta) & (self.t <= tb)
        return self.rho_y[sel]

    def snap_index(self, t):
        i = np.searchsorted(self.snap_t, t)
        if i < len(self.snap_t) and self.snap_t[i] == t:
            return i
        return None


def lsq_slope(h):
    """-dh/dx by least squares over x, for h (..., nx, ny)."""
    nx = h.shape[-2]
    x = np.arange(nx, dtype=float) - (nx - 1) / 2
    return -(h * x[:, None]).sum(axis=-2) / (x ** 2).sum()


def smooth(a, sigma, axis=-1):
    """Gaussian smoothing along axis with reflecting ends (sigma in cells)."""
    if sigma <= 0:
        return a
    half = int(math.ceil(4 * sigma))
    k = np.exp(-0.5 * (np.arange(-half, half + 1) / sigma) ** 2)
    k /= k.sum()
    a = np.moveaxis(a, axis, -1)
    pad = np.concatenate([a[..., half - 1::-1] if half > 0 else a[..., :0], a,
                          a[..., :-half - 1:-1]], axis=-1)
    out = np.apply_along_axis(lambda v: np.convolve(v, k, mode="valid"), -1, pad)
    return np.moveaxis(out, -1, axis)


def mean_se(v):
    v = np.asarray([x for x in v if np.isfinite(x)], dtype=float)
    if len(v) == 0:
        return float("nan"), float("nan"), 0
    if len(v) == 1:
        return float(v[0]), float("nan"), 1
    return float(v.mean()), float(v.std(ddof=1) / math.sqrt(len(v))), len(v)


def fmt(m, s, n=None, digits=3):
    if not np.isfinite(m):
        return "-"
    txt = f"{m:.{digits}f}" if np.isnan(s) else f"{m:.{digits}f} +- {s:.{digits}f}"
    return txt if n is None else f"{txt} ({n})"


def fmt_g(m, s, n=None):
    if not np.isfinite(m):
        return "-"
    txt = f"{m:.2e}" if np.isnan(s) else f"{m:.2e} +- {s:.1e}"
    return txt if n is None else f"{txt} ({n})"


def print_table(header, rows):
    print("| " + " | ".join(header) + " |")
    print("|" + "---|" * len(header))
    for r in rows:
        print("| " + " | ".join(str(c) for c in r) + " |")
    print()


# ------------------------------------------------------ (i) dynamic angle

def angle_pairs(run, t_from, t_to, width):
    """(rho, slope, drop) per (window, slice), window-averaged."""
    out = []
    for ta in range(t_from, t_to, width):
        tb = ta + width
        r = run.rows(ta, tb - 1)
        si = (run.snap_t >= ta) & (run.snap_t < tb)
        if len(r) == 0 or not si.any():
            continue
        out.append((r.mean(axis=0), run.slope[si].mean(axis=0), run.drop[si].mean(axis=0)))
    if not out:
        return None
    return tuple(np.concatenate([o[i] for o in out]) for i in range(3))


def onset_time(run, thr):
    ax = run.ts["axial_index"]
    for i in range(len(ax) - 4):
        if np.all(ax[i:i + 5] >= thr):
            return int(run.t[i])
    return None


def slope_stats(rho, s, phi, delta):
    """corr, regression ds/drho, B-rich minus A-rich mean slope."""
    c = np.corrcoef(rho, s)[0, 1] if rho.std() > 0 else float("nan")
    beta = np.polyfit(rho, s, 1)[0] if rho.std() > 0 else float("nan")
    hi, lo = rho > phi + delta, rho < phi - delta
    diff = s[hi].mean() - s[lo].mean() if hi.any() and lo.any() else float("nan")
    return c, beta, diff


def part_i(runs, args, fig):
    edges = np.array(args.bins)
    centers = 0.5 * (edges[1:] + edges[:-1])
    print(f"## (i) Dynamic angle against rho(y)\n")
    print(f"Time-averaged over windows of {args.angle_window} steps in "
          f"[{args.angle_from}, {args.angle_to}); slope s = -dh/dx by least squares "
          f"across the drum (cells/cell), end-to-end slope beside it. "
          f"Mean +- s.e. over seeds (seed count).\n")
    per_seed_bins, per_seed_drop, per_seed_rho, stats = [], [], [], []
    pooled = []
    for run in runs:
        pr = angle_pairs(run, args.angle_from, args.angle_to, args.angle_window)
        if pr is None:
            continue
        rho, s, d = pr
        ny = run.ny
        keep = np.zeros_like(rho, dtype=bool)
        nwin = len(rho) // ny
        for w in range(nwin):
            keep[w * ny + args.wall: (w + 1) * ny - args.wall] = True
        rho, s, d = rho[keep], s[keep], d[keep]
        pooled.append((rho, s))
        idx = np.digitize(rho, edges) - 1
        per_seed_bins.append([s[idx == b].mean() if (idx == b).sum() >= args.min_pairs
                              else np.nan for b in range(len(centers))])
        per_seed_drop.append([d[idx == b].mean() if (idx == b).sum() >= args.min_pairs
                              else np.nan for b in range(len(centers))])
        counts = [(idx == b).sum() for b in range(len(centers))]
        per_seed_rho.append([rho[idx == b].mean() if (idx == b).sum() >= args.min_pairs
                             else np.nan for b in range(len(centers))])
        stats.append(slope_stats(rho, s, run.phi, 0.1) + slope_stats(rho, d, run.phi, 0.1)[2:]
                     + (counts,))
    per_seed_bins = np.array(per_seed_bins)
    per_seed_drop = np.array(per_seed_drop)
    rows = []
    tot_counts = np.sum([st[4] for st in stats], axis=0)
    for b, c in enumerate(centers):
        m, e, n = mean_se(per_seed_bins[:, b])
        md, ed, nd = mean_se(per_seed_drop[:, b])
        ang = math.degrees(math.atan(m)) if np.isfinite(m) else float("nan")
        mr = mean_se(np.array(per_seed_rho)[:, b])[0]
        rows.append([f"{edges[b]:.2f}-{edges[b+1]:.2f}", tot_counts[b],
                     f"{mr:.3f}" if np.isfinite(mr) else "-", fmt(m, e, n),
                     f"{ang:.1f}" if np.isfinite(ang) else "-", fmt(md, ed, nd)])
    print_table(["rho bin", "pairs", "mean rho", "slope s", "angle (deg)", "end-to-end slope"], rows)
    c = mean_se([st[0] for st in stats])
    b = mean_se([st[1] for st in stats])
    d = mean_se([st[2] for st in stats])
    dd = mean_se([st[3] for st in stats])
    print_table(["quantity", "mean +- s.e. (seeds)"], [
        ["corr(s, rho) over (window, slice)", fmt(*c)],
        ["regression ds/drho", fmt(*b)],
        ["s(B-rich, rho > phi+0.1) - s(A-rich, rho < phi-0.1)", fmt(*d)],
        ["the same for the end-to-end slope", fmt(*dd)],
    ])
    # the mean profile h(x) of B-rich and A-rich slices, from the runs' h_xy.npy
    prof = {"B-rich": [], "A-rich": []}
    for run in runs:
        fn = os.path.join(run.path, "h_xy.npy")
        if not os.path.exists(fn):
            continue
        hxy = np.load(fn)
        r = run.rows(run.average_from, run.steps).mean(axis=0)
        w = np.zeros(run.ny, dtype=bool); w[args.wall:run.ny - args.wall] = True
        prof["B-rich"].append(hxy[:, w & (r > run.phi + 0.1)].mean(axis=1))
        prof["A-rich"].append(hxy[:, w & (r < run.phi - 0.1)].mean(axis=1))
    if prof["B-rich"]:
        print(f"Mean profile h(x) of the B-rich (rho > phi + 0.1) and A-rich (rho < phi - 0.1) "
              f"slices, from the runs' h_xy.npy ({runs[0].average_from}..{runs[0].steps}); "
              f"mean +- s.e. over seeds:\n")
        nx = runs[0].nx
        rows = []
        for k, v in prof.items():
            v = np.array(v)
            rows.append([k] + [fmt(*mean_se(v[:, i])[:2], digits=1) for i in range(nx)])
        d = np.array(prof["B-rich"]) - np.array(prof["A-rich"])
        rows.append(["B-rich minus A-rich"] + [fmt(*mean_se(d[:, i])[:2], digits=1) for i in range(nx)])
        print_table(["slices"] + [f"x={i}" for i in range(nx)], rows)
    # the run's own h_xy.npy average
    rows = []
    for run in runs:
        fn = os.path.join(run.path, "h_xy.npy")
        if not os.path.exists(fn):
            continue
        hxy = np.load(fn)
        r = run.rows(run.average_from, run.steps).mean(axis=0)
        s = lsq_slope(hxy)
        w = slice(args.wall, run.ny - args.wall)
        rows.append(slope_stats(r[w], s[w], run.phi, 0.1))
    if rows:
        print(f"Check from the runs' own h_xy.npy (their --average-from windows, "
              f"{runs[0].average_from}..{runs[0].steps} for the first):\n")
        print_table(["quantity", "mean +- s.e. (seeds)"], [
            ["corr(s, rho)", fmt(*mean_se([r[0] for r in rows]))],
            ["ds/drho", fmt(*mean_se([r[1] for r in rows]))],
            ["s(B-rich) - s(A-rich)", fmt(*mean_se([r[2] for r in rows]))]])

    # instantaneous
    print(f"Instantaneous, one snapshot, over the slices (walls' {args.wall} cells left "
          f"out); B-rich/A-rich at phi +- 0.05; onset = first sample from which the "
          f"axial index stays >= {args.onset} for five samples.\n")
    times = {}
    onsets = []
    for run in runs:
        t_on = onset_time(run, args.onset)
        onsets.append(t_on if t_on is not None else np.nan)
        for label, t in [("t = 100", 100), ("t = 500", 500), ("t = 1000", 1000),
                         ("onset", t_on), ("t = 10000", 10000), ("t = 20000", 20000)]:
            if t is None:
                continue
            i = int(np.argmin(np.abs(run.snap_t - t)))
            if abs(run.snap_t[i] - t) > 50:
                continue
            rho = run.B[i] / np.where(run.N[i] > 0, run.N[i], 1)
            w = slice(args.wall, run.ny - args.wall)
            c, beta, diff = slope_stats(rho[w], run.slope[i][w], run.phi, 0.05)
            rs = smooth(rho, 2.0)[w]
            ss = smooth(run.slope[i], 2.0)[w]
            cs = np.corrcoef(rs, ss)[0, 1]
            times.setdefault(label, []).append((c, beta, diff, cs))
            if label == "onset":
                times.setdefault("_onset_data", []).append((rho[w], run.slope[i][w]))
    m, e, n = mean_se(onsets)
    print(f"onset time: {fmt(m, e, n, 0)} steps (seeds: {', '.join(str(int(o)) if np.isfinite(o) else '-' for o in onsets)})\n")
    rows = []
    for label in ["t = 100", "t = 500", "t = 1000", "onset", "t = 10000", "t = 20000"]:
        if label not in times:
            continue
        v = times[label]
        rows.append([label, fmt(*mean_se([x[0] for x in v])), fmt(*mean_se([x[3] for x in v])),
                     fmt(*mean_se([x[1] for x in v])), fmt(*mean_se([x[2] for x in v]))])
    print_table(["time", "corr(s, rho)", "corr, both smoothed (2 cells)", "ds/drho",
                 "s(B-rich) - s(A-rich)"], rows)
    fig["angle"] = (np.nanmean(np.array(per_seed_rho), axis=0), per_seed_bins, pooled,
                    times.get("_onset_data", []))


# --------------------------------------------------------- (ii) diffusion

def flux_pairs(run, t_from, t_to, width, sigma, wall, rho_only=False):
    """Per window: rho_if, N_if, grad, J_B, J_N (interfaces y+1/2).

    rho_only: J_B from the rho_y rows alone, B = rho N0 with N0 = Nx h0 the
    mean grains per slice and J_N = 0 (the estimate without snapshots)."""
    out = []
    n0 = run.N[0].mean()
    for ta in range(t_from, t_to, width):
        tb = ta + width
        ia, ib = run.snap_index(ta), run.snap_index(tb)
        if rho_only:
            ra, rb = run.rows(ta, ta), run.rows(tb, tb)
            if len(ra) == 0 or len(rb) == 0:
                continue
            dt = tb - ta
            jb = -np.cumsum(n0 * (rb[0] - ra[0]))[:-1] / dt
            jn = np.zeros_like(jb)
        elif ia is None or ib is None:
            continue
        else:
            dt = tb - ta
            jb = -np.cumsum(run.B[ib] - run.B[ia])[:-1] / dt
            jn = -np.cumsum(run.N[ib] - run.N[ia])[:-1] / dt
        r = run.rows(ta, tb)
        if sigma > 0:
            r = smooth(r, sigma, axis=1)
            jb = smooth(jb, sigma)
            jn = smooth(jn, sigma)
        grad = (r[:, 1:] - r[:, :-1]).mean(axis=0)
        rif = (0.5 * (r[:, 1:] + r[:, :-1])).mean(axis=0)
        si = (run.snap_t >= ta) & (run.snap_t <= tb)
        if rho_only or not si.any():
            nif = np.full(run.ny - 1, n0)
        else:
            nif = (0.5 * (run.N[si][:, 1:] + run.N[si][:, :-1])).mean(axis=0)
        cut = max(wall, int(math.ceil(3 * sigma)))
        w = slice(cut, run.ny - 1 - cut)
        out.append(dict(rho=rif[w], n=nif[w], g=grad[w], jb=jb[w], jn=jn[w]))
    return out


def regress(j, x):
    """Slope of j on x through the origin."""
    den = (x * x).sum()
    return (j * x).sum() / den if den > 0 else float("nan")


def d_by_bin(wins, edges, min_pairs, relative=True):
    rho = np.concatenate([w["rho"] for w in wins])
    j = np.concatenate([w["jb"] - (w["rho"] * w["jn"] if relative else 0) for w in wins])
    x = np.concatenate([-w["n"] * w["g"] for w in wins])
    idx = np.digitize(rho, edges) - 1
    res = []
    for b in range(len(edges) - 1):
        sel = idx == b
        res.append(regress(j[sel], x[sel]) if sel.sum() >= min_pairs else np.nan)
    res.append(regress(j, x))
    return np.array(res)


def part_ii(runs, args, fig, check_runs):
    edges = np.array(args.bins)
    centers = 0.5 * (edges[1:] + edges[:-1])
    print("## (ii) Effective axial diffusion D(rho) from the continuity equation\n")
    print("J = J_B - rho J_N through the interfaces, from exact B(y), N(y) of the "
          f"snapshots over windows of {args.flux_window} steps; D in cells^2/step; "
          "per seed a regression through the origin of J on -N drho/dy in each rho "
          "bin; mean +- s.e. over seeds (seed count), [bootstrap 68 % over "
          "(seed, window) blocks]. 'all' is every rho.\n")
    rng = np.random.default_rng(12345)
    figdata = {}
    for (t0, t1) in args.windows:
        for sigma in args.smooth:
            per = []
            blocks = []
            rho_bins = []
            for run in runs:
                wins = flux_pairs(run, t0, t1, args.flux_window, sigma, args.wall)
                if not wins:
                    continue
                per.append(d_by_bin(wins, edges, args.min_pairs))
                rr = np.concatenate([w["rho"] for w in wins])
                ix = np.digitize(rr, edges) - 1
                rho_bins.append([rr[ix == b].mean() if (ix == b).sum() >= args.min_pairs
                                 else np.nan for b in range(len(centers))])
                blocks.extend(wins)
            if not per:
                continue
            per = np.array(per)
            boot = []
            for _ in range(args.bootstrap):
                pick = rng.integers(0, len(blocks), len(blocks))
                boot.append(d_by_bin([blocks[i] for i in pick], edges, args.min_pairs))
            boot = np.array(boot)
            print(f"### window {t0}..{t1}, smoothing sigma = {sigma} cells\n")
            rows = []
            labels = [f"{edges[b]:.2f}-{edges[b+1]:.2f}" for b in range(len(centers))] + ["all"]
            for b, lab in enumerate(labels):
                m, e, n = mean_se(per[:, b])
                col = boot[:, b][np.isfinite(boot[:, b])]
                ci = (f"[{np.percentile(col, 16):.2e}, {np.percentile(col, 84):.2e}]"
                      if len(col) > 10 else "-")
                rows.append([lab, fmt_g(m, e, n), ci])
            print_table(["rho bin", "D (seeds)", "bootstrap"], rows)
            figdata[(t0, t1, sigma)] = (per, np.nanmean(np.array(rho_bins), axis=0))
    fig["diff"] = (centers, figdata)

    print("### The same from rho_y.npy alone (B = rho Nx h0, J_N = 0), against the exact "
          "snapshot counts: D over all rho (mean +- s.e. over seeds)\n")
    rows = []
    for (t0, t1) in args.windows:
        for sigma in args.smooth:
            ex, ro = [], []
            for run in runs:
                for flag, acc in ((False, ex), (True, ro)):
                    wins = flux_pairs(run, t0, t1, args.flux_window, sigma, args.wall, flag)
                    if wins:
                        acc.append(d_by_bin(wins, edges, args.min_pairs, relative=not flag)[-1])
            rows.append([f"{t0}..{t1}", sigma, fmt_g(*mean_se(ex)), fmt_g(*mean_se(ro))])
    print_table(["window", "sigma", "D exact (snapshots)", "D from rho_y only"], rows)

    # D(k) from cosine modes
    print("### D(k) from the growth of the cosine modes, -sigma_m / k_m^2 (cells^2/step)\n")
    groups = args.mode_groups
    rows = []
    dk = {}
    for (t0, t1) in args.windows:
        per = []
        for run in runs:
            ny = run.ny
            y = np.arange(ny) + 0.5
            ms = np.arange(1, ny // 2 + 1)
            basis = np.cos(np.pi * ms[:, None] * y[None, :] / ny)   # (m, ny)
            num = np.zeros(len(ms)); den = np.zeros(len(ms))
            for ta in range(t0, t1, args.flux_window):
                tb = ta + args.flux_window
                ia, ib = run.snap_index(ta), run.snap_index(tb)
                if ia is None or ib is None:
                    continue
                ra = run.B[ia] / run.N[ia]; rb = run.B[ib] / run.N[ib]
                aa = basis @ (ra - ra.mean()); ab = basis @ (rb - rb.mean())
                r = run.rows(ta, tb)
                am = (basis @ (r - r.mean(axis=1, keepdims=True)).T).mean(axis=1)
                num += (ab - aa) / (tb - ta) * am
                den += am * am
            if den.sum() == 0:
                continue
            res = []
            for lo, hi in groups:
                sel = (ms >= lo) & (ms <= hi)
                sig = num[sel].sum() / den[sel].sum()
                k2 = ((np.pi * ms[sel] / ny) ** 2 * den[sel]).sum() / den[sel].sum()
                res.append(-sig / k2)
            per.append(res)
        if not per:
            continue
        per = np.array(per)
        dk[(t0, t1)] = per
        for g, (lo, hi) in enumerate(groups):
            wl = (2 * runs[0].ny / hi, 2 * runs[0].ny / lo)
            rows.append([f"{t0}..{t1}", f"{lo}-{hi}", f"{wl[0]:.0f}-{wl[1]:.0f}",
                         fmt_g(*mean_se(per[:, g]))])
    print_table(["window", "modes m", "wavelength (cells)", "D(k) (seeds)"], rows)
    fig["dk"] = dk

    # check against the engine's flux sums
    print("### Check: the engine's flux files over each run's --average-from window\n")
    print("J_cont: continuity flux at y+1/2 (exact); J_drift: sum_x flux_b[1] (the net dy of "
          "the B slides leaving slice y), interpolated to y+1/2; both relative to the "
          "mean motion (minus rho J_N, with J_N from flux_a + flux_b for J_drift). "
          "D_cont and D_drift: the regressions on -N drho/dy over all interfaces "
          "(no smoothing); D_cont - D_drift is the diffusive part -(1/2) d(R+L)/dy "
          "that the flux files do not record.\n")
    rows = []
    dx_rows = {}
    for run in check_runs:
        fb, fa = (os.path.join(run.path, f) for f in ("flux_b.npy", "flux_a.npy"))
        ta, tb = run.average_from, run.steps
        ia, ib = run.snap_index(ta), run.snap_index(tb)
        if not (os.path.exists(fb) and ia is not None and ib is not None):
            continue
        fbv, fav = np.load(fb), np.load(fa)
        jc_b = fbv[1].sum(axis=0)
        jc_n = jc_b + fav[1].sum(axis=0)
        dt = tb - ta
        jb = -np.cumsum(run.B[ib] - run.B[ia])[:-1] / dt
        jn = -np.cumsum(run.N[ib] - run.N[ia])[:-1] / dt
        r = run.rows(ta, tb)
        g = (r[:, 1:] - r[:, :-1]).mean(axis=0)
        rif = (0.5 * (r[:, 1:] + r[:, :-1])).mean(axis=0)
        si = (run.snap_t >= ta) & (run.snap_t <= tb)
        nif = (0.5 * (run.N[si][:, 1:] + run.N[si][:, :-1])).mean(axis=0)
        w = slice(args.wall, run.ny - 1 - args.wall)
        jd_b = 0.5 * (jc_b[1:] + jc_b[:-1])
        jd_n = 0.5 * (jc_n[1:] + jc_n[:-1])
        jcont = (jb - rif * jn)[w]
        jdrift = (jd_b - rif * jd_n)[w]
        x = (-nif * g)[w]
        # the drift of B per row x (relative to the mean motion of that row's grains)
        fbx = 0.5 * (fbv[1][:, 1:] + fbv[1][:, :-1])
        fnx = fbx + 0.5 * (fav[1][:, 1:] + fav[1][:, :-1])
        key = re.sub(r"-s\d+", "", os.path.basename(run.path))
        dx_rows.setdefault(key + ", B relative", []).append(
            [regress((fbx[i] - rif * fnx[i])[w], x) for i in range(run.nx)])
        dx_rows.setdefault(key + ", B alone", []).append(
            [regress(fbx[i][w], x) for i in range(run.nx)])
        fax = 0.5 * (fav[1][:, 1:] + fav[1][:, :-1])
        dx_rows.setdefault(key + ", A alone", []).append(
            [regress(fax[i][w], x) for i in range(run.nx)])
        rows.append((f"{os.path.basename(run.path)} ({ta}..{tb})", regress(jcont, x),
                     regress(jdrift, x), np.corrcoef(jcont, jdrift)[0, 1],
                     np.sqrt((jcont ** 2).mean()), np.sqrt((jdrift ** 2).mean())))
    if rows:
        groups_ = {}
        for r in rows:
            key = re.sub(r"-s\d+", "", r[0])
            groups_.setdefault(key, []).append(r)
        out = []
        for key, rs in groups_.items():
            out.append([key, len(rs), fmt_g(*mean_se([r[1] for r in rs])[:2]),
                        fmt_g(*mean_se([r[2] for r in rs])[:2]),
                        fmt(*mean_se([r[3] for r in rs])[:2]),
                        fmt_g(*mean_se([r[4] for r in rs])[:2]),
                        fmt_g(*mean_se([r[5] for r in rs])[:2])])
        print_table(["runs (window)", "seeds", "D_cont", "D_drift", "corr(J_cont, J_drift)",
                     "rms J_cont", "rms J_drift"], out)
        print("The drift part row by row across the drum: D_drift(x), the regression of "
              "flux_b[1][x] - rho (flux_a + flux_b)[1][x] on -N drho/dy (x = 0 the top of the "
              "slope; their sum over x is D_drift), and the same for B's and A's drifts "
              "alone (negative: the species drifts towards the B-rich side).\n")
        out = []
        for key, v in dx_rows.items():
            v = np.array(v)
            out.append([key, v.shape[0]] + [fmt_g(*mean_se(v[:, i])[:2]) for i in range(v.shape[1])])
        print_table(["runs", "seeds"] + [f"x={i}" for i in range(len(out[0]) - 2)], out)


# ---------------------------------------------------------------- figures

def figures(fig, outdir, args):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    os.makedirs(outdir, exist_ok=True)
    if "angle" in fig:
        centers, per, pooled, onset = fig["angle"]
        f, ax = plt.subplots(1, 2, figsize=(9, 3.6))
        for rho, s in pooled[:1]:
            ax[0].plot(rho, s, ".", ms=1.5, color="0.7", label="(window, slice), seed 1")
        m = np.array([mean_se(per[:, b]) for b in range(per.shape[1])])
        ok = m[:, 2] > 0
        ax[0].errorbar(centers[ok], m[ok, 0], yerr=np.nan_to_num(m[ok, 1]), fmt="o-", color="k",
                       capsize=3, label=f"bin mean +- s.e., {per.shape[0]} seeds")
        ax[0].set_xlabel("rho(y), window mean")
        ax[0].set_ylabel("slope -dh/dx (cells/cell)")
        ax[0].set_title(f"time-averaged, t = {args.angle_from}..{args.angle_to}", fontsize=9)
        ax[0].legend(fontsize=7)
        for i, (rho, s) in enumerate(onset):
            ax[1].plot(rho, s, ".", ms=2, alpha=0.4, color="C%d" % (i % 10))
        if onset:
            r_all = np.concatenate([o[0] for o in onset]); s_all = np.concatenate([o[1] for o in onset])
            e2 = np.arange(0.3, 0.66, 0.04)
            ix = np.digitize(r_all, e2) - 1
            bm = [(r_all[ix == b].mean(), s_all[ix == b].mean(),
                   s_all[ix == b].std(ddof=1) / math.sqrt((ix == b).sum()))
                  for b in range(len(e2) - 1) if (ix == b).sum() >= 10]
            bm = np.array(bm)
            ax[1].errorbar(bm[:, 0], bm[:, 1], yerr=bm[:, 2], fmt="o-", color="k", capsize=3,
                           label=f"bin mean, {len(onset)} seeds pooled")
        ax[1].set_xlabel("rho(y), one snapshot")
        ax[1].set_ylabel("slope -dh/dx (cells/cell)")
        ax[1].set_title("instantaneous, at the onset of the bands", fontsize=9)
        ax[1].legend(fontsize=7)
        f.tight_layout()
        f.savefig(os.path.join(outdir, "dynamic_angle_vs_rho.png"), dpi=90)
        plt.close(f)
    if "diff" in fig:
        centers, data = fig["diff"]
        f, ax = plt.subplots(1, 2, figsize=(9, 3.6))
        for (t0, t1, sigma), (per, rb) in sorted(data.items()):
            if sigma not in args.plot_smooth:
                continue
            m = np.array([mean_se(per[:, b]) for b in range(len(centers))])
            ok = (m[:, 2] > 1) & np.isfinite(rb)
            ax[0].errorbar(rb[ok], m[ok, 0], yerr=m[ok, 1], fmt="o-",
                           capsize=2, ms=3, label=f"{t0}..{t1}, sigma {sigma}")
        ax[0].axhline(0, color="k", lw=0.8)
        ax[0].set_xlabel("rho at the interface (bin mean)")
        ax[0].set_ylabel("D (cells^2 / step)")
        ax[0].set_title("J_B - rho J_N = -D(rho) N drho/dy", fontsize=9)
        ax[0].legend(fontsize=6)
        if "dk" in fig:
            groups = args.mode_groups
            kc = [np.pi * 0.5 * (lo + hi) / args.ny_plot for lo, hi in groups]
            for (t0, t1), per in sorted(fig["dk"].items()):
                m = np.array([mean_se(per[:, g]) for g in range(len(groups))])
                ax[1].errorbar(kc, m[:, 0], yerr=m[:, 1], fmt="o-", capsize=2, ms=3,
                               label=f"{t0}..{t1}")
            ax[1].axhline(0, color="k", lw=0.8)
            ax[1].set_xscale("log")
            ax[1].set_xlabel("k = pi m / Ny (rad/cell)")
            ax[1].set_ylabel("D(k) = -growth rate / k^2")
            ax[1].set_title("cosine modes of rho(y)", fontsize=9)
            ax[1].legend(fontsize=6)
        f.tight_layout()
        f.savefig(os.path.join(outdir, "diffusion_vs_rho.png"), dpi=90)
        plt.close(f)


def parse_windows(s):
    out = []
    for part in s.split(","):
        a, b = part.split(":")
        out.append((int(a), int(b)))
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("runs", nargs="+", help="run directories (one per seed)")
    ap.add_argument("--angle-from", type=int, default=10000)
    ap.add_argument("--angle-to", type=int, default=20000)
    ap.add_argument("--angle-window", type=int, default=1000)
    ap.add_argument("--onset", type=float, default=0.015,
                    help="axial index at which the bands count as appeared")
    ap.add_argument("--windows", type=parse_windows,
                    default=parse_windows("1000:3000,3000:6000,6000:10000,10000:15000,15000:20000"),
                    help="flux windows A:B,... for (ii)")
    ap.add_argument("--flux-window", type=int, default=500)
    ap.add_argument("--smooth", type=float, nargs="+", default=[0.0, 2.0, 4.0])
    ap.add_argument("--plot-smooth", type=float, nargs="+", default=[2.0])
    ap.add_argument("--bins", type=float, nargs="+",
                    default=[0.0, 0.3, 0.4, 0.5, 0.6, 0.7, 1.0])
    ap.add_argument("--min-pairs", type=int, default=20)
    ap.add_argument("--wall", type=int, default=5, help="slices left out at each end wall")
    ap.add_argument("--bootstrap", type=int, default=200)
    ap.add_argument("--mode-groups", default="1-3,4-6,7-10,11-20,21-40,41-100")
    ap.add_argument("--figures", help="directory for the two PNG figures")
    ap.add_argument("--only", choices=["i", "ii"])
    args = ap.parse_args()
    args.mode_groups = [tuple(int(v) for v in g.split("-")) for g in args.mode_groups.split(",")]
    runs = []
    for p in args.runs:
        if not os.path.exists(os.path.join(p, "run.json")):
            continue
        r = Run(p)
        if len(r.snap_t) < 2:
            print(f"# {p}: fewer than 2 snapshots, skipped", file=sys.stderr)
            continue
        r.load_snapshots()
        runs.append(r)
    check_runs = runs
    runs = [r for r in runs if len(r.snap_t) >= 10]
    if not runs:
        sys.exit("no run directories with snapshots")
    args.ny_plot = runs[0].ny
    print(f"# {len(runs)} runs: {', '.join(os.path.basename(r.path) for r in runs)}; "
          f"{runs[0].nx} x {runs[0].ny} x {runs[0].nz}, phi = {runs[0].phi:.3f}, "
          f"{len(runs[0].snap_t)} snapshots every {runs[0].snap_t[1] - runs[0].snap_t[0]} steps\n")
    fig = {}
    if args.only in (None, "i"):
        part_i(runs, args, fig)
    if args.only in (None, "ii"):
        part_ii(runs, args, fig, check_runs)
    if args.figures:
        figures(fig, args.figures, args)


if __name__ == "__main__":
    main()
