#!/usr/bin/python3
"""colour_order_stats.py: a colour order of bench/colour_order.c against the
serial runs and the sector runs of studies/2026-12-12-sector-statistics/sector-study.sh.

    colour_order_stats.py STUDY_DIR MODE FILE

STUDY_DIR holds serial/seed*/ and MODE/seed*/ (drumca run outputs of
sector-study.sh, MODE k8 or k20); FILE is colour_order's output for the
same reading, drum and K, one line a seed. For each quantity (odd minus
even slabs of rho(y), of the mean height, of the height at each x; the
profile h(x)) it prints mean +- sd over the seeds for serial, for MODE
(drumca's order) and for FILE's order, and the difference of each from
serial with z = Delta / its standard error (as sector_stats.py).
"""
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)),
                                "..", "scripts"))
import sector_stats as S  # noqa: E402


def main():
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    root, mode, path = sys.argv[1:]
    serial = S.load_mode(root, "serial")
    drumca = S.load_mode(root, mode)
    k = S.n_sectors(drumca)
    half = int(serial[0]["info"]["parameters"]["average-from"])
    rows = np.loadtxt(path, ndmin=2)
    nx = serial[0]["h_xy"].shape[0]

    def quantities(run):
        c = S.colour_contrast(run, k, half)
        return np.concatenate([c[:2 + nx], run["profile"]])

    q_serial = np.array([quantities(r) for r in serial])
    q_drumca = np.array([quantities(r) for r in drumca])
    q_other = rows[:, 1:]
    names = (["contrast rho(y)", "contrast h, mean"] +
             [f"contrast h_xy x={x}" for x in range(nx)] +
             [f"profile h x={x}" for x in range(nx)])
    print(f"K = {k}; seeds: serial {len(serial)}, {mode} {len(drumca)}, "
          f"{os.path.basename(path)} {len(rows)}")
    head = (f"{'quantity':<20}{'serial':>20}{'drumca order':>20}"
            f"{'other order':>20}{'D drumca':>10}{'z':>7}{'D other':>10}"
            f"{'z':>7}")
    print(head)
    print("-" * len(head))
    for j, name in enumerate(names):
        a, b, c = q_serial[:, j], q_drumca[:, j], q_other[:, j]
        if not (np.any(a) or np.any(b) or np.any(c)):
            continue
        cells = "".join(f"{np.mean(v):+9.4f} +- {np.std(v, ddof=1):.4f}"
                        for v in (a, b, c))
        db, zb = S.z_score(a, b)
        dc, zc = S.z_score(a, c)
        print(f"{name:<20}{cells}{db:+10.4f}{zb:7.2f}{dc:+10.4f}{zc:7.2f}")


if __name__ == "__main__":
    main()
