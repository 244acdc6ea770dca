"""Tests of a given initial state from Python (docs/init.md, issue 24):
Sim(init=array or path) against `drumca run --init`, and initial_state()
against `drumca init`, byte for byte. Run by ctest as part of the test
`python` (DRUMCA_BIN: the build's drumca; DRUMCA_PY_WORK: scratch).
"""
import inspect
import io
import os
import pickle
import shutil
import subprocess
import tempfile

import numpy as np
import pytest

import drumca

DRUMCA_BIN = os.environ.get("DRUMCA_BIN")
WORK = os.environ.get("DRUMCA_PY_WORK")

DRUM = dict(nx=6, ny=24, nz=30)


@pytest.fixture(scope="module")
def workdir():
    base = WORK or tempfile.mkdtemp(prefix="drumca_py_init_")
    d = os.path.join(base, "init")
    shutil.rmtree(d, ignore_errors=True)
    os.makedirs(d)
    yield d
    if not WORK:
        shutil.rmtree(base, ignore_errors=True)


def cli(*argv):
    if not DRUMCA_BIN:
        pytest.skip("DRUMCA_BIN is not set (run through ctest)")
    r = subprocess.run([DRUMCA_BIN, *argv], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    return r.stdout


def npy_bytes(a):
    b = io.BytesIO()
    np.save(b, a)
    return b.getvalue()


def uneven_state():
    """A valid state whose columns are not all of one height and whose A
    fraction is not one a drawn mixture of its mean height would have."""
    a = drumca.initial_state("bands", h0=8, band_width=3, lambda_=0.5,
                             **DRUM)
    a[0, 0, 5:] = 0
    a[1, 3, 2:] = 0
    a[2, 7, :] = 0
    a[3, 9, 8:12] = 1
    return a


# (kind, options as keywords, the same as `drumca init` flags)
STATES = [
    ("sine", dict(h0=8, m=3, amplitude=0.3, seed=5),
     ["--h0", "8", "--m", "3", "--amplitude", "0.3", "--seed", "5"]),
    ("core", dict(fill=0.3, m=2, amplitude=0.2, lambda_=0.6, seed=9),
     ["--fill", "0.3", "--m", "2", "--amplitude", "0.2", "--lambda", "0.6",
      "--seed", "9"]),
    ("bands", dict(h0=7, band_width=4, lambda_=0.25),
     ["--h0", "7", "--band-width", "4", "--lambda", "0.25"]),
]


@pytest.mark.parametrize("kind,kwargs,flags", STATES, ids=[s[0] for s in STATES])
def test_initial_state_is_drumca_init(workdir, kind, kwargs, flags):
    out = os.path.join(workdir, f"state_{kind}.npy")
    cli("init", "--kind", kind, "--nx", "6", "--ny", "24", "--nz", "30",
        *flags, "--out", out, "--force")
    a = drumca.initial_state(kind, **DRUM, **kwargs)
    assert a.dtype == np.uint8 and a.shape == (6, 24, 30)
    assert a.flags.c_contiguous and a.flags.writeable
    with open(out, "rb") as f:
        assert npy_bytes(a) == f.read()
    assert np.array_equal(drumca.initial_state(kind, **DRUM, **kwargs), a)


def test_initial_state_defaults_and_signature():
    sig = inspect.signature(drumca.initial_state)
    assert list(sig.parameters)[0] == "kind"
    for k in ("nx", "ny", "nz", "h0", "fill", "lambda_", "seed", "m",
              "amplitude", "band_width", "config", "preset"):
        assert k in sig.parameters
    assert sig.parameters["band_width"].default == 10
    a = drumca.initial_state(kind="sine")
    assert a.shape == (10, 200, 40)
    assert np.array_equal(a, drumca.initial_state("sine", m=None, seed=1))


@pytest.mark.parametrize("kwargs,exc,words", [
    (dict(kind="stripes"), ValueError, "kind: 'stripes' is not one of"),
    (dict(kind="sine", m=-1), ValueError, "m = -1"),
    (dict(kind="sine", amplitude=0.6), ValueError, "amplitude = 0.6"),
    (dict(kind="bands", band_width=0), ValueError, "band_width = 0"),
    (dict(kind="sine", h0=3, fill=0.4), ValueError, "h0 or fill"),
    (dict(kind="sine", nx=7), ValueError, "nx = 7"),
    (dict(kind="sine", faa=0.3), TypeError, "'faa'"),
    (dict(kind="sine", m=1.5), ValueError, "m = 1.5"),
    (dict(kind="sine", amplitude="x"), TypeError, "amplitude"),
    (dict(kind=1), TypeError, "kind"),
])
def test_initial_state_refusals(kwargs, exc, words):
    with pytest.raises(exc) as e:
        drumca.initial_state(**kwargs)
    assert words in str(e.value)
    assert "\n" not in str(e.value) and "--" not in str(e.value)


def test_sim_init_is_the_state_at_t0():
    assert "init" in inspect.signature(drumca.Sim).parameters
    a = uneven_state()
    sim = drumca.Sim(init=a, seed=3)
    assert sim.t == 0 and (sim.nx, sim.ny, sim.nz) == a.shape
    assert sim.sigma.tobytes() == a.tobytes()
    assert np.array_equal(sim.heights, (a != 0).sum(axis=2))
    counts = np.bincount(a.ravel(), minlength=3)
    p = sim.params
    assert p["fill"] is None
    assert p["h0"] == round((counts[1] + counts[2]) / (6 * 24))
    assert p["lambda_"] == counts[1] / (counts[1] + counts[2])
    a[:] = 0  # the Sim holds a copy
    assert sim.sigma.tobytes() != a.tobytes()
    # Any C-contiguous uint8 array will do, sizes given or not.
    b = drumca.initial_state("core", h0=9, amplitude=0.2, m=1, **DRUM)
    for given in (np.ascontiguousarray(b[::-1]), b.view(np.ndarray), b):
        s = drumca.Sim(init=given, **DRUM)
        assert s.sigma.tobytes() == given.tobytes()


def test_sim_init_follows_drumca_run_init(workdir):
    a = uneven_state()
    path = os.path.join(workdir, "uneven.npy")
    np.save(path, a)
    out = os.path.join(workdir, "run_uneven")
    cli("run", "--init", path, "--nx", "6", "--ny", "24", "--nz", "30",
        "--seed", "4", "--steps", "12", "--snapshot-at", "0,12",
        "--sample-every", "12", "--out", out, "--force", "--quiet")
    with open(os.path.join(out, "sigma_0.npy"), "rb") as f:
        assert f.read() == npy_bytes(a)
    want = np.load(os.path.join(out, "sigma_12.npy"))
    for init in (a, path, os.fsencode(path)):
        sim = drumca.Sim(init=init, seed=4)
        sim.step(12)
        assert sim.sigma.tobytes() == want.tobytes()


def one_line(exc, words, **kwargs):
    with pytest.raises(exc) as e:
        drumca.Sim(**kwargs)
    msg = str(e.value)
    assert words in msg, msg
    assert "\n" not in msg and "--" not in msg, msg


def test_sim_init_refuses_bad_arrays():
    a = uneven_state()
    one_line(TypeError, "dtype int64, not uint8", init=a.astype(np.int64))
    one_line(TypeError, "dtype bool", init=a.astype(bool))
    one_line(TypeError, "not list", init=a.tolist())
    one_line(ValueError, "2 dimensions", init=a[0])
    one_line(ValueError, "not C-contiguous", init=np.asfortranarray(a))
    one_line(ValueError, "not C-contiguous", init=a[:, ::2])
    bad = a.copy()
    bad[1, 2, 0] = 3
    one_line(ValueError, "init: cell (x=1, y=2, z=0) holds 3", init=bad)
    hole = a.copy()
    hole[4, 5, 2] = 0
    one_line(ValueError, "init: column (x=4, y=5) has an empty cell at z=2",
             init=hole)
    one_line(ValueError, "nx = 7 is odd",
             init=np.ones((7, 4, 6), dtype=np.uint8))


def test_sim_init_refuses_what_the_state_fixes(workdir):
    a = uneven_state()
    path = os.path.join(workdir, "refused.npy")
    np.save(path, a)
    for init in (a, path):
        for kw in (dict(h0=8), dict(fill=0.3), dict(lambda_=0.4)):
            name = next(iter(kw))
            one_line(ValueError, f"{name} does not go with init", init=init,
                     **kw)
    ini = os.path.join(workdir, "h0.ini")
    with open(ini, "w") as f:
        f.write("h0 = 8\n")
    one_line(ValueError, "h0 does not go with init", init=a, config=ini)
    one_line(ValueError, "but nx = 8: the sizes come from the array",
             init=a, nx=8)
    one_line(ValueError, "but nz = 31", init=a, nz=31)
    one_line(ValueError, "shape (6, 24, 30), the drum's is (nx, ny, nz) = "
             "(6, 25, 30)", init=path, ny=25)
    np.save(os.path.join(workdir, "float.npy"), a.astype(np.float32))
    one_line(ValueError, "dtype float32, not uint8",
             init=os.path.join(workdir, "float.npy"))
    one_line(ValueError, "no_such.npy", init=os.path.join(workdir,
                                                          "no_such.npy"))


def test_sim_init_pickles_and_saves(workdir):
    sim = drumca.Sim(init=uneven_state(), seed=2)
    sim.step(3)
    twin = pickle.loads(pickle.dumps(sim))
    path = os.path.join(workdir, "uneven.bin")
    sim.save(path)
    loaded = drumca.Sim.load(path)
    for s in (sim, twin, loaded):
        s.step(5)
    assert twin.sigma.tobytes() == sim.sigma.tobytes()
    assert loaded.sigma.tobytes() == sim.sigma.tobytes()


def test_from_run_of_an_init_run_saves(workdir):
    # A Sim of an --init run's checkpoint keeps the state's record, which
    # its own checkpoint needs: the reader checks the lattice against the
    # state's grains, not those of h0 columns.
    path = os.path.join(workdir, "from_run.npy")
    np.save(path, uneven_state())
    out = os.path.join(workdir, "run_from_run")
    cli("run", "--init", path, "--nx", "6", "--ny", "24", "--nz", "30",
        "--steps", "6", "--sample-every", "6", "--checkpoint-every", "6",
        "--out", out, "--force", "--quiet")
    sim = drumca.Sim.from_run(out)
    twin = pickle.loads(pickle.dumps(sim))
    sim.step(4)
    twin.step(4)
    assert twin.sigma.tobytes() == sim.sigma.tobytes()
