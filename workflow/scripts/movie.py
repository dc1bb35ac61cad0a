#!/usr/bin/env python3
"""The movie of one chosen encounter of a variant (results/<run>/movies/<variant>.*).

Choice (deterministic, cheap): among the events whose input snapshot the workflow stores
(the first event of every segment: event b of snapshot e<b>.h5, over every realization),
the aggregation with the most primary particles P_i + P_j <= --max-particles (ties: the
lower realization, then the earlier event); if none of them aggregated within that bound,
the largest pair of any outcome within it (event 0, two monomers, always qualifies). The
event is drawn again with mc-schedule from the stored snapshot (the random stream of event
n depends only on (seed, n)), checked against the run's history (its time), and the
encounter is run again with `dem-encounter --trajectory` (runs are deterministic; the
outcome is compared with the history's and recorded). tools/render-movie.py renders it,
viewed along the vorticity axis, aggregates coloured by origin, gammadot t on every frame.

Outputs (all written under temporary names and renamed at the end; the manifest last):
  <variant>.xdmf + <variant>.h5   the trajectory (XDMF + HDF5: ParaView, meshio)
  <variant>.mp4 or .gif           the movie (--movie; GIF when the workflow found no ffmpeg)
  <variant>.png                   its first frame
  <variant>.json                  which encounter, how it was chosen, the commands
"""
import argparse
import glob
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile

import h5py

import wfdata as D
from wfutil import WorkflowScriptError, read_json, read_snapshot, write_json

PROG = "movie"
RENDER = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools",
                                       "render-movie.py"))


def run(cmd, what):
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        tail = " | ".join((p.stderr or p.stdout).strip().splitlines()[-5:])
        raise WorkflowScriptError(f"{what} failed with exit code {p.returncode}: {tail} (command: {' '.join(cmd)})")
    return p


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--variant", required=True)
    ap.add_argument("--snapshots", nargs="+", required=True,
                    help="the stored snapshots <variant>/r<k>/snapshots/e<b>.h5 before the last")
    ap.add_argument("--finals", nargs="+", required=True, help="the final snapshot of every realization")
    ap.add_argument("--configs", nargs="+", required=True, help="<variant>/r<k>/config.json")
    ap.add_argument("--max-particles", type=int, required=True)
    ap.add_argument("--stride", type=int, required=True)
    ap.add_argument("--max-frames", type=int, required=True)
    ap.add_argument("--fps", type=float, required=True)
    ap.add_argument("--trajectory", required=True, help="X.xdmf to write (with X.h5)")
    ap.add_argument("--movie", required=True, help=".mp4 or .gif")
    ap.add_argument("--still", required=True, help=".png")
    ap.add_argument("--manifest", required=True, help=".json")
    ap.add_argument("--python", default=sys.executable, help="interpreter of tools/render-movie.py")
    a = ap.parse_args()

    configs = {D.run_of(p)[1]: p for p in a.configs}
    finals = {D.run_of(p)[1]: read_snapshot(p) for p in a.finals}
    out_dir = os.path.dirname(os.path.abspath(a.manifest))
    os.makedirs(out_dir, exist_ok=True)
    for old in glob.glob(os.path.join(glob.escape(out_dir), f".{a.variant}.work.*")):  # a killed job's
        shutil.rmtree(old, ignore_errors=True)
    work = tempfile.mkdtemp(prefix=f".{a.variant}.work.", dir=out_dir)
    try:
        # 1. Every candidate: the first event of every stored snapshot, drawn again.
        cands = []
        for path in sorted(a.snapshots):
            k = D.run_of(path)[1]
            b = D.event_of(path)
            hist = finals[k]["history"]
            if b >= len(hist["event_index"]) - 1:
                continue  # the final snapshot: no stored event follows it
            ev = os.path.join(work, f"ev_r{k}_e{b:07d}.json")
            run(["mc-schedule", "--config", configs[k], "--snapshot", path, "--out", ev], f"mc-schedule on {path}")
            e = read_json(ev)
            t_hist = float(hist["time"][b + 1])  # row 0 = the initial state, row b + 1 = event b
            if int(e["event_index"]) != b or not math.isclose(float(e["time_after"]), t_hist, rel_tol=1e-12):
                raise WorkflowScriptError(
                    f"{path}: event {b} drawn again (index {e['event_index']}, time {e['time_after']!r} s) is not "
                    f"the run's (history of the final snapshot: time {t_hist!r} s)")
            cands.append({"realization": k, "event": b, "snapshot": path, "event_file": ev, "pair": e["pair"],
                          "sizes": e["sizes"], "P": int(sum(e["sizes"])), "outcome": str(hist["outcome"][b + 1])})
        fits = [c for c in cands if c["P"] <= a.max_particles]
        agg = [c for c in fits if c["outcome"] == "aggregation"]
        pool, rule = (agg, "the largest aggregation") if agg else (fits, "the largest pair (no aggregation)")
        if not pool:
            raise WorkflowScriptError(f"no stored event of variant {a.variant} has P_i + P_j <= {a.max_particles}")
        best = min(pool, key=lambda c: (-c["P"], c["realization"], c["event"]))
        k, b = best["realization"], best["event"]
        # 2. The encounter again, with its trajectory (X.xdmf + X.h5 in the work folder).
        stem = os.path.splitext(os.path.basename(a.trajectory))[0]
        traj = os.path.join(work, stem + ".xdmf")
        enc = os.path.join(work, "encounter.h5")
        dem = ["dem-encounter", "--config", configs[k], "--snapshot", best["snapshot"], "--event",
               best["event_file"], "--out", enc, "--trajectory", traj, "--stride", str(a.stride), "--quiet"]
        run(dem, f"dem-encounter (event {b} of {a.variant} r{k})")
        with h5py.File(enc, "r") as f:
            outcome = f.attrs["outcome"]
            outcome = outcome.decode() if isinstance(outcome, bytes) else str(outcome)
        with h5py.File(os.path.join(work, stem + ".h5"), "r") as f:
            frames = int(len(f["time"]))
            gt_end = float(f["gammadot_t"][-1])
        reproduced = outcome == best["outcome"]
        if not reproduced:
            print(f"{PROG}: WARNING event {b} of {a.variant} r{k}: outcome {outcome} again, {best['outcome']} in the run",
                  file=sys.stderr)
        # 3. The movie and its first frame.
        ext = os.path.splitext(a.movie)[1]
        movie, still = os.path.join(work, "movie" + ext), os.path.join(work, "still.png")
        render = [a.python, RENDER, traj, "-o", movie, "--still", still, "--max-frames", str(a.max_frames),
                  "--fps", str(a.fps)]
        run(render, "render-movie")
        if not os.path.exists(movie):
            raise WorkflowScriptError(f"render-movie wrote no {ext} (ffmpeg gone since the workflow started?)")
        # 4. Into place: trajectory pair, movie, still, then the manifest (the rule's last output).
        os.replace(os.path.join(work, stem + ".h5"), os.path.join(out_dir, stem + ".h5"))
        os.replace(traj, a.trajectory)
        os.replace(movie, a.movie)
        os.replace(still, a.still)
        write_json(a.manifest, {
            "format": "shearagg-movie", "format_version": 1, "variant": a.variant,
            "rule": f"{rule} with P_i + P_j <= {a.max_particles} among the first events of the stored snapshots "
                    "(every segment's), ties to the lower realization, then the earlier event",
            "candidates": len(cands), "realization": k, "event": b, "pair": best["pair"], "sizes": best["sizes"],
            "outcome_in_run": best["outcome"], "outcome_again": outcome, "reproduced": reproduced,
            "seed": int(finals[k]["attrs"]["seed"]), "frames": frames, "stride": a.stride,
            "gammadot_t_end": gt_end, "snapshot": os.path.relpath(best["snapshot"], out_dir),
            "trajectory": os.path.basename(a.trajectory), "movie": os.path.basename(a.movie),
            "still": os.path.basename(a.still),
            "commands": ["mc-schedule --config CONFIG --snapshot SNAPSHOT --out EVENT",
                         " ".join(["dem-encounter", "--config", "CONFIG", "--snapshot", "SNAPSHOT", "--event", "EVENT",
                                   "--out", "ENCOUNTER", "--trajectory", os.path.basename(a.trajectory), "--stride",
                                   str(a.stride)]),
                         f"render-movie.py {os.path.basename(a.trajectory)} -o {os.path.basename(a.movie)} "
                         f"--still {os.path.basename(a.still)} --max-frames {a.max_frames} --fps {a.fps:g}"],
        })
    finally:
        shutil.rmtree(work, ignore_errors=True)
    print(f"{PROG}: {a.variant}: event {b} of r{k} ({best['sizes'][0]} + {best['sizes'][1]} particles, "
          f"{best['outcome']}), {frames} trajectory frames -> {a.movie}")
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main())
    except (WorkflowScriptError, KeyError, ValueError, OSError) as e:
        print(f"{PROG}: {e}", file=sys.stderr)
        sys.exit(3)
