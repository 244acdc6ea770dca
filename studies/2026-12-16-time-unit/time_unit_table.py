#!/usr/bin/env python3
"""time_unit_table.py DIR [DRUMCA]: the table of the time-unit study.

Reads the run directories that studies/2026-12-16-time-unit/time_unit_study.sh makes under DIR,
named SETTING-sSEED (SETTING r30, r60, ... or relax; any subset of them),
each a `drumca run` output, and prints per setting the mean +- standard
error over the completed seeds, and their count n, of:

- the onset of axial undulations: the first sampled t with axial_index
  >= 0.02, over the seeds that have one (the seeds without are counted),
  in steps and in drum revolutions;
- the radial index at t = 100 and at the end, the band count at the end;
- k* at t = 2500, 5000 and 10^4, the axial index at 10^4;
- the clean fraction at 10^4 (C2's late sample of `drumca criteria --json`,
  docs/criteria.md), when DRUMCA (default build/drumca) runs;
- slide attempts per step (run.json) and what they are in sweeps of nx*ny;
- the wall time of a run.

Revolutions: Rule 2 (docs/model.md) moves the bottom grain of every
non-empty low-side column, nx/2 * ny of them at most, per rotation, and the
drum holds nx * ny * h0 grains; one revolution is the rotations that carry
that many, so t_rev = t * (nx/2 * ny) / (nx * ny * h0) = t / (2 h0). That
is exact while no low-side column is empty; the row "carried/rotation"
gives the count in the final snapshot (sigma_<t>.npy) as a check.

A t that was not sampled takes the last sample before it. Runs that did
not complete are left out and listed. Only the standard library and numpy
are used (run with a python3 that has numpy, such as /usr/bin/python3)."""
import json
import math
import os
import re
import subprocess
import sys

import numpy as np

ONSET_AXIAL = 0.02
PATTERN = re.compile(r"^(r(\d+)|relax)-s(\d+)$")


def value_at(ts, column, t):
    """The column's value at step t, or at the last sample before it."""
    i = np.searchsorted(ts["t"], t, side="right") - 1
    return float(ts[column][i]) if i >= 0 else math.nan


def criteria_clean(drumca, path):
    """C2's late clean fraction and its step, or None when it cannot run."""
    try:
        out = subprocess.run([drumca, "criteria", path, "--json"],
                             capture_output=True, text=True, timeout=600)
    except (OSError, subprocess.TimeoutExpired):
        return None
    if out.returncode != 0:
        return None
    late = json.loads(out.stdout)["C2_axial"]["late"]
    return late["clean_fraction"], late["t"]


def carried_per_rotation(path, p, t_end):
    """Non-empty low-side columns in the final snapshot, or nan."""
    snap = os.path.join(path, f"sigma_{t_end}.npy")
    if not os.path.exists(snap):
        return math.nan
    sigma = np.load(snap)  # (nx, ny, nz)
    return float(np.count_nonzero(sigma[p["nx"] // 2:, :, 0]))


def read_run(path, drumca):
    info = json.load(open(os.path.join(path, "run.json")))
    if info.get("status") != "completed":
        return None, info.get("status")
    p = info["parameters"]
    ts = np.atleast_1d(np.genfromtxt(os.path.join(path, "timeseries.csv"),
                                     delimiter=",", names=True))
    t_end = int(ts["t"][-1])
    rev_per_step = (p["nx"] // 2) * p["ny"] / (p["nx"] * p["ny"] * p["h0"])
    above = np.nonzero(ts["axial_index"] >= ONSET_AXIAL)[0]
    onset = float(ts["t"][above[0]]) if len(above) else math.nan
    steps = info["steps_done"]
    per_step = info.get("attempts_per_step")
    if per_step is None:
        per_step = info["attempts"] / steps if steps > 0 else math.nan
    row = {
        "onset": onset,
        "onset_rev": onset * rev_per_step,
        "radial100": value_at(ts, "radial_index", 100),
        "radial_end": float(ts["radial_index"][-1]),
        "bands_end": float(ts["n_bands"][-1]),
        "kstar2500": value_at(ts, "k_star", 2500),
        "kstar5000": value_at(ts, "k_star", 5000),
        "kstar10k": value_at(ts, "k_star", 10000),
        "axial10k": value_at(ts, "axial_index", 10000),
        "attempts": per_step,
        "sweeps": per_step / (p["nx"] * p["ny"]),
        "t_end": float(t_end),
        "t_end_rev": t_end * rev_per_step,
        "carried": carried_per_rotation(path, p, t_end),
        "carried_max": float((p["nx"] // 2) * p["ny"]),
        "wall": float(info.get("wall_seconds", math.nan)),
    }
    clean = criteria_clean(drumca, path) if drumca else None
    row["clean"] = clean[0] if clean else math.nan
    row["clean_t"] = clean[1] if clean else None
    return row, "completed"


def mean_se(values):
    """(mean, standard error, n) over the finite values."""
    v = np.array([x for x in values if not math.isnan(x)], dtype=float)
    if len(v) == 0:
        return math.nan, math.nan, 0
    se = float(np.std(v, ddof=1) / math.sqrt(len(v))) if len(v) > 1 else math.nan
    return float(np.mean(v)), se, len(v)


def cell(values, fmt):
    m, se, n = mean_se(values)
    if n == 0:
        return "-"
    s = format(m, fmt)
    if not math.isnan(se):
        s += " +- " + format(se, fmt)
    return s + f" ({n})"


def main():
    if len(sys.argv) < 2:
        sys.exit("usage: time_unit_table.py DIR [DRUMCA]")
    root = sys.argv[1]
    drumca = sys.argv[2] if len(sys.argv) > 2 else "build/drumca"
    if not (os.path.isfile(drumca) and os.access(drumca, os.X_OK)):
        drumca = None
    groups, left_out = {}, []
    for name in sorted(os.listdir(root)):
        m = PATTERN.match(name)
        path = os.path.join(root, name)
        if not m or not os.path.isfile(os.path.join(path, "run.json")):
            continue
        row, status = read_run(path, drumca)
        if row is None:
            left_out.append(f"{name} ({status})")
            continue
        key = (0, int(m.group(2))) if m.group(2) else (1, 0)
        groups.setdefault(key, (m.group(1), []))[1].append(row)
    if not groups:
        sys.exit(f"time_unit_table.py: no completed runs under {root}")
    keys = sorted(groups)
    names = [groups[k][0] for k in keys]
    rows = [
        ("onset t (axial >= 0.02)", "onset", ".0f"),
        ("onset, revolutions", "onset_rev", ".1f"),
        ("seeds without onset", None, None),
        ("radial index t=100", "radial100", ".3f"),
        ("radial index end", "radial_end", ".3f"),
        ("bands end", "bands_end", ".1f"),
        ("k* t=2500", "kstar2500", ".3f"),
        ("k* t=5000", "kstar5000", ".3f"),
        ("k* t=10^4", "kstar10k", ".3f"),
        ("axial index t=10^4", "axial10k", ".4f"),
        ("clean fraction (C2 late)", "clean", ".3f"),
        ("attempts/step", "attempts", ".0f"),
        ("sweeps/step", "sweeps", ".1f"),
        ("end t, revolutions", "t_end_rev", ".1f"),
        ("carried/rotation (end)", "carried", ".0f"),
        ("wall s/run", "wall", ".1f"),
    ]
    table = [["setting"] + names]
    for label, field, fmt in rows:
        line = [label]
        for k in keys:
            runs = groups[k][1]
            if field is None:
                line.append(f"{sum(math.isnan(r['onset']) for r in runs)} of {len(runs)}")
            else:
                line.append(cell([r[field] for r in runs], fmt))
        table.append(line)
    widths = [max(len(r[i]) for r in table) for i in range(len(table[0]))]
    for i, line in enumerate(table):
        print("  ".join(c.ljust(w) if j == 0 else c.rjust(w)
                        for j, (c, w) in enumerate(zip(line, widths))).rstrip())
        if i == 0:
            print("  ".join("-" * w for w in widths))
    print()
    print("mean +- standard error over seeds (n seeds); onset over the seeds "
          "with one.")
    first = groups[keys[0]][1][0]
    print(f"revolutions: t * (nx/2 * ny) / (nx * ny * h0), the "
          f"{first['carried_max']:.0f} grains a rotation carries when no "
          "low-side column is empty;")
    share = [r["carried"] / r["carried_max"] for k in keys
             for r in groups[k][1] if not math.isnan(r["carried"])]
    if share:
        lo, hi = 100 * min(share), 100 * max(share)
        print(f"  the final snapshots carry {lo:.0f}..{hi:.0f} % of that, "
              f"so revolutions are overstated by about {100 - hi:.0f}.."
              f"{100 - lo:.0f} %.")
    clean_t = {r["clean_t"] for k in keys for r in groups[k][1]} - {None}
    if drumca is None:
        print("clean fraction: skipped (no drumca binary to run "
              "`drumca criteria --json`).")
    elif clean_t:
        print("clean fraction: slices with rho < 0.2 or > 0.8 at t = "
              + ", ".join(str(t) for t in sorted(clean_t))
              + " (drumca criteria --json, C2 late).")
    if left_out:
        print("not completed, left out: " + ", ".join(left_out))


if __name__ == "__main__":
    main()
