#!/usr/bin/env python3
"""study_table.py DIR [DRUMCA]: the table of docs/interpretation.md.

Reads every run directory under DIR (made by studies/2026-12-12-readings/study.sh), scores each
with `drumca criteria --json` (the criteria of docs/criteria.md), and prints
one row per reading (friction side, self term, h0, nz): the mean and the
spread (min..max) over seeds of each criterion, and how many seeds satisfy
each single-run claim. Only the standard library and numpy are used."""
import collections
import json
import os
import re
import subprocess
import sys

import numpy as np

root = sys.argv[1]
drumca = sys.argv[2] if len(sys.argv) > 2 else "build/drumca"
pattern = re.compile(r"^(uphill|downhill)-self(on|off)-h(\d+)-nz(\d+)-s(\d+)$")
groups = collections.defaultdict(list)
for name in sorted(os.listdir(root)):
    m = pattern.match(name)
    if not m:
        continue
    path = os.path.join(root, name)
    info = json.load(open(os.path.join(path, "run.json")))
    ts = np.atleast_1d(np.genfromtxt(os.path.join(path, "timeseries.csv"),
                                     delimiter=",", names=True))
    row = {"status": info["status"], "h_max": float(np.max(ts["h_max"])),
           "t_end": int(ts["t"][-1])}
    if info["status"] == "completed":
        out = subprocess.run([drumca, "criteria", path, "--json"],
                             capture_output=True, text=True)
        if out.returncode == 0:
            c = json.loads(out.stdout)
            row.update(
                radial100=c["C1_radial"]["radial_index"],
                sandwich=c["C1_radial"]["sandwich"]["holds"],
                axial1k=c["C2_axial"]["early"]["axial_index"],
                axial10k=c["C2_axial"]["late"]["axial_index"],
                clean10k=c["C2_axial"]["late"]["clean_fraction"],
                bands10k=c["C2_axial"]["late"]["n_bands"],
                front=c["C3_front"]["front_band_fraction"],
                s_shape=c["C4_profile"]["s_shape"],
                upper=c["C4_profile"]["upper_width"],
                lower=c["C4_profile"]["lower_width"],
                asym=c["C5_fig4"]["asymmetry"],
                corr_b=c["C5_fig4"]["corr_b"],
                corr_a=c["C5_fig4"]["corr_a"])
    key = (m.group(1), m.group(2), int(m.group(3)), int(m.group(4)))
    groups[key].append(row)


def stat(rows, k, fmt="%.3f"):
    v = [r[k] for r in rows if k in r and r[k] is not None
         and not (isinstance(r[k], float) and np.isnan(r[k]))]
    if not v:
        return "-"
    v = np.array(v, dtype=float)
    return (fmt % v.mean()) + (" (" + fmt % v.min() + ".." + fmt % v.max() + ")"
                               if len(v) > 1 else "")


def count(rows, k):
    return "%d/%d" % (sum(1 for r in rows if r.get(k)), len(rows))


print("| friction-side | self-term | h0 | nz | completed | h_max | radial t=100 "
      "| sandwich | axial t=1000 | axial t=10^4 | clean t=10^4 | bands t=10^4 "
      "| front bands | S-shape | plateaus up/low | asymmetry | corr B | corr A |")
print("|" + "---|" * 18)
for key in sorted(groups, key=lambda k: (k[0] != "uphill", k[1] != "on",
                                         k[3], k[2])):
    rows = groups[key]
    done = sum(1 for r in rows if r["status"] == "completed")
    print("| %s | %s | %d | %d | %d/%d | %s | %s | %s | %s | %s | %s | %s | %s "
          "| %s | %s/%s | %s | %s | %s |" % (
              key[0], key[1], key[2], key[3], done, len(rows),
              stat(rows, "h_max", "%.0f"), stat(rows, "radial100"),
              count(rows, "sandwich"), stat(rows, "axial1k"),
              stat(rows, "axial10k"), stat(rows, "clean10k", "%.2f"),
              stat(rows, "bands10k", "%.1f"), stat(rows, "front", "%.2f"),
              count(rows, "s_shape"), stat(rows, "upper", "%.1f"),
              stat(rows, "lower", "%.1f"), stat(rows, "asym", "%.2f"),
              stat(rows, "corr_b", "%.2f"), stat(rows, "corr_a", "%.2f")))
