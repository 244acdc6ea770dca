#!/usr/bin/python3
"""check_writers.py: reads the library's .npy and .vti files with the real
readers (numpy.load, VTK's vtkXMLImageDataReader) and checks every value.

usage: check_writers.py WRITE_FIXTURES_BINARY WORKDIR

WORKDIR is emptied and refilled by running the binary into it. Exits 77
(ctest's skip code) when numpy or VTK cannot be imported, 1 on any failed
check, 0 when all pass.
"""
import os
import shutil
import subprocess
import sys

try:
    import numpy as np
except Exception as e:  # noqa: BLE001 - any import failure means skip
    print("SKIP: numpy unavailable: %s" % e)
    sys.exit(77)
try:
    from vtkmodules.vtkIOXML import (vtkXMLImageDataReader,
                                     vtkXMLPImageDataReader)
    from vtkmodules.util.numpy_support import vtk_to_numpy
    from vtkmodules.vtkFiltersCore import vtkThreshold
except Exception as e:  # noqa: BLE001
    print("SKIP: vtk unavailable: %s" % e)
    sys.exit(77)

failures = 0


def check(name, ok, detail=""):
    global failures
    print("%s: %s%s" % ("PASS" if ok else "FAIL", name,
                        "" if ok or not detail else " (%s)" % detail))
    if not ok:
        failures += 1


def header_len(path):
    with open(path, "rb") as f:
        head = f.read(10)
    return 10 + int.from_bytes(head[8:10], "little")


def same_bytes_as_numpy(path, arr):
    """np.save of the same array: identical bytes where numpy reserves the
    header growth room (numpy >= 1.23), as the writer does."""
    import io
    from numpy.lib import format as npformat
    if not hasattr(npformat, "GROWTH_AXIS_MAX_DIGITS"):
        return None
    buf = io.BytesIO()
    np.save(buf, arr)
    with open(path, "rb") as f:
        return f.read() == buf.getvalue()


def check_npy(work, name, dtype, shape, expected):
    path = os.path.join(work, name)
    try:
        a = np.load(path)
    except Exception as e:  # noqa: BLE001
        check("%s loads" % name, False, str(e))
        return None
    check("%s dtype %s" % (name, np.dtype(dtype)), a.dtype == np.dtype(dtype),
          str(a.dtype))
    check("%s shape %s" % (name, shape), a.shape == shape, str(a.shape))
    check("%s header a multiple of 64 bytes" % name,
          header_len(path) % 64 == 0, str(header_len(path)))
    if expected is not None:
        check("%s values" % name,
              a.shape == expected.shape and np.array_equal(a, expected))
        same = same_bytes_as_numpy(path, expected.astype(dtype))
        if same is not None:
            check("%s bytes identical to np.save" % name, same)
    return a


def read_vti(path, reader=vtkXMLImageDataReader):
    r = reader()
    r.SetFileName(path)
    r.Update()
    img = r.GetOutput()
    arr = img.GetCellData().GetArray("sigma")
    return img, arr


def field_data(img):
    """FieldData as {name: value}: numbers for numeric arrays, str for
    string arrays (each of one tuple)."""
    fd = img.GetFieldData()
    out = {}
    for i in range(fd.GetNumberOfArrays()):
        a = fd.GetAbstractArray(i)
        if a.GetNumberOfTuples() != 1:
            out[a.GetName()] = None
        elif a.IsA("vtkStringArray"):
            out[a.GetName()] = a.GetValue(0)
        else:
            out[a.GetName()] = vtk_to_numpy(a)[0]
    return out


def check_vti(work, name, lattice, fields=None, reader=vtkXMLImageDataReader):
    """The snapshot's cell array equals lattice, one cube per cell (point
    dimensions and bounds one more than the lattice), and its FieldData is
    fields exactly (no FieldData when fields is None)."""
    path = os.path.join(work, name)
    img, arr = read_vti(path, reader)
    dims = tuple(img.GetDimensions())
    cells = tuple(n + 1 for n in lattice.shape)
    check("%s point dimensions %s" % (name, cells), dims == cells, str(dims))
    nx, ny, nz = lattice.shape
    check("%s bounds 0..nx, 0..ny, 0..nz" % name,
          tuple(img.GetBounds()) == (0, nx, 0, ny, 0, nz),
          str(img.GetBounds()))
    check("%s has no point arrays" % name,
          img.GetPointData().GetNumberOfArrays() == 0)
    check("%s has a sigma cell array" % name, arr is not None)
    if arr is None or dims != cells:
        return
    check("%s origin 0, spacing 1" % name,
          tuple(img.GetOrigin()) == (0, 0, 0)
          and tuple(img.GetSpacing()) == (1, 1, 1))
    check("%s sigma is uint8, one component, nx*ny*nz values" % name,
          arr.GetDataTypeAsString() == "unsigned char"
          and arr.GetNumberOfComponents() == 1
          and arr.GetNumberOfTuples() == nx * ny * nz
          and img.GetNumberOfCells() == nx * ny * nz)
    # VTK order is x fastest: as a C array that is (nz, ny, nx).
    sigma = vtk_to_numpy(arr).reshape(nz, ny, nx).transpose(2, 1, 0)
    check("%s sigma equals the .npy exactly" % name,
          sigma.dtype == np.uint8 and np.array_equal(sigma, lattice))
    # Cell (x, y, z) is the cube [x, x+1] x ...: the cell found at its
    # centre holds sigma there.
    cx, cy, cz = nx - 1, ny // 2, nz // 2
    cid = img.FindPoint(0, 0, 0)  # the point id 0 exists: a sanity check
    ijk = [0, 0, 0]
    pc = [0.0, 0.0, 0.0]
    inside = img.ComputeStructuredCoordinates((cx + 0.5, cy + 0.5, cz + 0.5),
                                              ijk, pc)
    cid = img.ComputeCellId(ijk) if inside else -1
    check("%s the cell at (%d, %d, %d) + 0.5 holds sigma there" % (
        name, cx, cy, cz),
        cid >= 0 and arr.GetValue(cid) == lattice[cx, cy, cz])
    # ParaView's Threshold on the cell array keeps exactly the cells with
    # 1 <= sigma <= 2.
    th = vtkThreshold()
    th.SetInputData(img)
    th.SetInputArrayToProcess(0, 0, 0, 1, "sigma")  # 1: cell data
    th.SetLowerThreshold(1)
    th.SetUpperThreshold(2)
    th.SetThresholdFunction(vtkThreshold.THRESHOLD_BETWEEN)
    th.Update()
    want = int(((lattice >= 1) & (lattice <= 2)).sum())
    check("%s Threshold 1..2 keeps the %d particle cells" % (name, want),
          th.GetOutput().GetNumberOfCells() == want,
          str(th.GetOutput().GetNumberOfCells()))
    got = field_data(img)
    if fields is None:
        check("%s has no FieldData" % name, got == {}, str(got))
        return
    check("%s FieldData names" % name, set(got) == set(fields),
          str(sorted(set(got) ^ set(fields))))
    for key, want in fields.items():
        v = got.get(key)
        same = v == want and type(v) is not str if not isinstance(want, str) \
            else v == want
        check("%s FieldData %s = %r" % (name, key, want), same, repr(v))
    if "seed" in got:
        fd = img.GetFieldData().GetArray("seed")
        check("%s FieldData seed is UInt64" % name,
              fd.GetDataTypeAsString() == "unsigned long long"
              or fd.GetDataType() == 9 or "uint64" in str(vtk_to_numpy(fd).dtype),
              fd.GetDataTypeAsString())


def main():
    if len(sys.argv) != 3:
        print("usage: check_writers.py WRITE_FIXTURES_BINARY WORKDIR")
        return 2
    binary, work = sys.argv[1], sys.argv[2]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    run = subprocess.run([binary, work], stdout=subprocess.PIPE,
                         stderr=subprocess.STDOUT, universal_newlines=True)
    check("write_fixtures exits 0", run.returncode == 0,
          "rc %d: %s" % (run.returncode, run.stdout.strip()))
    if run.returncode != 0:
        return 1

    check_npy(work, "u8.npy", np.uint8, (2, 3, 4),
              (np.arange(24) % 3).astype(np.uint8).reshape(2, 3, 4))
    check_npy(work, "f32.npy", np.float32, (5,),
              (np.arange(5) * 0.5).astype(np.float32))
    r, c = np.meshgrid(np.arange(3), np.arange(4), indexing="ij")
    check_npy(work, "stream.npy", np.float32, (3, 4),
              (r * 10 + c).astype(np.float32))
    check_npy(work, "stream0.npy", np.float32, (0, 7),
              np.zeros((0, 7), np.float32))

    # The packed lattice, recomputed from its definition.
    x, y, z = np.meshgrid(np.arange(4), np.arange(3), np.arange(5),
                          indexing="ij")
    h = np.minimum((x + y) % 6, 5)
    want = np.where(z < h, ((x + 2 * y + z) % 2) + 1, 0).astype(np.uint8)
    lat = check_npy(work, "lattice.npy", np.uint8, (4, 3, 5), want)
    # write_fixtures.c's parameters: drumca's defaults but these.
    fields = {"step": 123, "drumca-version": None, "nx": 4, "ny": 3,
              "nz": 5, "h0": 2, "fill": 0.4, "faa": 0.1, "fab": 0.6,
              "fbb": 0.3, "r": 10, "lambda": 0.35,
              "seed": 18446744073709551615, "end-wall": "periodic",
              "x-wall": "B", "floor": "B", "slide-unit": "sweep",
              "relax-cap": 1000, "friction-side": "downhill",
              "self-term": "off", "sectors": 2}
    if lat is not None:
        img, _ = read_vti(os.path.join(work, "lattice.vti"))
        fields["drumca-version"] = field_data(img).get("drumca-version")
        check("lattice.vti FieldData drumca-version a version",
              isinstance(fields["drumca-version"], str)
              and fields["drumca-version"].count(".") == 2,
              repr(fields["drumca-version"]))
        check_vti(work, "lattice.vti", lat, fields)

    # Snapshots spanning several compressed blocks.
    for name, shape in (("lattice_big", (41, 37, 45)),
                        ("lattice_exact", (64, 32, 32))):
        x, y, z = np.meshgrid(*(np.arange(n) for n in shape), indexing="ij")
        want = ((x * 7 + y * 31 + z * 101) & 0xff).astype(np.uint8)
        lat = check_npy(work, name + ".npy", np.uint8, shape, want)
        if lat is not None:
            check_vti(work, name + ".vti", lat)
        if lat is not None and name == "lattice_big":
            # Three pieces as MPI ranks write them, read as one image.
            check_vti(work, name + "_pieces.pvti", lat,
                      {"step": 7, "drumca-version": fields["drumca-version"]},
                      vtkXMLPImageDataReader)

    print("%d check(s) failed" % failures if failures else "all checks passed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
