#!/usr/bin/env python3
"""Headline numbers of a run per variant (results/<run>/summary.json, key "variants"; a
variant is a population with model overrides, by default one per population named A, B).

Per variant: its population, final <P>, d32 and monomer + dimer number fraction (mean and sample sd over
realizations), d_f and k_f of E28 with their 95 % bootstrap intervals, mean <n_c> and <theta>
in the largest size bins (2^m <= P < 2^(m+1)) of the final snapshots, mode of the AR
distribution (P >= ar_min_size, at ar_event) and the fraction above ar_threshold, events
simulated, seeds and wall times (sum of the segment jobs).

Every headline figure carries its sample size `n` = {realizations, rows, distinct_aggregates}
and `below_minimum` (docs/workflow.md "Sample sizes"): rows are the table rows it was computed
from, distinct aggregates count once the rows of one realization with the same P and the same
measured shape (bonds, Rg, semi-axes: an aggregate unchanged between two sampled snapshots, or
a doubling clone, an exact copy). Shape statistics (E28 fit, size bins, AR) are flagged below
--min-samples distinct aggregates, the final numbers over realizations below
--min-realizations realizations; `samples.flagged` lists every flagged figure.
"""
import argparse
import math
import os
import sys
from datetime import datetime

import numpy as np

import wfdata as D
from wfutil import WorkflowScriptError, read_json, read_snapshot, write_json

PROG = "summary"
FORMAT_VERSION = 3  # 3: n and below_minimum on every headline figure, key samples (2: variants; 1: populations)
SHAPE_COLUMNS = ("P", "n_bonds", "Rg_a", "a1_a", "a2_a", "a3_a")


def shape_keys(morph, pop, event, select=None):
    """One key per row of the morphology tables of pop at event (all realizations): the
    realization and the row's P and shape as printed (shortest round-trip decimals). Equal
    keys are the same aggregate: snapshots store every aggregate about its own centre of mass
    and a doubling clone is a bit-for-bit copy, so both give identical numbers, while two
    aggregates that merely look alike (two dimers) differ in the last digits (their JKR gaps)."""
    keys = []
    for k in sorted(morph.get(pop, {})):
        t = morph[pop][k].get(event)
        if t is None:
            continue
        sel = np.ones(len(t["P"]), bool) if select is None else select(t)
        cols = [np.asarray(t[c], float)[sel] for c in SHAPE_COLUMNS]
        keys += [(k,) + tuple(row) for row in zip(*cols)]
    return keys


def n_block(rows, distinct, realizations):
    return {"rows": int(rows), "distinct_aggregates": int(distinct), "realizations": int(realizations)}


def ms(values):
    v = np.asarray(values, dtype=float)
    return {"mean": D.finite_or_none(v.mean()), "sd": D.finite_or_none(D.sd(v)) if len(v) > 1 else None,
            "values": [D.finite_or_none(x) for x in v]}


def size_bins(P, nc, th, keys, n_largest, min_samples, n_real):
    out = []
    m_max = int(math.floor(math.log2(P.max())))
    for m in range(m_max, -1, -1):
        lo, hi = 2 ** m, 2 ** (m + 1)
        sel = (P >= lo) & (P < hi)
        if not sel.any():
            continue
        t = th[sel][np.isfinite(th[sel])]
        distinct = len({keys[i] for i in np.nonzero(sel)[0]})
        out.append({
            "P_min": lo, "P_max_exclusive": hi, "count": int(sel.sum()),
            "n": n_block(sel.sum(), distinct, n_real), "below_minimum": distinct < min_samples,
            "mean_coordination": D.finite_or_none(nc[sel].mean()),
            "sd_coordination": D.finite_or_none(nc[sel].std(ddof=1)) if sel.sum() > 1 else None,
            "mean_theta_deg": D.finite_or_none(t.mean()) if t.size else None,
            "sd_theta_deg": D.finite_or_none(t.std(ddof=1)) if t.size > 1 else None,
        })
        if len(out) == n_largest:
            break
    return out


def parse_time(s):
    return datetime.fromisoformat(s)


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--out", required=True)
    ap.add_argument("--run", required=True)
    ap.add_argument("--histories", nargs="+", required=True)
    ap.add_argument("--snapshots", nargs="+", required=True, help="final snapshots")
    ap.add_argument("--final-morph", nargs="+", required=True)
    ap.add_argument("--ar-morph", nargs="+", required=True)
    ap.add_argument("--fits", nargs="+", required=True)
    ap.add_argument("--progress", nargs="+", required=True)
    ap.add_argument("--final-event", nargs="+", required=True,
                    help="the final event: one number, or name=number per variant")
    ap.add_argument("--ar-event", nargs="+", required=True, help="the AR sampling event (as --final-event)")
    ap.add_argument("--ar-min-size", type=int, required=True)
    ap.add_argument("--ar-bin-width", type=float, required=True)
    ap.add_argument("--ar-threshold", type=float, required=True)
    ap.add_argument("--n-largest-bins", type=int, default=2)
    ap.add_argument("--fractal-morph", nargs="+", required=True,
                    help="the morphology tables the E28 fits were made from (for their sample sizes)")
    ap.add_argument("--fractal-min-size", type=int, required=True)
    ap.add_argument("--min-samples", type=int, required=True,
                    help="shape statistics from fewer distinct aggregates are flagged")
    ap.add_argument("--min-realizations", type=int, required=True,
                    help="numbers over realizations from fewer realizations are flagged")
    a = ap.parse_args()
    a.final_event = D.PerVariant(a.final_event, "--final-event")
    a.ar_event = D.PerVariant(a.ar_event, "--ar-event")

    hists = D.load_histories(a.histories)
    fin = D.load_morph(a.final_morph)
    arm = D.load_morph(a.ar_morph)
    frm = D.load_morph(a.fractal_morph, own_events_only=True)  # as fit_fractal.py: no copies
    snaps = {D.run_of(p): read_snapshot(p) for p in a.snapshots}
    fits = {os.path.basename(os.path.dirname(p)): read_json(p) for p in a.fits}
    prog = {}
    for p in a.progress:
        prog.setdefault(D.run_of(p), []).append(read_json(p))

    flagged = []
    out = {"format": "shearagg-run-summary", "format_version": FORMAT_VERSION, "run": a.run,
           "samples": {"min_distinct_aggregates": a.min_samples, "min_realizations": a.min_realizations,
                       "distinct_aggregates": "rows of one realization with the same P, bonds, Rg and semi-axes "
                                              "count once (an unchanged aggregate in two snapshots, a doubling "
                                              "clone)",
                       "rule": "shape statistics (fractal, size bins, aspect ratio) are flagged below "
                               "min_distinct_aggregates distinct aggregates, the final numbers over realizations "
                               "below min_realizations realizations (docs/workflow.md, Sample sizes)",
                       "flagged": flagged},
           "notes": {"sd": "sample standard deviation over realizations (ddof = 1); null for one realization",
                     "d32": "Sauter diameter E27 from the outer radii",
                     "fractal": "E28 fitted by fit-fractal; 95 % percentile-bootstrap intervals",
                     "size_bins": "final snapshots, all realizations pooled, bins 2^m <= P < 2^(m+1), largest first",
                     "wall_time_s": "sum of the segment jobs' wall times of each realization (this machine)"},
           "variants": {}}
    for pop in sorted(hists):
        ks = sorted(hists[pop])
        last = {k: {c: hists[pop][k][c][-1] for c in hists[pop][k]} for k in ks}
        radius = float(snaps[(pop, ks[0])]["attrs"]["radius"])
        fin_keys = shape_keys(fin, pop, a.final_event[pop])
        n_final = n_block(sum(int(last[k]["n_aggregates"]) for k in ks), len(set(fin_keys)), len(ks))
        few_real = len(ks) < a.min_realizations

        def over_real(values):
            return dict(ms(values), n=n_final, below_minimum=few_real)

        res = {
            "population": str(snaps[(pop, ks[0])]["attrs"]["population"]),
            "realizations": len(ks),
            "seeds": [int(snaps[(pop, k)]["attrs"]["seed"]) for k in ks],
            "events_simulated": [int(snaps[(pop, k)]["attrs"]["next_event"]) for k in ks],
            "final_gammadot_t": over_real([last[k]["gammadot_t"] for k in ks]),
            "final_time_s": over_real([last[k]["time_s"] for k in ks]),
            "final_mean_size": over_real([last[k]["mean_size"] for k in ks]),
            "final_d32_m": over_real([last[k]["d32_m"] for k in ks]),
            "final_d32_a": over_real([last[k]["d32_m"] / radius for k in ks]),
            "final_monomer_plus_dimer_fraction": over_real([last[k]["monomer_fraction"] + last[k]["dimer_fraction"]
                                                     for k in ks]),
            "final_n_aggregates": [int(last[k]["n_aggregates"]) for k in ks],
            "final_largest_P": [int(snaps[(pop, k)]["sizes"].max()) for k in ks],
            "n_doublings": [int(snaps[(pop, k)]["attrs"]["n_doublings"]) for k in ks],
        }
        f = fits.get(pop, {})
        ci_a = f.get("ci_bootstrap_aggregates") or {}
        ci_r = f.get("ci_bootstrap_realizations") or {}
        res["fractal"] = {
            "d_f": f.get("d_f"), "k_f": f.get("k_f"), "equation": f.get("equation"),
            "n_aggregates": f.get("n_aggregates"), "min_size": f.get("min_size"),
            "ci95_over_aggregates": {"d_f": ci_a.get("d_f"), "k_f": ci_a.get("k_f")},
            "ci95_over_realizations": {"d_f": ci_r.get("d_f"), "k_f": ci_r.get("k_f")},
            "r_squared": f.get("r_squared"),
            "status": f.get("status", "fitted" if f.get("d_f") is not None else "missing"),
        }
        fr_keys = [key for n in sorted({e for k in frm.get(pop, {}) for e in frm[pop][k]})
                   for key in shape_keys(frm, pop, n, lambda t: np.asarray(t["P"]) >= a.fractal_min_size)]
        res["fractal"]["n"] = n_block(len(fr_keys), len(set(fr_keys)), len({key[0] for key in fr_keys}))
        res["fractal"]["below_minimum"] = len(set(fr_keys)) < a.min_samples
        if f.get("n_aggregates") is not None and f["n_aggregates"] != len(fr_keys):
            raise WorkflowScriptError(f"{pop}/fractal_fit.json: fitted on {f['n_aggregates']} aggregates, but the "
                                      f"morphology tables given have {len(fr_keys)} with P >= {a.fractal_min_size}")
        P = D.pooled(fin, pop, a.final_event[pop], "P")
        res["largest_size_bins"] = size_bins(P, D.pooled(fin, pop, a.final_event[pop], "mean_coordination"),
                                             D.pooled(fin, pop, a.final_event[pop], "mean_theta_deg"),
                                             fin_keys, a.n_largest_bins, a.min_samples, len(ks))
        arv = D.pooled(arm, pop, a.ar_event[pop], "AR")
        arP = D.pooled(arm, pop, a.ar_event[pop], "P")
        arv = arv[arP >= a.ar_min_size]
        ar_keys = shape_keys(arm, pop, a.ar_event[pop], lambda t: np.asarray(t["P"]) >= a.ar_min_size)
        ar = {"event": a.ar_event[pop], "min_size": a.ar_min_size, "count": int(arv.size),
              "bin_width": a.ar_bin_width, "threshold": a.ar_threshold,
              "n": n_block(arv.size, len(set(ar_keys)), len({key[0] for key in ar_keys})),
              "below_minimum": len(set(ar_keys)) < a.min_samples}
        if arv.size:
            edges = D.ar_edges(arv.max(), a.ar_bin_width)
            counts, _ = np.histogram(arv, bins=edges)
            i = int(np.argmax(counts))
            ar["mode"] = 0.5 * (edges[i] + edges[i + 1])
            ar["mode_bin"] = [float(edges[i]), float(edges[i + 1])]
            ar["fraction_above_threshold"] = float(np.mean(arv > a.ar_threshold))
            per = []
            for k in sorted(arm[pop]):
                t = arm[pop][k][a.ar_event[pop]]
                v = t["AR"][t["P"] >= a.ar_min_size]
                if v.size:
                    per.append(float(np.mean(v > a.ar_threshold)))
            ar["fraction_above_threshold_per_realization"] = ms(per) if per else None
            ar["mean"] = float(arv.mean())
        else:
            ar.update({"mode": None, "fraction_above_threshold": None})
        res["aspect_ratio"] = ar
        walls, spans = [], []
        for k in ks:
            recs = prog.get((pop, k), [])
            walls.append(sum(r["wall_s"] for r in recs))
            if recs:
                spans.append((min(parse_time(r["started"]) for r in recs), max(parse_time(r["finished"]) for r in recs)))
        res["wall_time_s"] = {"per_realization": walls, "mean_per_realization": float(np.mean(walls)),
                              "dem_s_per_realization": [sum(r["dem_wall_s"] for r in prog.get((pop, k), []))
                                                        for k in ks],
                              "segments_per_realization": [len(prog.get((pop, k), [])) for k in ks]}
        out["variants"][pop] = res
        for key, v in res.items():
            if isinstance(v, dict) and v.get("below_minimum"):
                flagged.append(f"{pop}.{key}")
        flagged += [f"{pop}.largest_size_bins[{i}]" for i, b in enumerate(res["largest_size_bins"])
                    if b["below_minimum"]]
    allrecs = [r for recs in prog.values() for r in recs]
    out["wall_time_s"] = {
        "sum_of_segment_jobs": sum(r["wall_s"] for r in allrecs),
        "first_segment_start_to_last_segment_end": (
            (max(parse_time(r["finished"]) for r in allrecs) - min(parse_time(r["started"]) for r in allrecs))
            .total_seconds() if allrecs else None),
    }
    write_json(a.out, out)
    print(f"{PROG}: wrote {a.out}")
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main())
    except (WorkflowScriptError, KeyError, ValueError) as e:
        print(f"{PROG}: {e}", file=sys.stderr)
        sys.exit(3)
