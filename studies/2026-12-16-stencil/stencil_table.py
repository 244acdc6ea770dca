#!/usr/bin/env python3
"""stencil_table.py RUN [--markdown]: the table of studies/2026-12-16-stencil/stencil_study.sh
(studies/2026-12-16-stencil/README.md).

Each run directory is named fab<F>-<side>-self<on|off>-ny<N>-nz<N>-h<N>-s<seed>;
the seeds of one setting are pooled (mean +- s.e. over the seeds that
completed; 'ovf' counts the runs that stopped with exit 3, with their last
step). Per setting:

  radial      radial index, mean over the samples 250 <= t <= 300
  axial       axial index, same samples
  H, L        mean_h_high, mean_h_low, same samples
  L empty     fraction of the low-side columns (x >= Nx/2) that are empty in
              the t = 300 snapshot
  h_max       the tallest column over the whole run
  drop        h(0) - h(Nx-1) of profile_h.csv (mean over 250..300): the
              height the surface falls across the drum
  step        the mean downhill step h(x) - h(x+1) over the columns of the
              profile that hold grains on both sides (the flowing part)
  occ         the mean number of occupied cells of the run's own friction
              stencil around the top grains of the columns 1..Nx-2 (12 cells
              with the self term, 11 without), t = 300 snapshot
  F_A, F_B    the mean effective friction of the A and the B top grains
              there; dh_A, dh_B = the smallest step that slides them,
              floor(F) + 1 (of the mean F)
  slides      accepted slides per column per step, same samples
  mobile      the fraction of those top grains whose straight downhill step
              h(x,y) - h(x+1,y) exceeds their F (they could slide now)

After the full tables (one per fAB and drum), compact ones: one row per
(side, self, h0), whether the paper's Nz = 40 box held, and the values of
the smallest Nz that completed (the trajectories do not depend on Nz until
a column would pass it), fAB = 1.2 beside the 0.44 reference. The long
runs (long-fab1.2-<side>-self<on|off>, 3000 steps) are listed at the end
with the same quantities over 2500..3000 (snapshot 3000).
"""
import argparse
import glob
import json
import math
import os
import re
import sys

import numpy as np

NAME = re.compile(r"fab(?P<fab>[\d.]+)-(?P<side>uphill|downhill)-self(?P<self>on|off)-"
                  r"ny(?P<ny>\d+)-nz(?P<nz>\d+)-h(?P<h0>\d+)-s(?P<seed>\d+)$")


def stencil_stats(sigma, p):
    """occupancy, F of the A and B top grains, mobile fraction (columns 1..nx-2)."""
    nx, ny, nz = sigma.shape
    e = 1 if p["friction-side"] == "downhill" else -1
    selfon = p["self-term"] in ("on", True, "true", 1)
    f = {0: 0.0, 1: p["faa"], 2: p["fab"], 4: p["fbb"]}
    wall = {"B": 2, "A": 1, "empty": 0}.get(p["end-wall"], 2)
    h = (sigma > 0).sum(axis=2)
    occ, FA, FB, mob = [], [], [], []
    for x in range(1, nx - 1):
        for y in range(ny):
            if h[x, y] == 0:
                continue
            z = h[x, y] - 1
            s = int(sigma[x, y, z])
            F, n = 0.0, 0
            for ex in (0, e):
                for ey in (-1, 0, 1):
                    for ez in (0, -1):
                        if ex == 0 and ey == 0 and ez == 0 and not selfon:
                            continue
                        xx, yy, zz = x + ex, y + ey, z + ez
                        if xx < 0 or xx >= nx:
                            m = 0
                        elif yy < 0 or yy >= ny:
                            m = wall
                        elif zz < 0 or zz >= nz:
                            m = 0
                        else:
                            m = int(sigma[xx, yy, zz])
                        if m:
                            n += 1
                            F += f[s * m]
            occ.append(n)
            (FA if s == 1 else FB).append(F)
            mob.append(h[x, y] - h[x + 1, y] > F + 1e-9)
    mean = lambda v: float(np.mean(v)) if v else float("nan")
    return mean(occ), mean(FA), mean(FB), mean(mob)


def one_run(d, t0, t1, snap_t):
    with open(os.path.join(d, "run.json")) as fh:
        meta = json.load(fh)
    p = meta["parameters"]
    r = dict(status=meta.get("status"), steps_done=meta.get("steps_done"), nx=p["nx"])
    ts = np.genfromtxt(os.path.join(d, "timeseries.csv"), delimiter=",", names=True)
    r["h_max"] = float(ts["h_max"].max())
    if r["status"] != "completed":
        return r
    sel = (ts["t"] >= t0) & (ts["t"] <= t1)
    for k in ("radial_index", "axial_index", "mean_h_high", "mean_h_low"):
        r[k] = float(ts[k][sel].mean())
    # accepted slides per column per step (accepted counts the slides since the last sample)
    dt = np.diff(ts["t"])
    acc = ts["accepted"][1:] / np.where(dt > 0, dt, 1) / (p["nx"] * p["ny"])
    r["slides"] = float(acc[sel[1:]].mean())
    prof = np.genfromtxt(os.path.join(d, "profile_h.csv"), delimiter=",", names=True)
    hx = np.asarray(prof[prof.dtype.names[-1]], dtype=float)
    r["drop"] = hx[0] - hx[-1]
    steps = [hx[x] - hx[x + 1] for x in range(len(hx) - 1) if hx[x + 1] >= 1.0]
    r["step"] = float(np.mean(steps)) if steps else float("nan")
    fn = os.path.join(d, f"sigma_{snap_t}.npy")
    if os.path.exists(fn):
        sig = np.load(fn)
        h = (sig > 0).sum(axis=2)
        r["L_empty"] = float((h[p["nx"] // 2:] == 0).mean())
        r["occ"], r["F_A"], r["F_B"], r["mobile"] = stencil_stats(sig, p)
    return r


def ms(v, digits=2):
    v = [x for x in v if x is not None and np.isfinite(x)]
    if not v:
        return "-"
    m = np.mean(v)
    if len(v) == 1:
        return f"{m:.{digits}f}"
    return f"{m:.{digits}f} +- {np.std(v, ddof=1) / math.sqrt(len(v)):.{digits}f}"


def dh_needed(F):
    v = [x for x in F if np.isfinite(x)]
    return str(int(math.floor(np.mean(v))) + 1) if v else "-"


COLS = ["side", "self", "nz", "h0", "done/ovf", "radial", "axial", "H", "L", "L empty",
        "h_max", "drop", "step", "slides", "occ", "F_A", "F_B", "dh_A/dh_B", "mobile"]


def row(key, rs):
    side, self_, nz, h0 = key
    done = [r for r in rs if r["status"] == "completed"]
    ovf = [r for r in rs if r["status"] == "overflow"]
    ov = f"{len(done)}/{len(ovf)}"
    if ovf:
        ov += " (t " + ",".join(str(r["steps_done"]) for r in ovf) + ")"
    g = lambda k: [r.get(k, float("nan")) for r in done]
    return [side, self_, nz, h0, ov, ms(g("radial_index"), 3), ms(g("axial_index"), 3),
            ms(g("mean_h_high"), 1), ms(g("mean_h_low"), 1), ms(g("L_empty"), 2),
            ms([r["h_max"] for r in rs], 0), ms(g("drop"), 1), ms(g("step"), 1), ms(g("slides"), 2),
            ms(g("occ"), 1), ms(g("F_A"), 1), ms(g("F_B"), 1),
            dh_needed(g("F_A")) + "/" + dh_needed(g("F_B")), ms(g("mobile"), 2)]


def table(rows):
    print("| " + " | ".join(COLS) + " |")
    print("|" + "---|" * len(COLS))
    for r in rows:
        print("| " + " | ".join(str(c) for c in r) + " |")
    print()


def compact(groups):
    """One row per (side, self, h0) and drum length: the runs in the paper's
    Nz = 40 box (completed/overflowed) and the values of the smallest Nz that
    completed (Nz changes nothing else: the trajectories are the same until a
    column would pass Nz), fAB = 1.2 beside the 0.44 reference."""
    for ny in sorted({k[1] for k in groups}):
        print(f"### Compact: 10 x {ny}, t = 250..300, fAB = 1.2 (0.44 in brackets); "
              f"mean +- s.e. over 3 seeds\n")
        hdr = ["side", "self", "h0", "Nz=40 done/ovf", "Nz used", "radial", "(radial 0.44)",
               "L empty", "(L empty 0.44)", "drop", "step", "slides", "occ", "F_A/F_B",
               "dh_A/dh_B", "(dh 0.44)"]
        print("| " + " | ".join(hdr) + " |")
        print("|" + "---|" * len(hdr))
        keys = sorted({(k[2], k[3], k[5]) for k in groups if k[1] == ny},
                      key=lambda k: (k[0], k[1] != "on", k[2]))
        for side, self_, h0 in keys:
            def pick(fab):
                nzs = sorted(k[4] for k in groups if k[:4] == (fab, ny, side, self_) and k[5] == h0)
                ok = [nz for nz in nzs
                      if all(r["status"] == "completed" for r in groups[(fab, ny, side, self_, nz, h0)])]
                return (groups.get((fab, ny, side, self_, 40, h0)),
                        (ok[0], groups[(fab, ny, side, self_, ok[0], h0)]) if ok else (None, None))
            b40, (nz, rs) = pick("1.2")
            _, (_, ref) = pick("0.44")
            if b40 is None:
                st = "-"
            else:
                done = sum(r["status"] == "completed" for r in b40)
                ovf = [r for r in b40 if r["status"] == "overflow"]
                st = f"{done}/{len(ovf)}" + (" (t " + ",".join(str(r["steps_done"]) for r in ovf) + ")"
                                             if ovf else "")
            if rs is None:
                print("| " + " | ".join([side, self_, str(h0), st] + ["-"] * (len(hdr) - 4)) + " |")
                continue
            g = lambda rr, k: [r.get(k, float("nan")) for r in rr] if rr else []
            fa, fb = g(rs, "F_A"), g(rs, "F_B")
            row_ = [side, self_, str(h0), st, str(nz), ms(g(rs, "radial_index"), 3),
                    "(" + ms(g(ref, "radial_index"), 3) + ")", ms(g(rs, "L_empty"), 2),
                    "(" + ms(g(ref, "L_empty"), 2) + ")", ms(g(rs, "drop"), 1),
                    ms(g(rs, "step"), 1), ms(g(rs, "slides"), 2), ms(g(rs, "occ"), 1),
                    f"{np.mean(fa):.1f}/{np.mean(fb):.1f}", dh_needed(fa) + "/" + dh_needed(fb),
                    "(" + dh_needed(g(ref, "F_A")) + "/" + dh_needed(g(ref, "F_B")) + ")"]
            print("| " + " | ".join(row_) + " |")
        print()


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("run")
    args = ap.parse_args()
    groups = {}
    for d in sorted(glob.glob(os.path.join(args.run, "*"))):
        m = NAME.search(os.path.basename(d))
        if not m or not os.path.exists(os.path.join(d, "run.json")):
            continue
        g = m.groupdict()
        key = (g["fab"], int(g["ny"]), g["side"], g["self"], int(g["nz"]), int(g["h0"]))
        groups.setdefault(key, []).append(one_run(d, 250, 300, 300))
    if not groups:
        sys.exit("no runs")
    for fab in sorted({k[0] for k in groups}, key=lambda s: -float(s)):
        for ny in sorted({k[1] for k in groups}):
            keys = sorted((k for k in groups if k[0] == fab and k[1] == ny),
                          key=lambda k: (k[2], k[3] != "on", k[4], k[5]))
            if not keys:
                continue
            seeds = max(len(groups[k]) for k in keys)
            print(f"### fAB = {fab}, 10 x {ny}, t = 250..300, {seeds} seeds "
                  f"(mean +- s.e.; done/ovf = completed/overflowed)\n")
            table([row(k[2:], groups[k]) for k in keys])
    compact(groups)
    longs = sorted(glob.glob(os.path.join(args.run, "long-*")))
    if longs:
        print("### Long runs: 10 x 200 x 60, h0 16, fAB 1.2, seed 1, t = 2500..3000\n")
        rows = []
        for d in longs:
            m = re.search(r"long-fab[\d.]+-(uphill|downhill)-self(on|off)", d)
            if not m or not os.path.exists(os.path.join(d, "run.json")):
                continue
            r = one_run(d, 2500, 3000, 3000)
            rows.append(row((m.group(1), m.group(2), 60, 16), [r]))
        table(rows)


if __name__ == "__main__":
    main()
