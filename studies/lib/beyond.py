"""beyond.py: what the studies of issue 24 (items 2-5) share.

Imported by the analysis scripts of studies/2026-12-22-instability,
-coarsening-law, -drum-size and -rotation-rate (each puts this folder on
sys.path). Only the standard library and numpy; matplotlib (Debian's
python3-matplotlib) only in `figure()`, so that the tables are written
even where it is missing.

Everything is computed from what `drumca run` writes: run.json,
timeseries.csv and rho_y.npy (rho(y), the B fraction of slice y, one row
per sample of timeseries.csv; docs/observables.md)."""
import csv
import json
import math
import os
import sys

import numpy as np

# The onset threshold of the earlier studies (docs/criteria.md's axial
# undulations): the first time the axial index reaches it.
ONSET_AXIAL = 0.02
# drumca's band hysteresis (docs/observables.md, DRUMCA_BAND_DELTA).
BAND_DELTA = 0.1


# ---------------------------------------------------------------- runs


def read_run(path):
    """The run in directory PATH as a dict: 'dir', 'info' (run.json),
    'p' (its parameters), 'ts' (timeseries.csv as a numpy record array),
    't' (the sampled steps), 'rho' (rho_y.npy, float64, one row a sample;
    None when absent). None when the run is not completed. Raises on an
    unreadable directory."""
    info = json.load(open(os.path.join(path, "run.json")))
    if info.get("status") != "completed":
        return None
    ts = np.atleast_1d(np.genfromtxt(os.path.join(path, "timeseries.csv"),
                                     delimiter=",", names=True))
    rho_path = os.path.join(path, "rho_y.npy")
    rho = np.load(rho_path).astype(np.float64) if os.path.exists(rho_path) else None
    if rho is not None and rho.shape[0] != len(ts):
        raise ValueError(f"{path}: rho_y.npy has {rho.shape[0]} rows, "
                         f"timeseries.csv {len(ts)}")
    return {"dir": path, "info": info, "p": info["parameters"], "ts": ts,
            "t": ts["t"].astype(np.float64), "rho": rho}


def steps_per_revolution(p):
    """Steps of one drum revolution: Rule 2 carries nx/2 * ny grains a
    rotation and the drum holds nx * ny * h0 (studies/2026-12-16-time-unit),
    so 2 h0 steps (exact while no low-side column is empty)."""
    return 2.0 * p["h0"]


def mixture_axial(p):
    """The axial index of a random mixture, about 1 / (grains a slice) =
    1 / (nx h0): the noise floor that a fixed onset threshold meets
    sooner in a small drum (0.017 at 6 x h0 10, 0.0016 at 20 x h0 32)."""
    return 1.0 / (p["nx"] * p["h0"])


def sweeps_per_step(run):
    """Slide attempts a step in sweeps of nx * ny (r for --slide-unit
    sweep; the measured mean for relax), from run.json."""
    p = run["p"]
    steps = max(run["t"][-1], 1.0)
    return run["info"]["attempts"] / steps / (p["nx"] * p["ny"])


# ---------------------------------------------------------------- spectra


def mode(rho, m):
    """Complex amplitude of wavenumber index m (k = 2 pi m / ny) of every
    row of rho (samples x ny): (2/ny) sum_y (rho - mean) exp(-i k y), so
    rho = c + a cos(k y) gives a."""
    ny = rho.shape[-1]
    y = np.arange(ny)
    d = rho - rho.mean(axis=-1, keepdims=True)
    return (2.0 / ny) * (d @ np.exp(-2j * np.pi * m * y / ny))


def power(rho):
    """|FFT|^2 of each row of rho minus its mean, m = 0 .. ny/2."""
    d = rho - rho.mean(axis=-1, keepdims=True)
    return np.abs(np.fft.rfft(d, axis=-1)) ** 2


def k_peak(rho):
    """The spectrum's peak wavenumber 2 pi m* / ny of each row (nan for a
    flat row), as drumca's k_star."""
    p = power(np.atleast_2d(rho))
    p[:, 0] = 0
    m = np.argmax(p, axis=1).astype(np.float64)
    m[p.max(axis=1) <= 0] = np.nan
    return 2 * np.pi * m / rho.shape[-1]


def k_mean(rho):
    """The power-weighted mean wavenumber <k> of each row (m >= 1)."""
    p = power(np.atleast_2d(rho))[:, 1:]
    k = 2 * np.pi * np.arange(1, p.shape[1] + 1) / rho.shape[-1]
    s = p.sum(axis=1)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(s > 0, (p * k).sum(axis=1) / s, np.nan)


# ---------------------------------------------------------------- bands


def bands(row, phi, periodic, delta=BAND_DELTA):
    """The bands of one rho(y) row, counted as drumca counts n_bands
    (hysteresis around phi +- delta): a list of [start, end, kind] (end
    exclusive, kind 'A' or 'B'); with periodic ends the last band joins
    the first when they are of one kind (then its end passes ny)."""
    ny = len(row)
    kinds = np.where(row > phi + delta, 1, np.where(row < phi - delta, -1, 0))
    first = np.nonzero(kinds)[0]
    if len(first) == 0:
        return []
    out = []
    cur = kinds[first[0]]
    start = 0
    for y in range(first[0] + 1, ny):
        if kinds[y] != 0 and kinds[y] != cur:
            out.append([start, y, cur])
            start, cur = y, kinds[y]
    out.append([start, ny, cur])
    if periodic and len(out) > 1 and out[0][2] == out[-1][2]:
        last = out.pop()
        out[0] = [last[0], out[0][1] + ny, last[2]]
    return [[a, b, "B" if k > 0 else "A"] for a, b, k in out]


def _overlaps(a, b, ny):
    """Whether intervals a, b (possibly passing ny) share a slice."""
    sa = set(y % ny for y in range(a[0], a[1]))
    return any((y % ny) in sa for y in range(b[0], b[1]))


def vanished(prev, cur, ny):
    """The bands of PREV (a bands() list) with no band of their kind
    overlapping them in CUR: the ones that disappeared between the two."""
    return [b for b in prev
            if not any(c[2] == b[2] and _overlaps(b, c, ny) for c in cur)]


# ---------------------------------------------------------------- time


def onset(t, axial, threshold=ONSET_AXIAL):
    """The first time the axial index reaches THRESHOLD, interpolated in
    ln(axial) between the samples around the crossing; nan if never."""
    above = np.nonzero(axial >= threshold)[0]
    if len(above) == 0:
        return math.nan
    i = above[0]
    if i == 0 or axial[i - 1] <= 0:
        return float(t[i])
    a0, a1 = math.log(axial[i - 1]), math.log(axial[i])
    if a1 == a0:
        return float(t[i])
    return float(t[i - 1] + (t[i] - t[i - 1]) * (math.log(threshold) - a0) / (a1 - a0))


def first_at_least(t, y, level):
    """The index of the first sample with y >= level, or None."""
    i = np.nonzero(y >= level)[0]
    return int(i[0]) if len(i) else None


def saturation(y, tail=0.2):
    """The median of the last TAIL fraction of y: its plateau."""
    n = max(1, int(round(len(y) * tail)))
    return float(np.median(y[-n:]))


def fit_line(x, y):
    """Least squares y = a + b x: (a, b, se_b); se_b nan under 3 points."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    n = len(x)
    if n < 2 or np.ptp(x) == 0:
        return math.nan, math.nan, math.nan
    b, a = np.polyfit(x, y, 1)
    if n < 3:
        return a, b, math.nan
    res = y - (a + b * x)
    se = math.sqrt(res @ res / (n - 2) / ((x - x.mean()) @ (x - x.mean())))
    return a, b, se


def growth_rate(t, amp, t0=-math.inf, t1=math.inf):
    """The growth rate sigma of ln|amp| against t (the slope, per step)
    over t0 <= t <= t1 and amp > 0, its standard error, and the points
    used: (sigma, se, n)."""
    amp = np.asarray(amp, float)
    use = (t >= t0) & (t <= t1) & (amp > 0)
    _, b, se = fit_line(t[use], np.log(amp[use]))
    return b, se, int(use.sum())


def peak_growth(t, axial, window):
    """The largest growth rate of the band amplitude, half the slope of
    ln(axial index) fitted over WINDOW consecutive samples (the index is
    a variance), and the time at the window's middle: (sigma, t)."""
    best, when = math.nan, math.nan
    la = np.log(np.maximum(axial, 1e-12))
    for i in range(0, len(t) - window + 1):
        _, b, _ = fit_line(t[i:i + window], la[i:i + window])
        if not math.isnan(b) and (math.isnan(best) or b / 2 > best):
            best, when = b / 2, float(np.mean(t[i:i + window]))
    return best, when


def homogeneous_run(run, window=8):
    """What the drum-size and rotation-rate studies measure of a run from
    the mixture, a dict: 'saturation' (the axial index's plateau),
    'segregated' (1.0 when it reaches ONSET_AXIAL), 'onset_rev' (the index
    reaching ONSET_AXIAL), 'onset_5x_rev' (reaching 5 x mixture_axial),
    't_half_rev' (reaching half the plateau), all in revolutions;
    'lambda_half' (2 pi / k* of rho(y) at the first sample at half the
    plateau), 'growth_per_step' and 'growth_per_rev' (peak_growth over
    WINDOW samples). nan where a run never gets there."""
    p, t, ax = run["p"], run["t"], run["ts"]["axial_index"]
    spr = steps_per_revolution(p)
    sat = saturation(ax)
    seg = sat >= ONSET_AXIAL
    lam = math.nan
    if seg:
        lam = 2 * np.pi / k_peak(run["rho"][first_at_least(t, ax, sat / 2)])[0]
    g, _ = peak_growth(t, ax, window)
    return {"saturation": sat, "segregated": 1.0 if seg else 0.0,
            "onset_rev": onset(t, ax) / spr,
            "onset_5x_rev": onset(t, ax, 5 * mixture_axial(p)) / spr,
            "t_half_rev": onset(t, ax, sat / 2) / spr if seg else math.nan,
            "lambda_half": lam, "growth_per_step": g, "growth_per_rev": g * spr}


def log_samples(t, t0, per_decade=10):
    """Indices of the samples with t >= t0 nearest to PER_DECADE
    log-spaced times (each once), so that a fit weighs every decade
    alike rather than the last one."""
    ok = np.nonzero(t >= max(t0, 1))[0]
    if len(ok) == 0:
        return ok
    lo, hi = math.log10(t[ok[0]]), math.log10(t[ok[-1]])
    grid = 10 ** np.arange(lo, hi + 1e-9, 1.0 / per_decade)
    idx = sorted(set(int(ok[np.argmin(np.abs(t[ok] - g))]) for g in grid))
    return np.array(idx, dtype=int)


# ---------------------------------------------------------------- fits


def _aic(rss, n, k):
    """AICc of a least-squares fit with k parameters (the error variance
    counted as one more), nan when n <= k + 2."""
    q = k + 1
    if n <= q + 1 or rss <= 0:
        return math.nan
    return n * math.log(rss / n) + 2 * q + 2 * q * (q + 1) / (n - q - 1)


def _linear(cols, y):
    a = np.column_stack(cols)
    coef, *_ = np.linalg.lstsq(a, y, rcond=None)
    res = y - a @ coef
    return coef, float(res @ res)


def _profile(t, y, law, lo, hi):
    """Minimise the RSS over the exponent alpha of a law linear in its
    other parameters: a grid, then golden sections around its best."""
    def rss(alpha):
        return _linear(law(t, alpha), y)[1]
    grid = np.linspace(lo, hi, 121)
    vals = [rss(a) for a in grid]
    i = int(np.argmin(vals))
    a, b = grid[max(i - 1, 0)], grid[min(i + 1, len(grid) - 1)]
    g = (math.sqrt(5) - 1) / 2
    for _ in range(60):
        c, d = b - g * (b - a), a + g * (b - a)
        if rss(c) < rss(d):
            b = d
        else:
            a = c
    alpha = (a + b) / 2
    coef, r = _linear(law(t, alpha), y)
    return alpha, coef, r


# The laws L(t) of the coarsening study, each fitted to L itself.
LAWS = ("log", "power", "power+offset")


def fit_law(name, t, y):
    """Least-squares fit of law NAME to y(t): a dict with 'params'
    (log: a, b of a + b ln t; power: c, alpha of c t^alpha;
    power+offset: L0, c, alpha of L0 + c t^alpha, which is an arrest at
    L0 when alpha < 0 and c < 0), 'rss', 'n', 'k' (parameters), 'aic'
    (AICc). Raises ValueError for an unknown NAME."""
    t, y = np.asarray(t, float), np.asarray(y, float)
    n = len(t)
    if name == "log":
        coef, rss = _linear([np.ones(n), np.log(t)], y)
        params, k = {"a": coef[0], "b": coef[1]}, 2
    elif name == "power":
        alpha, coef, rss = _profile(t, y, lambda tt, al: [tt ** al], -2.0, 2.0)
        params, k = {"c": coef[0], "alpha": alpha}, 2
    elif name == "power+offset":
        alpha, coef, rss = _profile(
            t, y, lambda tt, al: [np.ones(len(tt)), tt ** al], -2.0, 2.0)
        params, k = {"L0": coef[0], "c": coef[1], "alpha": alpha}, 3
    else:
        raise ValueError(f"unknown law {name}")
    return {"params": params, "rss": rss, "n": n, "k": k, "aic": _aic(rss, n, k)}


def predict_law(fit, name, t):
    """The fitted law's values at t."""
    p, t = fit["params"], np.asarray(t, float)
    if name == "log":
        return p["a"] + p["b"] * np.log(t)
    if name == "power":
        return p["c"] * t ** p["alpha"]
    return p["L0"] + p["c"] * t ** p["alpha"]


# ---------------------------------------------------------------- stats


def mean_se(values):
    """(mean, standard error, n) over the finite values; se nan for n < 2."""
    v = np.asarray([x for x in values if x is not None and np.isfinite(x)], float)
    if len(v) == 0:
        return math.nan, math.nan, 0
    if len(v) == 1:
        return float(v[0]), math.nan, 1
    return float(v.mean()), float(v.std(ddof=1) / math.sqrt(len(v))), len(v)


def jackknife(samples, stat):
    """STAT(samples) and its jackknife standard error over the leave-one-
    out sub-samples (SAMPLES a list, STAT a function of a list)."""
    full = stat(samples)
    n = len(samples)
    if n < 2:
        return full, math.nan
    subs = np.array([stat(samples[:i] + samples[i + 1:]) for i in range(n)], float)
    ok = np.isfinite(subs)
    if ok.sum() < 2:
        return full, math.nan
    subs = subs[ok]
    m = len(subs)
    return full, float(math.sqrt((m - 1) / m * ((subs - subs.mean()) ** 2).sum()))


def fmt(x, digits=4):
    """A number for a table: nan as 'nan', else DIGITS significant digits."""
    if x is None or (isinstance(x, float) and not np.isfinite(x)):
        return "nan"
    if isinstance(x, (int, np.integer)):
        return str(int(x))
    return f"{float(x):.{digits}g}"


# ---------------------------------------------------------------- output


def write_table(path, header, rows):
    """Write a CSV table (numbers through fmt) and return its path."""
    os.makedirs(os.path.dirname(path) or ".", exist_ok=True)
    with open(path, "w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(header)
        for r in rows:
            w.writerow([fmt(x) if not isinstance(x, str) else x for x in r])
    return path


def figure(path, draw):
    """Draw a figure with matplotlib (Agg) by DRAW(plt) into PATH; a note
    and no figure when matplotlib is missing. Returns whether drawn."""
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print(f"note: no matplotlib, {path} not drawn (its table is written)")
        return False
    plt.figure(figsize=(6.4, 4.4))
    draw(plt)
    plt.tight_layout()
    plt.savefig(path, dpi=110)
    plt.close("all")
    print(f"wrote {path}")
    return True


def run_dirs(sweep_dir):
    """The job directories of a drumca sweep (those holding run.json)."""
    out = []
    for name in sorted(os.listdir(sweep_dir)):
        d = os.path.join(sweep_dir, name)
        if os.path.isfile(os.path.join(d, "run.json")):
            out.append(d)
    return out


def job_runs(sweep_dir, pattern):
    """(match, run) for each completed job directory of sweep_dir whose
    name the compiled regex pattern matches; every other one is named as
    left out."""
    for d in run_dirs(sweep_dir):
        m = pattern.match(os.path.basename(d))
        r = read_run(d) if m else None
        if r is None:
            print(f"{d}: not completed or not a job of run.sh, left out")
            continue
        yield m, r


def out_and_figdir(argv):
    """OUT and FIGDIR from `analyze.py OUT FIGDIR` (FIGDIR created)."""
    if len(argv) != 3:
        sys.exit("usage: analyze.py OUT FIGDIR")
    os.makedirs(argv[2], exist_ok=True)
    return argv[1], argv[2]
