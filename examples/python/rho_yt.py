#!/usr/bin/env python3
"""rho(y, t), the axial space-time diagram of the paper's drum, with drumca.Sim.

Runs drumca.Sim(nx=10, ny=NY, nz=40) with the default frictions, samples
sim.rho_y() every --every steps (and at step 0), and saves rho(y, t) as an
image: y across, t down.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/rho_yt.py --out rho_yt.png
"""
import argparse

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import drumca  # noqa: E402


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--steps", type=int, default=2000, help="time steps (2000)")
    p.add_argument("--every", type=int, default=20,
                   help="steps between samples of rho(y) (20)")
    p.add_argument("--ny", type=int, default=200, help="drum length (200)")
    p.add_argument("--out", default="rho_yt.png", help="PNG file to write")
    a = p.parse_args()
    if a.steps < 0 or a.every < 1:
        p.error("--steps must be >= 0 and --every >= 1")

    sim = drumca.Sim(nx=10, ny=a.ny, nz=40)
    rows, ts = [sim.rho_y()], [0]
    while sim.t < a.steps:
        sim.step(min(a.every, a.steps - sim.t))
        rows.append(sim.rho_y())
        ts.append(sim.t)
    rho = np.array(rows)

    fig, ax = plt.subplots(figsize=(6, 4.5))
    im = ax.imshow(rho, aspect="auto", origin="upper", cmap="viridis",
                   vmin=0.0, vmax=1.0, interpolation="nearest",
                   extent=(-0.5, a.ny - 0.5, max(ts[-1], 1), 0))
    fig.colorbar(im, ax=ax, label="rho (B fraction)")
    ax.set_xlabel("y (cells)")
    ax.set_ylabel("t (steps)")
    ax.set_title("rho(y, t): nx=10, ny=%d, nz=40" % a.ny)
    fig.tight_layout()
    fig.savefig(a.out, dpi=100)
    print("wrote %s (%d samples x %d slices)" % (a.out, rho.shape[0],
                                                   rho.shape[1]))


if __name__ == "__main__":
    main()
