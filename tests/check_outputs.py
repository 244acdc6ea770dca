#!/usr/bin/env python3
"""check_outputs.py BIN WORKDIR: runs drumca and reads every output with
real readers: numpy for .npy and .csv, VTK's XML reader for .vti, json for
run.json. Checks shapes, dtypes, the packing invariant and particle counts
of the snapshots, and that the time series agree with the snapshots they
can be recomputed from. Exits 77 (skipped) when numpy or VTK is missing."""
import json
import os
import shutil
import subprocess
import sys

try:
    import numpy as np
except ImportError as e:
    print(f"SKIP: numpy is not importable ({e}); install python3-numpy")
    sys.exit(77)
try:
    from vtkmodules.util.numpy_support import vtk_to_numpy
    from vtkmodules.vtkIOXML import vtkXMLImageDataReader
except ImportError as e:
    print(f"SKIP: VTK is not importable ({e}); install python3-vtk9")
    sys.exit(77)

BIN, WORK = sys.argv[1], sys.argv[2]
shutil.rmtree(WORK, ignore_errors=True)
os.makedirs(WORK)
failures = 0
checks = 0


def check(cond, what):
    global failures, checks
    checks += 1
    print(("ok: " if cond else "FAIL: ") + what)
    if not cond:
        failures += 1


NX, NY, NZ, H0, STEPS, EVERY = 8, 32, 24, 7, 40, 10
out = os.path.join(WORK, "run")
cmd = [BIN, "run", "--nx", str(NX), "--ny", str(NY), "--nz", str(NZ),
       "--h0", str(H0), "--r", "3", "--steps", str(STEPS), "--sample-every",
       str(EVERY), "--snapshot-at", f"0,20,{STEPS}", "--lambda", "0.4",
       "--seed", "12", "--out", out]
res = subprocess.run(cmd, capture_output=True, text=True)
check(res.returncode == 0, f"drumca run exits 0 ({res.stderr.strip()})")

info = json.load(open(os.path.join(out, "run.json")))
params = info["parameters"]
check(info["status"] == "completed", "run.json status completed")
check(info["steps_done"] == STEPS, "run.json steps_done")
check(info["attempts"] == STEPS * 3 * NX * NY, "run.json attempts = steps*r*nx*ny")
check(0 < info["accepted"] <= info["attempts"], "run.json accepted in range")
for key in ["nx", "ny", "nz", "h0", "fill", "faa", "fab", "fbb", "r", "lambda",
            "steps", "seed", "end-wall", "x-wall", "floor", "slide-unit", "relax-cap",
            "friction-side", "self-term", "sample-every", "snapshot-at",
            "average-from", "out"]:
    check(key in params, f"run.json has parameter {key}")
for key in ["version", "start_time", "end_time", "wall_seconds"]:
    check(key in info, f"run.json has {key}")

ts = np.genfromtxt(os.path.join(out, "timeseries.csv"), delimiter=",",
                   names=True)
expected_t = np.arange(0, STEPS + 1, EVERY)
check(np.array_equal(ts["t"], expected_t), "timeseries t = 0, 10, ..., steps")
check(ts["accepted"].sum() == info["accepted"],
      "accepted per sample sums to the total")

rho = np.load(os.path.join(out, "rho_y.npy"))
check(rho.dtype == np.float32 and rho.shape == (len(expected_t), NY),
      f"rho_y.npy float32 (samples, ny): {rho.dtype} {rho.shape}")

n = NX * NY * H0
for t in [0, 20, STEPS]:
    sigma = np.load(os.path.join(out, f"sigma_{t}.npy"))
    check(sigma.dtype == np.uint8 and sigma.shape == (NX, NY, NZ),
          f"sigma_{t}.npy uint8 (nx, ny, nz)")
    h = (sigma > 0).sum(axis=2)
    packed = all(((sigma[..., z] > 0) == (z < h)).all() for z in range(NZ))
    check(packed, f"sigma_{t}: every column packed")
    check((sigma == 1).sum() == round(0.4 * n) and (sigma == 2).sum()
          == n - round(0.4 * n), f"sigma_{t}: species conserved")
    # rho(y) recomputed from the snapshot equals the stored sample
    row = list(expected_t).index(t)
    b = (sigma == 2).sum(axis=(0, 2))
    tot = (sigma > 0).sum(axis=(0, 2))
    rho_t = np.where(tot > 0, b / np.maximum(tot, 1), 0.0).astype(np.float32)
    check(np.array_equal(rho_t, rho[row]), f"rho_y row at t = {t} matches sigma_{t}")
    phi = (sigma == 2).sum() / (sigma > 0).sum()
    axial = np.var(rho_t.astype(np.float64)) / (phi * (1 - phi))
    check(abs(axial - ts["axial_index"][row]) < 1e-6,
          f"axial_index at t = {t} recomputed from the snapshot")
    tops = [sigma[x, y, h[x, y] - 1] for x in range(NX) for y in range(NY)
            if h[x, y] > 0]
    check(abs(np.mean(np.array(tops) == 2) - ts["surface_b_fraction"][row])
          < 1e-12, f"surface_b_fraction at t = {t}")
    check(abs(h[: NX // 2].mean() - ts["mean_h_high"][row]) < 1e-12 and
          abs(h[NX // 2:].mean() - ts["mean_h_low"][row]) < 1e-12,
          f"mean heights at t = {t}")
    check(h.max() == ts["h_max"][row], f"h_max at t = {t}")

    reader = vtkXMLImageDataReader()
    reader.SetFileName(os.path.join(out, f"sigma_{t}.vti"))
    reader.Update()
    img = reader.GetOutput()
    # One cube per cell: points 0..n on each axis, bounds the drum's.
    check(img.GetDimensions() == (NX + 1, NY + 1, NZ + 1),
          f"sigma_{t}.vti point dimensions (nx+1, ny+1, nz+1)")
    check(tuple(img.GetBounds()) == (0, NX, 0, NY, 0, NZ),
          f"sigma_{t}.vti bounds 0..nx, 0..ny, 0..nz")
    arr = img.GetCellData().GetArray("sigma")
    check(arr is not None and arr.GetNumberOfTuples() == NX * NY * NZ,
          f"sigma_{t}.vti has cell array sigma of nx*ny*nz values")
    if arr is not None and arr.GetNumberOfTuples() == NX * NY * NZ:
        v = vtk_to_numpy(arr).reshape(NZ, NY, NX).transpose(2, 1, 0)
        check(np.array_equal(v, sigma), f"sigma_{t}.vti equals sigma_{t}.npy")
    fd = img.GetFieldData()
    got = {}
    for i in range(fd.GetNumberOfArrays()):
        a = fd.GetAbstractArray(i)
        got[a.GetName()] = (a.GetValue(0) if a.IsA("vtkStringArray")
                            else vtk_to_numpy(a)[0])
    check(got.get("step") == t, f"sigma_{t}.vti FieldData step = {t}")
    # Every parameter run.json gives of the model, with the same value
    # (run.json writes the seed as a string, fill null when h0 is given).
    for key in ["nx", "ny", "nz", "h0", "faa", "fab", "fbb", "r", "lambda",
                "seed", "end-wall", "x-wall", "floor", "slide-unit",
                "relax-cap", "friction-side", "self-term"]:
        want = params[key]
        have = got.get(key)
        if key == "seed":
            same = have is not None and int(have) == int(want)
        else:
            same = have is not None and have == want
        check(same, f"sigma_{t}.vti FieldData {key} = run.json's {want!r}"
              f" (got {have!r})")
    check("fill" not in got, f"sigma_{t}.vti FieldData: no fill with h0 given")
    check(got.get("sectors") == 0, f"sigma_{t}.vti FieldData sectors = 0")

prof = np.genfromtxt(os.path.join(out, "profile_h.csv"), delimiter=",",
                     names=True)
check(len(prof) == NX and np.array_equal(prof["x"], np.arange(NX)),
      "profile_h.csv has one row per x")
# average over the samples with t >= steps/2 (the default window)
window = [t for t in expected_t if t >= STEPS // 2]
check(info["profile_samples"] == len(window), "profile sample count")
check(abs(prof["h_mean"].mean() - H0) < 1e-9,
      "profile mean over x equals h0 (particles are conserved)")

# With --average-from = steps - 1 the maps average one sample (t = steps,
# samples fall every 10 steps) and the fluxes one step; the maps equal the
# fields of the last snapshot, recomputed here with numpy.
out2 = os.path.join(WORK, "window")
res = subprocess.run(cmd[:-1] + [out2, "--average-from", str(STEPS - 1)],
                     capture_output=True, text=True)
check(res.returncode == 0, "run with --average-from = steps")
sigma = np.load(os.path.join(out2, f"sigma_{STEPS}.npy"))
h = (sigma > 0).sum(axis=2).astype(np.float64)
b = (sigma == 2).sum(axis=2)
h_xy = np.load(os.path.join(out2, "h_xy.npy"))
rho_xy = np.load(os.path.join(out2, "rho_xy.npy"))
grad = np.load(os.path.join(out2, "grad_h.npy"))
check(h_xy.shape == (NX, NY) and h_xy.dtype == np.float64, "h_xy.npy (nx, ny) float64")
check(np.array_equal(h_xy, h), "h_xy equals the snapshot's heights")
check(np.allclose(rho_xy, np.where(h > 0, b / np.maximum(h, 1), 0), atol=1e-15),
      "rho_xy equals the snapshot's B / h")
gx, gy = np.gradient(h)
check(grad.shape == (2, NX, NY) and np.array_equal(grad[0], gx) and
      np.array_equal(grad[1], gy), "grad_h equals numpy.gradient of h")
for name in ["flux_a", "flux_b"]:
    f = np.load(os.path.join(out2, name + ".npy"))
    # one step in the window: the mean per step is the integer sum itself
    check(f.shape == (2, NX, NY) and np.array_equal(f, np.round(f)) and
          (f[0] >= 0).all(), f"{name}.npy: integer displacements, dx >= 0")
fa = np.load(os.path.join(out2, "flux_a.npy"))
fb = np.load(os.path.join(out2, "flux_b.npy"))
info2 = json.load(open(os.path.join(out2, "run.json")))
ts2 = np.genfromtxt(os.path.join(out2, "timeseries.csv"), delimiter=",", names=True)
moved_x = fa[0].sum() + fb[0].sum()
check(0 < moved_x <= ts2["accepted"][-1],
      "x-displacements of the last step bounded by its accepted slides")

print(f"{checks - failures} passed, {failures} failed")
sys.exit(1 if failures else 0)
