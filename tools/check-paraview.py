#!/usr/bin/pvpython
"""Checks that ParaView's own XDMF readers open a dem-encounter trajectory as it is
(docs/formats.md "Trajectory", "Checked with ParaView"). Run with ParaView's Python:

    pvpython tools/check-paraview.py traj.xdmf

(pvpython from Debian's python3-paraview: `tools/setup-debian.sh paraview`). For each
reader (XDMFReader = "Xdmf Reader", Xdmf3ReaderS, Xdmf3ReaderT) it reads every time step
and compares the time values, the point count, the point coordinates and the point data
(radius, particle_id, origin, aggregate, bonds) with the HDF5 file read by h5py. Prints
one line per reader; exit 0 if every reader agrees exactly, 1 otherwise.
"""
import os
import sys

import h5py
import numpy as np
from paraview import servermanager
from paraview import simple
from vtkmodules.util.numpy_support import vtk_to_numpy


def leaf(data):
    """The unstructured grid of one time step (a reader may wrap it in a multiblock)."""
    if data.IsA("vtkMultiBlockDataSet"):
        it = data.NewIterator()
        it.InitTraversal()
        return it.GetCurrentDataObject()
    return data


def check_reader(name, make, xdmf, h5):
    times = h5["time"][()]
    frames = sorted(h5["frames"].keys())
    r = make(xdmf)
    r.UpdatePipelineInformation()
    tv = np.array(r.TimestepValues, dtype=float).ravel()
    if tv.size != times.size:
        return f"{tv.size} time steps, the file has {times.size}"
    # The XDMF file carries the times with 10 significant digits.
    if np.abs(tv - times).max() > 5e-10 * np.abs(times).max():
        return "time values differ"
    static = {k: h5[k][()] for k in ("radius", "particle_id", "origin", "aggregate")}
    for k, t in enumerate(tv):
        r.UpdatePipeline(t)
        g = leaf(servermanager.Fetch(r))
        pos = h5["frames"][frames[k]]["position"][()]
        if g.GetNumberOfPoints() != pos.shape[0]:
            return f"step {k}: {g.GetNumberOfPoints()} points, the file has {pos.shape[0]}"
        if not np.array_equal(vtk_to_numpy(g.GetPoints().GetData()), pos):
            return f"step {k}: point coordinates differ"
        pd = g.GetPointData()
        want = dict(static, bonds=h5["frames"][frames[k]]["bonds"][()])
        for a, v in want.items():
            arr = pd.GetArray(a)
            if arr is None:
                return f"step {k}: no point data '{a}'"
            if not np.array_equal(vtk_to_numpy(arr).ravel(), v.ravel()):
                return f"step {k}: point data '{a}' differs"
    simple.Delete(r)
    return None


def main():
    if len(sys.argv) != 2 or not sys.argv[1].endswith((".xdmf", ".xmf")):
        sys.exit("usage: pvpython tools/check-paraview.py TRAJ.xdmf")
    xdmf = os.path.abspath(sys.argv[1])
    h5 = h5py.File(os.path.splitext(xdmf)[0] + ".h5", "r")
    print(f"ParaView {servermanager.vtkSMProxyManager.GetParaViewSourceVersion()}: {xdmf} "
          f"({h5['particle_id'].shape[0]} particles, {h5['time'].shape[0]} frames)")
    readers = [("XDMFReader", lambda f: simple.XDMFReader(FileNames=[f])),
               ("Xdmf3ReaderS", lambda f: simple.Xdmf3ReaderS(FileName=[f])),
               ("Xdmf3ReaderT", lambda f: simple.Xdmf3ReaderT(FileName=[f]))]
    bad = 0
    for name, make in readers:
        try:
            err = check_reader(name, make, xdmf, h5)
        except Exception as e:  # a reader that cannot open the file at all
            err = f"{type(e).__name__}: {e}"
        print(f"  {name}: {'OK (every step: times, points, point data identical)' if err is None else 'FAIL: ' + err}")
        bad += err is not None
    sys.exit(1 if bad else 0)


if __name__ == "__main__":
    main()
