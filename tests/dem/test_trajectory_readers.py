#!/usr/bin/python3
"""Trajectories of a real encounter read back by the readers users have (ctest
dem_trajectory_readers; docs/formats.md "Trajectory").

One Stokesian encounter of two population-B monomers (they bond) is run twice by
dem-encounter, once with an XDMF + HDF5 trajectory and once with extended XYZ. Checked:
  * meshio's XDMF time-series reader: one step per frame, the times of /time, every
    point-data array (radius, particle_id, origin, aggregate, bonds, position) equal to
    the HDF5 datasets, the points of the first frame;
  * ASE's extended-XYZ reader: species X (a dummy atom, not an element), the same number
    of frames, positions equal to the XDMF ones in micrometres;
  * the last frame is the final state of the encounter result (same doubles), and the
    bond count turns from 0 to 1 when the monomers touch.
Run: test_trajectory_readers.py --bin BUILD/tools
"""
import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile

import h5py
import numpy as np


def run(bin_dir, tool, args, cwd):
    p = subprocess.run([os.path.join(bin_dir, tool)] + args, cwd=cwd, capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"{tool} {' '.join(args)}: exit {p.returncode}: {p.stderr.strip()}")


def check(cond, msg):
    if not cond:
        sys.exit("FAIL: " + msg)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--bin", required=True)
    a = ap.parse_args()
    try:
        import meshio
        import ase.io
    except ImportError as e:  # a missing package is a failure, not a skip
        sys.exit(f"FAIL: {e} (tools/setup-debian.sh installs python3-meshio and python3-ase)")

    d = tempfile.mkdtemp(prefix="shearagg-traj-readers-")
    try:
        with open(os.path.join(d, "run.json"), "w") as f:
            json.dump({"config_version": 1, "population": "B", "seed": 4, "system": {"n0": 6},
                       "dem": {"n_rot": 0.5}}, f)
        run(a.bin, "population-update", ["--init", "--config", "run.json", "--out", "s0.h5"], d)
        run(a.bin, "mc-schedule", ["--config", "run.json", "--snapshot", "s0.h5", "--out", "e0.json"], d)
        common = ["--quiet", "--config", "run.json", "--snapshot", "s0.h5", "--event", "e0.json", "--stride", "200"]
        run(a.bin, "dem-encounter", common + ["--out", "r0.h5", "--trajectory", "t.xdmf"], d)
        run(a.bin, "dem-encounter", common + ["--out", "r1.h5", "--trajectory", "t.xyz"], d)

        h = h5py.File(os.path.join(d, "t.h5"), "r")
        check(h.attrs["format"] == "shearagg-trajectory", "format attribute")
        n = h["particle_id"].shape[0]
        times = h["time"][()]
        nf = times.shape[0]
        check(n == 2 and nf >= 3, f"{n} particles, {nf} frames")
        check(np.all(np.diff(times) > 0), "frame times strictly increasing (no repeated frame)")
        frames = sorted(h["frames"].keys())
        check(len(frames) == nf, "one /frames group per time")

        # meshio: the XDMF time series.
        with meshio.xdmf.TimeSeriesReader(os.path.join(d, "t.xdmf")) as r:
            points, cells = r.read_points_cells()
            check(r.num_steps == nf, f"meshio: {r.num_steps} steps, HDF5 {nf} frames")
            check(cells[0].type == "vertex" and len(cells[0].data) == n, "meshio: one vertex per particle")
            check(np.array_equal(points, h["frames"][frames[0]]["position"][()]), "meshio: points of frame 0")
            for k in range(nf):
                t, pd, _ = r.read_data(k)
                g = h["frames"][frames[k]]
                check(t == float(f"{times[k]:.9e}"), f"meshio: time of step {k}")
                check(set(pd) == {"radius", "particle_id", "origin", "aggregate", "bonds", "position"},
                      f"meshio: point data {sorted(pd)}")
                check(np.array_equal(pd["position"], g["position"][()]), f"meshio: position of step {k}")
                check(np.array_equal(pd["bonds"], g["bonds"][()]), f"meshio: bonds of step {k}")
                for name in ("radius", "particle_id", "origin", "aggregate"):
                    check(np.array_equal(pd[name], h[name][()]), f"meshio: {name} of step {k}")
        check(np.all(h["radius"][()] == h.attrs["radius"]), "radius = a")
        check(list(h["origin"][()]) == [0, 1], "origin 0 for i, 1 for j")
        ev = json.load(open(os.path.join(d, "e0.json")))
        check(list(h["aggregate"][()]) == ev["pair"], "aggregate ids are the event's pair")
        bonds = [int(h["frames"][f]["bonds"][0]) for f in frames]
        check(bonds[0] == 0 and bonds[-1] == 1, f"bond count of particle 0 over the frames: {bonds}")

        # The last frame is the encounter's final state (the result lists the same particles,
        # possibly in another order: compare the sorted rows, exactly).
        res = h5py.File(os.path.join(d, "r0.h5"), "r")
        final = np.sort(res["aggregates/position"][()], axis=0)
        last = np.sort(h["frames"][frames[-1]]["position"][()], axis=0)
        check(np.array_equal(final, last), "last frame = final state of the result")

        # ASE: extended XYZ, micrometres, species X.
        xyz = ase.io.read(os.path.join(d, "t.xyz"), index=":", format="extxyz")
        check(len(xyz) == nf, f"ASE: {len(xyz)} frames, XDMF {nf}")
        for k, atoms in enumerate(xyz):
            check(set(atoms.get_chemical_symbols()) == {"X"}, "ASE: species X")
            check(atoms.info["length_unit"] == "um" and atoms.info["time_unit"] == "s", "ASE: units in the header")
            um = h["frames"][frames[k]]["position"][()] * 1e6
            # 10 significant digits in the file: relative 5e-10 of the largest coordinate.
            tol = 5e-10 * np.abs(um).max()
            check(np.abs(atoms.get_positions() - um).max() <= tol, f"ASE: positions of frame {k}")
            check(abs(atoms.info["Time"] - times[k]) <= 5e-10 * abs(times[k]), f"ASE: Time of frame {k}")
        print(f"OK: {n} particles, {nf} frames read by meshio {meshio.__version__} and ASE")
    finally:
        shutil.rmtree(d)


if __name__ == "__main__":
    main()
