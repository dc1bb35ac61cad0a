#!/usr/bin/python3
"""tools/render-movie.py on a real (tiny) encounter trajectory (ctest dem_render_movie).

A Stokesian encounter of two population-B monomers (they bond) gives an XDMF and an
extended-XYZ trajectory; rendered to MP4 (ffmpeg), animated GIF and animated PNG, with a
first-frame still. Checked: each file is of its format (magic bytes), the MP4 and the GIF
have one frame per trajectory frame (ffprobe, Pillow), the still shows both aggregates'
colours, the motion shows (first and last frame differ), the XYZ and the XDMF trajectory
give the same first frame (same picture from two readers), bad input gives one line and
exit 3 with no output, and without ffmpeg an .mp4 request falls back to a GIF.
Run: test_render_movie.py --bin BUILD/tools --source SRC
"""
import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile

import numpy as np
from PIL import Image


def check(cond, msg):
    if not cond:
        sys.exit("FAIL: " + msg)


def run(cmd, cwd, env=None, expect=0):
    p = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, env=env)
    check(p.returncode == expect, f"{' '.join(cmd)}: exit {p.returncode} (expected {expect}): {p.stderr.strip()}")
    return p


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--bin", required=True)
    ap.add_argument("--source", required=True)
    a = ap.parse_args()
    movie = [sys.executable, os.path.join(a.source, "tools", "render-movie.py")]
    check(shutil.which("ffmpeg") and shutil.which("ffprobe"), "ffmpeg/ffprobe missing (tools/setup-debian.sh installs ffmpeg)")
    d = tempfile.mkdtemp(prefix="shearagg-movie-")
    try:
        with open(os.path.join(d, "run.json"), "w") as f:
            json.dump({"config_version": 1, "population": "B", "seed": 4, "system": {"n0": 6},
                       "dem": {"n_rot": 0.5}}, f)
        b = lambda t: os.path.join(a.bin, t)  # noqa: E731
        run([b("population-update"), "--init", "--config", "run.json", "--out", "s0.h5"], d)
        run([b("mc-schedule"), "--config", "run.json", "--snapshot", "s0.h5", "--out", "e0.json"], d)
        for traj, out in (("t.xdmf", "r0.h5"), ("t.xyz", "r1.h5")):
            run([b("dem-encounter"), "--quiet", "--config", "run.json", "--snapshot", "s0.h5", "--event", "e0.json",
                 "--out", out, "--trajectory", traj, "--stride", "400"], d)
        import h5py
        nf = h5py.File(os.path.join(d, "t.h5"), "r")["time"].shape[0]
        check(nf >= 3, f"only {nf} frames")

        run(movie + ["t.xdmf", "-o", "m.mp4", "--still", "first.png", "--dpi", "60"], d)
        with open(os.path.join(d, "m.mp4"), "rb") as f:
            check(f.read(12)[4:8] == b"ftyp", "m.mp4 is not an MP4 file")
        p = run(["ffprobe", "-v", "error", "-count_frames", "-select_streams", "v:0", "-show_entries",
                 "stream=nb_read_frames,codec_name", "-of", "json", "m.mp4"], d)
        st = json.loads(p.stdout)["streams"][0]
        check(st["codec_name"] == "h264" and int(st["nb_read_frames"]) == nf,
              f"m.mp4: {st} (expected h264 with {nf} frames)")

        still = np.asarray(Image.open(os.path.join(d, "first.png")).convert("RGB")).astype(int)
        def has(rgb):  # pixels near a colour (the depth shading darkens by at most 45 %)
            c = np.array(rgb)
            return any(np.all(np.abs(still - f * c - (1 - f) * 0.15 * 255) < 30, axis=2).sum() > 20
                       for f in np.linspace(0.55, 1.0, 10))
        check(has((0x1f, 0x77, 0xb4)) and has((0xff, 0x7f, 0x0e)), "the still does not show both aggregates' colours")

        run(movie + ["t.xdmf", "-o", "m.gif", "--dpi", "60"], d)
        g = Image.open(os.path.join(d, "m.gif"))
        check(g.format == "GIF" and g.n_frames == nf, f"m.gif: {g.format}, {getattr(g, 'n_frames', 1)} frames, want {nf}")
        g.seek(0)
        first = np.asarray(g.convert("RGB")).astype(int)
        g.seek(g.n_frames - 1)
        last = np.asarray(g.convert("RGB")).astype(int)
        check(np.abs(first - last).sum() > 0, "first and last GIF frames are identical: no motion shown")

        run(movie + ["t.xyz", "-o", "m.png", "--dpi", "60", "--still", "first-xyz.png"], d)
        pg = Image.open(os.path.join(d, "m.png"))
        check(pg.format == "PNG" and getattr(pg, "n_frames", 1) == nf, f"m.png: {getattr(pg, 'n_frames', 1)} frames")
        # Both trajectories hold the same state (the XYZ in micrometres with ten digits): the
        # first frames render to nearly the same picture; a few anti-aliased edge pixels may differ.
        xa = np.asarray(Image.open(os.path.join(d, "first-xyz.png")).convert("RGB")).astype(int)
        check(xa.shape == still.shape and (np.abs(xa - still).max(axis=2) > 8).mean() < 1e-3,
              "XYZ and XDMF first frames differ")

        # Bad input: one line, exit 3, nothing written.
        open(os.path.join(d, "bad.xyz"), "w").write("2\nno header\n")
        p = run(movie + ["bad.xyz", "-o", "bad.mp4"], d, expect=3)
        check(p.stderr.count("\n") == 1 and p.stderr.startswith("render-movie: bad.xyz: "), f"message: {p.stderr!r}")
        check(not os.path.exists(os.path.join(d, "bad.mp4")), "output written for bad input")
        run(movie + ["t.xdmf", "-o", "m.avi"], d, expect=2)
        run(movie + ["t.xdmf", "-o", "nowhere/m.gif"], d, expect=7)

        # Without ffmpeg on PATH: the GIF fallback.
        env = dict(os.environ, PATH="/nonexistent")
        p = run(movie + ["t.xdmf", "-o", "fb.mp4", "--dpi", "40"], d, env=env)
        check(os.path.exists(os.path.join(d, "fb.gif")) and not os.path.exists(os.path.join(d, "fb.mp4")),
              "no GIF fallback without ffmpeg")
        check("ffmpeg not found" in p.stderr, f"fallback not reported: {p.stderr!r}")
        left = [f for f in os.listdir(d) if ".tmp." in f]
        check(not left, f"temporary files left: {left}")
        print(f"OK: {nf} frames rendered to MP4, GIF and PNG, stills, fallback")
    finally:
        shutil.rmtree(d)


if __name__ == "__main__":
    main()
