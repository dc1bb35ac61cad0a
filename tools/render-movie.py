#!/usr/bin/python3
"""render-movie: an encounter trajectory of dem-encounter as a movie.

    /usr/bin/python3 tools/render-movie.py TRAJ -o movie.mp4 [--still first.png]
        [--fps 20] [--max-frames 400] [--size 6] [--dpi 120]

TRAJ is a trajectory of `dem-encounter --trajectory` (X.xdmf or X.h5: the XDMF + HDF5
pair; X.xyz: extended XYZ; docs/formats.md "Trajectory"). The view is along the
vorticity axis: the shear flow is u = gammadot y e_z (docs/hydro.md), so the flow
direction z points right, the gradient y up, and the vorticity axis x into the picture
(right-handed: the viewer looks along +x). The camera follows the centre of the
particles in z and y (the pair drifts with the flow), with the window of the first frame
(both aggregates at their initial separation, so the approach, the encounter and the
departure show; what has left the window at the end has moved apart). Every particle is a
disc of its radius, nearer ones (smaller x) drawn over farther ones and lighter;
aggregate i blue, j orange; gammadot t on each frame. The output format follows the extension of -o:
.mp4 (H.264 through ffmpeg), .gif (animated GIF) or .png (animated PNG); when ffmpeg is
not installed an .mp4 request falls back to an animated GIF next to it (X.gif), with a
message. --still writes the first frame as a PNG. Files are written to a temporary name
in the target folder and renamed when complete.
Exit codes (as the tools, docs/tools.md): 2 usage, 3 bad trajectory file, 7 cannot write.
"""
import argparse
import os
import re
import shutil
import subprocess
import sys

import numpy as np

PROG = "render-movie"
COLOURS = ("#1f77b4", "#ff7f0e")  # aggregate i, aggregate j
H, V, D = 2, 1, 0  # screen axes: flow z to the right, gradient y up; depth: vorticity x


class Failure(Exception):
    def __init__(self, code, msg):
        super().__init__(msg)
        self.code = code


def bad_input(path, what):
    raise Failure(3, f"{path}: {what}")


def read_h5(path):
    import h5py
    h5 = os.path.splitext(path)[0] + ".h5"
    try:
        f = h5py.File(h5, "r")
    except OSError as e:
        bad_input(h5, f"cannot open as HDF5 ({e})")
    with f:
        if f.attrs.get("format") != "shearagg-trajectory":
            bad_input(h5, f"attribute format: {f.attrs.get('format')!r} is not 'shearagg-trajectory'")
        try:
            a = float(f.attrs["radius"])
            frames = sorted(f["frames"].keys())
            x = np.stack([f["frames"][k]["position"][()] for k in frames]) / a
            t = f["gammadot_t"][()]
            origin = f["origin"][()]
            radius = f["radius"][()] / a
            ids = (int(f.attrs["input_i"]), int(f.attrs["input_j"]))
        except KeyError as e:
            bad_input(h5, f"missing item {e}")
    return t, x, origin, radius, ids


def read_xyz(path):
    try:
        lines = open(path).read().splitlines()
    except OSError as e:
        raise Failure(3, f"{path}: cannot read ({e.strerror})")
    t, frames, origin, radius, ids = [], [], None, None, [-1, -1]
    i = 0
    while i < len(lines):
        if not lines[i].strip():
            i += 1
            continue
        try:
            n = int(lines[i])
        except ValueError:
            bad_input(path, f"line {i + 1}: particle count expected")
        head = lines[i + 1] if i + 1 < len(lines) else ""
        m = re.search(r"gammadot_t=(\S+)", head)
        if "length_unit=um" not in head or not m:
            bad_input(path, f"line {i + 2}: not a shearagg trajectory header (gammadot_t, length_unit=um)")
        t.append(float(m.group(1)))
        rows = [ln.split() for ln in lines[i + 2:i + 2 + n]]
        if len(rows) != n or any(len(r) != 9 for r in rows):
            bad_input(path, f"frame at line {i + 1}: {n} rows of 9 columns expected")
        arr = np.array([[float(v) for v in r[1:5]] for r in rows])
        frames.append(arr[:, :3])
        origin = np.array([int(r[6]) for r in rows])
        radius = arr[:, 3]
        for r in rows:
            ids[int(r[6]) != 0] = int(r[7])
        i += 2 + n
    if not frames:
        bad_input(path, "no frames")
    a = radius[0]  # micrometres: back to units of the particle radius
    return np.array(t), np.stack(frames) / a, origin, radius / a, tuple(ids)


def read_trajectory(path):
    ext = os.path.splitext(path)[1].lower()
    if ext in (".xdmf", ".xmf", ".h5"):
        return read_h5(path)
    if ext in (".xyz", ".extxyz"):
        return read_xyz(path)
    raise Failure(2, f"{path}: unknown trajectory extension '{ext}' (.xdmf, .h5, .xyz)")


class Renderer:
    """One matplotlib figure whose discs are updated per frame."""

    def __init__(self, x, origin, radius, ids, size, dpi):
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        from matplotlib.collections import EllipseCollection
        self.plt = plt
        self.origin, self.radius = origin, radius
        self.x = x.copy()
        self.x[:, :, [H, V]] -= x[:, :, [H, V]].mean(axis=1, keepdims=True)  # the camera follows the centre
        hv = self.x[0][:, [H, V]]
        half = np.maximum(np.abs(hv).max(axis=0) + radius.max() + 1.0, 4.0)
        lo, hi = -half, half
        span = hi - lo
        # The axes keep the window's aspect; about 1 inch beside and 1.2 inches above and
        # below them go to the labels and the title.
        aspect = max(0.25, min(1.5, span[1] / span[0]))
        self.fig, self.ax = plt.subplots(figsize=(size, (size - 1.0) * aspect + 1.0), dpi=dpi)
        self.ax.set_xlim(lo[0], hi[0])
        self.ax.set_ylim(lo[1], hi[1])
        self.ax.set_aspect("equal")
        self.ax.set_xlabel("$(z - z_c)/a$ (flow); seen along the vorticity axis x")
        self.ax.set_ylabel("$(y - y_c)/a$ (gradient)")
        d = 2 * radius
        self.discs = EllipseCollection(d, d, np.zeros_like(d), units="xy", offsets=self.x[0][:, [H, V]],
                                       offset_transform=self.ax.transData, edgecolors="k", linewidths=0.4)
        self.ax.add_collection(self.discs)
        for k, name in enumerate(("i", "j")):
            if np.any(origin == k):
                label = f"aggregate {name}" + (f" (id {ids[k]})" if ids[k] >= 0 else "")
                self.ax.plot([], [], "o", color=COLOURS[k], markeredgecolor="k", label=label)
        # Above the axes (inside they would hide particles): legend right, time left.
        self.ax.legend(loc="lower right", bbox_to_anchor=(1.0, 1.0), ncol=2, fontsize=8, frameon=False,
                       borderaxespad=0.2)
        self.title = self.ax.set_title(self.title_text(0.0), loc="left")  # sized before the layout
        self.fig.tight_layout()
        self.near = -x[:, :, D]  # larger: nearer the viewer
        self.nlo, self.nhi = self.near.min(), self.near.max()

    @staticmethod
    def title_text(t):
        return f"$\\dot\\gamma t$ = {t:.2f}"

    def draw(self, k, t):
        from matplotlib.colors import to_rgb
        p = self.x[k]
        order = np.argsort(self.near[k])  # farthest first: nearer discs cover farther ones
        depth = (self.near[k][order] - self.nlo) / max(self.nhi - self.nlo, 1e-12)
        base = np.array([to_rgb(COLOURS[int(o != 0)]) for o in self.origin[order]])
        shade = base * (0.55 + 0.45 * depth[:, None]) + (1 - (0.55 + 0.45 * depth[:, None])) * 0.15
        self.discs.set_offsets(p[order][:, [H, V]])
        self.discs.set_facecolors(np.clip(shade, 0, 1))
        self.title.set_text(self.title_text(t))


def atomic_target(path):
    d = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(d):
        raise Failure(7, f"cannot write {path}: folder {d} does not exist")
    base, ext = os.path.splitext(os.path.basename(path))
    return os.path.join(d, f".{base}.tmp.{os.getpid()}{ext}")


def render(args):
    t, x, origin, radius, ids = read_trajectory(args.trajectory)
    if not np.all(radius == radius[0]):  # the discs are re-ordered by depth every frame
        raise Failure(3, f"{args.trajectory}: particles of different radii (the model's are equal)")
    out = args.out
    ext = os.path.splitext(out)[1].lower()
    if ext not in (".mp4", ".gif", ".png"):
        raise Failure(2, f"-o {out}: unknown movie extension '{ext}' (.mp4, .gif, .png)")
    if ext == ".mp4" and not shutil.which("ffmpeg"):
        out = os.path.splitext(out)[0] + ".gif"
        ext = ".gif"
        print(f"{PROG}: ffmpeg not found: writing the animated GIF {out} instead", file=sys.stderr)
    # At most max_frames frames, evenly spread, first and last included.
    idx = np.unique(np.linspace(0, len(t) - 1, min(len(t), args.max_frames)).round().astype(int))
    r = Renderer(x, origin, radius, ids, args.size, args.dpi)
    if args.still:
        tmp = atomic_target(args.still)
        r.draw(0, t[0])
        try:
            r.fig.savefig(tmp, format="png")
            os.replace(tmp, args.still)
        except OSError as e:
            raise Failure(7, f"cannot write {args.still}: {e.strerror}")
        finally:
            if os.path.exists(tmp):
                os.remove(tmp)
    tmp = atomic_target(out)
    try:
        if ext == ".mp4":
            from matplotlib.animation import FFMpegWriter
            # H.264 in yuv420p (what every player reads) needs even frame sizes: pad by a pixel.
            writer = FFMpegWriter(fps=args.fps, codec="libx264",
                                  extra_args=["-pix_fmt", "yuv420p", "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2"])
            with writer.saving(r.fig, tmp, args.dpi):
                for k in idx:
                    r.draw(k, t[k])
                    writer.grab_frame()
        else:
            from PIL import Image
            images = []
            for k in idx:
                r.draw(k, t[k])
                r.fig.canvas.draw()
                images.append(Image.fromarray(np.asarray(r.fig.canvas.buffer_rgba())[:, :, :3].copy()))
            images[0].save(tmp, format="GIF" if ext == ".gif" else "PNG", save_all=True,
                           append_images=images[1:], duration=int(1000 / args.fps), loop=0)
        os.replace(tmp, out)
    except OSError as e:
        raise Failure(7, f"cannot write {out}: {e.strerror or e}")
    except subprocess.CalledProcessError as e:
        raise Failure(7, f"cannot write {out}: ffmpeg failed (exit {e.returncode})")
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)
    print(f"{PROG}: {out}: {len(idx)} frames, gammadot t = {t[0]:.3g} .. {t[-1]:.3g}")


def main():
    ap = argparse.ArgumentParser(prog=PROG, description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("trajectory", help="X.xdmf / X.h5 or X.xyz from dem-encounter --trajectory")
    ap.add_argument("-o", "--out", required=True, help="movie: .mp4, .gif or .png (animated)")
    ap.add_argument("--still", help="also write the first frame as a PNG")
    ap.add_argument("--fps", type=float, default=20, help="frames per second (default 20)")
    ap.add_argument("--max-frames", type=int, default=400, help="at most this many frames, evenly spread (default 400)")
    ap.add_argument("--size", type=float, default=6, help="figure width in inches (default 6)")
    ap.add_argument("--dpi", type=int, default=120, help="dots per inch (default 120)")
    try:
        args = ap.parse_args()
    except SystemExit as e:
        return 2 if e.code else 0
    try:
        if args.fps <= 0 or args.max_frames < 2 or args.size <= 0 or args.dpi < 10:
            raise Failure(2, "--fps, --size must be positive, --max-frames >= 2, --dpi >= 10")
        render(args)
    except Failure as e:
        print(f"{PROG}: {e}", file=sys.stderr)
        return e.code
    return 0


if __name__ == "__main__":
    sys.exit(main())
