#!/usr/bin/env python3
"""Headline numbers of a run per variant (results/<run>/summary.json, key "variants"; a
variant is a population with model overrides, by default one per population named A, B).

Per variant: its population, final <P>, d32 and monomer + dimer number fraction (mean and sample sd over
realizations), d_f and k_f of E28 with their 95 % bootstrap intervals, mean <n_c> and <theta>
in the largest size bins (2^m <= P < 2^(m+1)) of the final snapshots, mode of the AR
distribution (P >= ar_min_size, at ar_event) and the fraction above ar_threshold, events
simulated, seeds and wall times (sum of the segment jobs).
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


def ms(values):
    v = np.asarray(values, dtype=float)
    return {"mean": D.finite_or_none(v.mean()), "sd": D.finite_or_none(D.sd(v)) if len(v) > 1 else None,
            "values": [D.finite_or_none(x) for x in v]}


def size_bins(P, nc, th, n_largest):
    out = []
    m_max = int(math.floor(math.log2(P.max())))
    for m in range(m_max, -1, -1):
        lo, hi = 2 ** m, 2 ** (m + 1)
        sel = (P >= lo) & (P < hi)
        if not sel.any():
            continue
        t = th[sel][np.isfinite(th[sel])]
        out.append({
            "P_min": lo, "P_max_exclusive": hi, "count": int(sel.sum()),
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
    ap.add_argument("--final-event", type=int, required=True)
    ap.add_argument("--ar-event", type=int, required=True)
    ap.add_argument("--ar-min-size", type=int, required=True)
    ap.add_argument("--ar-bin-width", type=float, required=True)
    ap.add_argument("--ar-threshold", type=float, required=True)
    ap.add_argument("--n-largest-bins", type=int, default=2)
    a = ap.parse_args()

    hists = D.load_histories(a.histories)
    fin = D.load_morph(a.final_morph)
    arm = D.load_morph(a.ar_morph)
    snaps = {D.run_of(p): read_snapshot(p) for p in a.snapshots}
    fits = {os.path.basename(os.path.dirname(p)): read_json(p) for p in a.fits}
    prog = {}
    for p in a.progress:
        prog.setdefault(D.run_of(p), []).append(read_json(p))

    out = {"format": "shearagg-run-summary", "format_version": 2, "run": a.run,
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
        res = {
            "population": str(snaps[(pop, ks[0])]["attrs"]["population"]),
            "realizations": len(ks),
            "seeds": [int(snaps[(pop, k)]["attrs"]["seed"]) for k in ks],
            "events_simulated": [int(snaps[(pop, k)]["attrs"]["next_event"]) for k in ks],
            "final_gammadot_t": ms([last[k]["gammadot_t"] for k in ks]),
            "final_time_s": ms([last[k]["time_s"] for k in ks]),
            "final_mean_size": ms([last[k]["mean_size"] for k in ks]),
            "final_d32_m": ms([last[k]["d32_m"] for k in ks]),
            "final_d32_a": ms([last[k]["d32_m"] / radius for k in ks]),
            "final_monomer_plus_dimer_fraction": ms([last[k]["monomer_fraction"] + last[k]["dimer_fraction"]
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
        P = D.pooled(fin, pop, a.final_event, "P")
        res["largest_size_bins"] = size_bins(P, D.pooled(fin, pop, a.final_event, "mean_coordination"),
                                             D.pooled(fin, pop, a.final_event, "mean_theta_deg"),
                                             a.n_largest_bins)
        arv = D.pooled(arm, pop, a.ar_event, "AR")
        arP = D.pooled(arm, pop, a.ar_event, "P")
        arv = arv[arP >= a.ar_min_size]
        ar = {"event": a.ar_event, "min_size": a.ar_min_size, "count": int(arv.size),
              "bin_width": a.ar_bin_width, "threshold": a.ar_threshold}
        if arv.size:
            edges = D.ar_edges(arv.max(), a.ar_bin_width)
            counts, _ = np.histogram(arv, bins=edges)
            i = int(np.argmax(counts))
            ar["mode"] = 0.5 * (edges[i] + edges[i + 1])
            ar["mode_bin"] = [float(edges[i]), float(edges[i + 1])]
            ar["fraction_above_threshold"] = float(np.mean(arv > a.ar_threshold))
            per = []
            for k in sorted(arm[pop]):
                t = arm[pop][k][a.ar_event]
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
