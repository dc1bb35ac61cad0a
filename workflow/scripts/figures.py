#!/usr/bin/env python3
"""The eight figures of docs/model.md section 7 (PNG and PDF, both written atomically).

Usage: figures.py FIGURE --png OUT.png --pdf OUT.pdf [--histories CSV...] [--morph CSV...]
                  [--snapshots H5...] [--fits JSON...] [options]
FIGURE is one of fig1_mean_size, fig2_monomer_dimer_fractions, fig3_sauter_diameter,
fig4_aggregate_pictures, fig5_coordination, fig6_trimer_angle, fig7_aspect_ratio,
fig8_mass_size. Error bars are the sample standard deviation over realizations (ddof = 1),
curves are aligned by event index and shown every --plot-every events.
"""
import argparse
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.patches import Circle  # noqa: E402

import wfdata as D  # noqa: E402
from wfutil import WorkflowScriptError, atomic_path, read_json, read_snapshot  # noqa: E402

PROG = "figures"

class _Style(dict):
    """Colour, label or marker of a variant: the populations' own for the variants named A and
    B, then a fixed palette in the order of first use (the variants' sorted names)."""

    def __init__(self, fixed, cycle):
        super().__init__(fixed)
        self.cycle = cycle

    def __missing__(self, name):
        value = self.cycle[sum(k not in ("A", "B") for k in self) % len(self.cycle)] if self.cycle else name
        self[name] = value
        return value


COLORS = _Style({"A": "#1f5fa8", "B": "#d0621b"}, ["#2a9d4b", "#8e44ad", "#c0392b", "#16a3b8", "#7f6a00", "#555555"])
LABELS = _Style({"A": "A: central forces", "B": "B: with bond springs"}, None)
MARKERS = _Style({"A": "o", "B": "s"}, ["^", "D", "v", "P", "X", "*"])
plt.rcParams.update({"font.size": 9, "axes.grid": True, "grid.alpha": 0.3, "figure.dpi": 100})


def save(fig, a):
    for path, fmt in ((a.png, "png"), (a.pdf, "pdf")):
        with atomic_path(path) as tmp:
            meta = {"CreationDate": None} if fmt == "pdf" else {}
            fig.savefig(tmp, format=fmt, dpi=110, bbox_inches="tight", metadata=meta)
    plt.close(fig)


def title(ax, a, text):
    ax.set_title(f"{text}\n(run {a.run}; mean $\\pm$ sd over {a.nreal} realizations)", fontsize=9)


# ---------------------------------------------------------------- figures 1-3
# realizations that ended at different events (docs/workflow.md "Chain ends"): their points
# are on a grid of gammadot t, not every plot_every events (wfdata.ensemble_curve)
ALIGNED = r", aligned by $\dot\gamma t$"
def size_curves(a, column, ylabel, ttl, scale=1.0, ylog=False, spacing_note=False):
    hists = D.load_histories(a.histories)
    if spacing_note:  # how the points are spaced: by events, or on a gammadot t grid (aligned)
        ttl += (r", points on a $\dot\gamma t$ grid" if any(D.aligned_by_time(h) for h in hists.values())
                else ", a point every %d events" % a.plot_every)
    fig, ax = plt.subplots(figsize=(5.5, 3.8))
    for pop in sorted(hists):
        _, t, _, y, ys = D.ensemble_curve(hists[pop], column, a.plot_every, scale)
        ax.errorbar(t, y, yerr=ys, color=COLORS[pop], marker=MARKERS[pop], ms=3, lw=1, capsize=2,
                    label=f"{LABELS[pop]} ({len(hists[pop])} real.{ALIGNED if D.aligned_by_time(hists[pop]) else ''})")
    ax.set_xlabel(r"$\dot\gamma t$ (-)")
    ax.set_ylabel(ylabel)
    if ylog:
        ax.set_yscale("log")
    ax.legend()
    title(ax, a, ttl)
    save(fig, a)


def fig1(a):
    size_curves(a, "mean_size", r"mean size $\langle P\rangle$ (primary particles)", "Mean aggregate size",
                spacing_note=True)


def fig2(a):
    hists = D.load_histories(a.histories)
    fig, ax = plt.subplots(figsize=(5.5, 3.8))
    for pop in sorted(hists):
        for col, ls, name in (("monomer_fraction", "-", "monomers"), ("dimer_fraction", "--", "dimers")):
            _, t, _, y, ys = D.ensemble_curve(hists[pop], col, a.plot_every)
            ax.errorbar(t, y, yerr=ys, color=COLORS[pop], ls=ls, marker=MARKERS[pop], ms=3, lw=1,
                        capsize=2, mfc="white" if name == "dimers" else COLORS[pop],
                        label=f"{pop}: {name}" + (f" ({ALIGNED[2:]})" if D.aligned_by_time(hists[pop]) else ""))
    ax.set_xlabel(r"$\dot\gamma t$ (-)")
    ax.set_ylabel("number fraction of aggregates (-)")
    ax.set_ylim(0, 1.02)
    ax.legend(ncol=2)
    title(ax, a, "Monomer and dimer number fractions")
    save(fig, a)


def fig3(a):
    size_curves(a, "d32_m", r"Sauter diameter $d_{32}$ ($\mu$m)", "Sauter diameter (E27)", scale=1e6)


# ---------------------------------------------------------------- figure 4
def principal_frame(x):
    c = x - x.mean(axis=0)
    if len(x) < 2:
        return c
    w, v = np.linalg.eigh(c.T @ c)
    v = v[:, ::-1]  # largest spread first: horizontal, then vertical, then depth
    y = c @ v
    for j in range(3):  # deterministic orientation (eigenvector signs are arbitrary)
        s = np.sum(y[:, j] ** 3)
        if s < 0:
            y[:, j] = -y[:, j]
    return y


def draw_spheres(ax, y, color, dx):
    """Painter's algorithm: circles from back to front, shaded with offset concentric discs."""
    order = np.argsort(y[:, 2])
    base = np.array(matplotlib.colors.to_rgb(color))
    for i in order:
        cx, cy = y[i, 0] + dx, y[i, 1]
        ax.add_patch(Circle((cx, cy), 1.0, fc=base * 0.55, ec="black", lw=0.25, zorder=2))
        for s in range(1, 6):
            f = s / 6.0
            r = 1.0 - 0.16 * s
            col = base * (0.55 + 0.45 * f) + (1 - base) * 0.5 * f ** 2
            ax.add_patch(Circle((cx - 0.28 * f, cy + 0.28 * f), r, fc=np.clip(col, 0, 1), ec="none", zorder=2))


def fig4(a):
    morph = D.load_morph(a.morph)
    geo = {}
    for p in a.snapshots:
        pop, k = D.run_of(p)
        geo[(pop, k)] = read_snapshot(p, geometry=True)
    pops = sorted(morph)
    # Candidate aggregates: every aggregate of the final snapshots of every realization.
    cand = {}
    for pop in pops:
        rows = []
        for k in sorted(morph[pop]):
            t = morph[pop][k][a.final_event[pop]]
            s = geo[(pop, k)]
            index = {int(i): j for j, i in enumerate(s["ids"])}
            for j in range(len(t["P"])):
                rows.append((int(t["P"][j]), k, int(t["aggregate_id"][j]), float(t["R_a"][j]),
                             float(t["mean_coordination"][j]), float(t["AR"][j]), index[int(t["aggregate_id"][j])]))
        cand[pop] = rows
    pmax = min(max(r[0] for r in cand[p]) for p in pops)
    pmin = min(5, pmax)
    nsz = max(1, a.render_sizes)
    targets = sorted({int(round(v)) for v in np.geomspace(pmin, pmax, nsz)})
    rows = []
    for target in targets:
        row = []
        for pop in pops:
            P, k, aid, R, nc, AR, j = min(cand[pop], key=lambda r: (abs(r[0] - target), r[1], r[2]))
            s = geo[(pop, k)]
            off = s["offsets"]
            xyz = s["position"][off[j]:off[j + 1]] / float(s["attrs"]["radius"])
            row.append((pop, P, R, nc, AR, principal_frame(xyz)))
        rows.append((target, row))
    fig, axes = plt.subplots(len(rows), len(pops), figsize=(3.4 * len(pops), 2.5 * len(rows)), squeeze=False)
    for r, (target, row) in enumerate(rows):
        for c, (pop, P, R, nc, AR, y) in enumerate(row):
            ax = axes[r][c]
            draw_spheres(ax, y, COLORS[pop], 0.0)
            ext = max(y[:, 0].ptp(), 1.6 * y[:, 1].ptp()) / 2 + 1.5
            cx, cy = (y[:, 0].max() + y[:, 0].min()) / 2, (y[:, 1].max() + y[:, 1].min()) / 2
            ax.set_xlim(cx - ext, cx + ext)
            ax.set_ylim(cy - ext / 1.6, cy + ext / 1.6)
            ax.set_aspect("equal")
            ax.grid(False)
            ax.tick_params(labelsize=7)
            ax.set_title(f"{LABELS[pop]}\nP = {P}, R = {R:.2f} a, " + r"$\langle n_c\rangle$"
                         + f" = {nc:.2f}, AR = {AR:.2f}", fontsize=7.5)
            if c == 0:
                ax.set_ylabel(f"P close to {target}\ny / a", fontsize=8)
            if r == len(rows) - 1:
                ax.set_xlabel("x / a", fontsize=8)
    fig.suptitle(f"Aggregates of similar size after {a.final_event} events (run {a.run}); view along the smallest "
                 "principal axis", fontsize=9)
    fig.tight_layout()
    save(fig, a)


# ---------------------------------------------------------------- figures 5-6
def binned(P, y, edges):
    out = []
    for lo, hi in zip(edges[:-1], edges[1:]):
        m = (P >= lo) & (P < hi) & np.isfinite(y)
        if m.sum() >= 1:
            out.append((math.sqrt(lo * (hi - 1)) if hi - 1 > lo else lo, y[m].mean(),
                        y[m].std(ddof=1) if m.sum() > 1 else math.nan, int(m.sum())))
    return np.array(out).reshape(-1, 4)


def scatter_vs_P(a, column, ylabel, ttl, pmin, extra=None):
    morph = D.load_morph(a.morph)
    fig, ax = plt.subplots(figsize=(5.5, 3.8))
    top = 1
    for pop in sorted(morph):
        P = D.pooled(morph, pop, a.final_event[pop], "P")
        y = D.pooled(morph, pop, a.final_event[pop], column)
        m = (P >= pmin) & np.isfinite(y)
        if not m.any():
            continue
        top = max(top, P[m].max())
        ax.scatter(P[m], y[m], s=9, alpha=0.35, color=COLORS[pop], marker=MARKERS[pop], lw=0,
                   label=f"{LABELS[pop]}: aggregates")
        edges = 2.0 ** np.arange(0, 20)
        b = binned(P[m], y[m], edges)
        ax.errorbar(b[:, 0], b[:, 1], yerr=b[:, 2], color=COLORS[pop], lw=1.2, capsize=2,
                    marker=MARKERS[pop], ms=4, mec="black", mew=0.5,
                    label=f"{pop}: mean $\\pm$ sd in bins $2^m \\leq P < 2^{{m+1}}$")
    if extra:
        extra(ax, top)
    ax.set_xscale("log")
    ax.set_xlabel("aggregate size P (primary particles)")
    ax.set_ylabel(ylabel)
    ax.legend(fontsize=7)
    ax.set_title(f"{ttl} after {a.final_event} events\n(run {a.run}, all aggregates of "
                 f"{a.nreal} realizations per population)", fontsize=9)
    save(fig, a)


def fig5(a):
    def iso(ax, top):
        P = np.geomspace(1, max(top, 2), 200)
        ax.plot(P, 2 * (P - 1) / P, "k--", lw=1, label=r"isostatic (tree) $2(P-1)/P$")

    scatter_vs_P(a, "mean_coordination", r"mean coordination number $\langle n_c\rangle$ (-)",
                 "Coordination number", 1, iso)


def fig6(a):
    scatter_vs_P(a, "mean_theta_deg", r"mean trimer angle $\langle\theta\rangle$ (degrees)",
                 "Trimer angle (E22)", 3)


# ---------------------------------------------------------------- figure 7
def fig7(a):
    morph = D.load_morph(a.morph)
    allv = np.concatenate([D.pooled(morph, p, a.ar_event[p], "AR") for p in morph])
    edges = D.ar_edges(np.nanmax(allv) if allv.size else 2.0, a.ar_bin_width)
    centres = 0.5 * (edges[:-1] + edges[1:])
    fig, ax = plt.subplots(figsize=(5.5, 3.8))
    w = a.ar_bin_width
    nv = len(morph)
    bw = 0.8 * w / max(nv, 2)  # the variants' bars side by side within a bin (two: 0.4 w each)
    for i, pop in enumerate(sorted(morph)):
        per = []
        n = 0
        for k in sorted(morph[pop]):
            t = morph[pop][k][a.ar_event[pop]]
            v = t["AR"][t["P"] >= a.ar_min_size]
            n += len(v)
            per.append(D.histogram_fractions(v, edges))
        per = np.array(per)
        mean = np.nanmean(per, axis=0) if n else np.zeros(len(centres))
        err = D.sd(per)
        shift = (i - 0.5 * (max(nv, 2) - 1)) * bw
        ax.bar(centres + shift, mean, width=bw, color=COLORS[pop], alpha=0.8,
               label=f"{LABELS[pop]} ({n} aggregates)")
        show = mean > 0  # no bar, no error bar; the lower bar stops at 0 (a fraction)
        lo = np.minimum(np.nan_to_num(err), mean)
        ax.errorbar((centres + shift)[show], mean[show], yerr=[lo[show], np.nan_to_num(err)[show]], fmt="none",
                    ecolor="black", lw=0.8, capsize=2)
    ax.set_xlabel(r"aspect ratio AR = $2a_1/(a_2+a_3)$ (E26) (-)")
    ax.set_ylabel(f"fraction of aggregates per bin of width {w:g} (-)")
    ax.set_ylim(bottom=0)
    ax.legend()
    ax.set_title(f"AR distribution of aggregates with P $\\geq$ {a.ar_min_size} after {a.ar_event} events\n"
                 f"(run {a.run}; mean $\\pm$ sd of the per-realization fractions, {a.nreal} realizations)",
                 fontsize=9)
    save(fig, a)


# ---------------------------------------------------------------- figure 8
def fig8(a):
    morph = D.load_morph(a.morph, own_events_only=True)  # the fitted snapshots, as fit_fractal.py
    fits = {}
    for p in a.fits:
        pop = os.path.basename(os.path.dirname(p))
        fits[pop] = read_json(p)
    fig, ax = plt.subplots(figsize=(5.5, 4.2))
    for pop in sorted(morph):
        P, rg = [], []
        for k in sorted(morph[pop]):
            for ev, t in sorted(morph[pop][k].items()):
                if ev in a.fractal_events:
                    P.append(t["P"])
                    rg.append(t["Rg_a"])
        P, rg = np.concatenate(P), np.concatenate(rg)
        used = P >= a.fractal_min_size
        small = (P >= 2) & ~used
        ax.scatter(rg[small], P[small], s=7, color=COLORS[pop], alpha=0.2, lw=0, marker=MARKERS[pop])
        ax.scatter(rg[used], P[used], s=10, color=COLORS[pop], alpha=0.6, lw=0, marker=MARKERS[pop],
                   label=f"{pop}: aggregates with P $\\geq$ {a.fractal_min_size} (fitted)")
        f = fits.get(pop, {})
        if f.get("d_f") is not None:
            x = np.geomspace(max(rg[used].min(), 0.5) if used.any() else 1, max(rg.max(), 2), 50)
            ci = f.get("ci_bootstrap_aggregates", {}).get("d_f") or {}
            cis = f" [{ci['lo']:.2f}, {ci['hi']:.2f}]" if ci.get("lo") is not None else ""
            ax.plot(x, f["k_f"] * x ** f["d_f"], color=COLORS[pop], lw=1.5,
                    label=f"{pop}: $P = {f['k_f']:.2f}\\,(R_g/a)^{{{f['d_f']:.2f}}}$, $d_f$ 95% CI{cis}")
        else:
            ax.plot([], [], " ", label=f"{pop}: E28 not fitted ({f.get('status', 'no fit')})")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel(r"radius of gyration $R_g/a$ (E21, point masses) (-)")
    ax.set_ylabel("aggregate size P (primary particles)")
    ax.legend(fontsize=7)
    evs = ", ".join(str(e) for e in a.fractal_events[:6]) + (" ..." if len(a.fractal_events) > 6 else "")
    ax.set_title(f"Mass-size law (E28), snapshots after {evs} events\n(run {a.run}, {a.nreal} realizations "
                 "per population)", fontsize=9)
    save(fig, a)


FIGS = {
    "fig1_mean_size": fig1,
    "fig2_monomer_dimer_fractions": fig2,
    "fig3_sauter_diameter": fig3,
    "fig4_aggregate_pictures": fig4,
    "fig5_coordination": fig5,
    "fig6_trimer_angle": fig6,
    "fig7_aspect_ratio": fig7,
    "fig8_mass_size": fig8,
}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("figure", choices=sorted(FIGS))
    ap.add_argument("--png", required=True)
    ap.add_argument("--pdf", required=True)
    ap.add_argument("--run", default="")
    ap.add_argument("--nreal", type=int, default=0)
    ap.add_argument("--histories", nargs="*", default=[])
    ap.add_argument("--morph", nargs="*", default=[])
    ap.add_argument("--snapshots", nargs="*", default=[])
    ap.add_argument("--fits", nargs="*", default=[])
    ap.add_argument("--plot-every", type=int, default=10)
    ap.add_argument("--final-event", nargs="+", default=["0"],
                    help="the final event: one number, or name=number per variant")
    ap.add_argument("--ar-event", nargs="+", default=["0"], help="the AR sampling event (as --final-event)")
    ap.add_argument("--ar-min-size", type=int, default=5)
    ap.add_argument("--ar-bin-width", type=float, default=0.25)
    ap.add_argument("--fractal-min-size", type=int, default=8)
    ap.add_argument("--fractal-events", type=int, nargs="*", default=[])
    ap.add_argument("--render-sizes", type=int, default=3)
    a = ap.parse_args()
    try:
        a.final_event = D.PerVariant(a.final_event, "--final-event")
        a.ar_event = D.PerVariant(a.ar_event, "--ar-event")
        FIGS[a.figure](a)
    except (WorkflowScriptError, KeyError) as e:
        print(f"{PROG}: {a.figure}: {e}", file=sys.stderr)
        return 3
    print(f"{PROG}: wrote {a.png} and {a.pdf}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
