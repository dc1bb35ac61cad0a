#!/usr/bin/env python3
"""Projects the DEM CPU time of one reference realization (docs/performance.md,
"Projection of one reference realization").

The pair sizes N = P_i + P_j of Stokesian event k are taken from event round(m k) of
another chain (a ballistic one: every event aggregates there, while about two thirds of
the Stokesian events do, so m = 0.67 by default), read from its progress records
(event_costs). The cost per event is the measured CPU time per pair-size class up to
N = 64 (the reference run's records) and c50 (N / 50)^p beyond (c50: a whole encounter
of a 50-particle aggregate with a monomer, measured; p: the exponent, a range).

usage: project-reference-cost.py PROGRESS_DIR EVENTS C50_SECONDS P [P ...]
       [--map 0.67] [--classes "2:0.1,4:0.3,8:1.1,16:3.8,32:13,64:64"]
"""
import argparse
import glob
import json
import os


def pair_sizes(progress_dir):
    sizes = {}
    for f in sorted(glob.glob(os.path.join(progress_dir, "e*.json"))):
        with open(f) as fh:
            rec = json.load(fh)
        cols = rec.get("event_costs_columns", [])
        if "size_i" not in cols:
            raise SystemExit(f"{f}: no per-event pair sizes (event_costs)")
        i, j = cols.index("size_i"), cols.index("size_j")
        for row in rec["event_costs"]:
            sizes[int(row[0])] = int(row[i]) + int(row[j])
    return sizes


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("progress_dir")
    ap.add_argument("events", type=int)
    ap.add_argument("c50", type=float)
    ap.add_argument("p", type=float, nargs="+")
    ap.add_argument("--map", type=float, default=0.67)
    ap.add_argument("--classes", default="2:0.1,4:0.3,8:1.1,16:3.8,32:13,64:64")
    a = ap.parse_args()
    classes = sorted((int(k), float(v)) for k, v in (c.split(":") for c in a.classes.split(",")))
    sizes = pair_sizes(a.progress_dir)
    seq = []
    for k in range(a.events):
        src = round(a.map * k)
        if src not in sizes:
            raise SystemExit(f"{a.progress_dir}: no event {src} (need {round(a.map * (a.events - 1))})")
        seq.append(sizes[src])
    big = sum(1 for n in seq if n > classes[-1][0])
    print(f"{a.events} events from {a.progress_dir} (event k <- {a.map} k): median N "
          f"{sorted(seq)[len(seq) // 2]}, {big} with N > {classes[-1][0]}, largest {max(seq)}")
    for p in a.p:
        total = 0.0
        for n in seq:
            c = next((v for lim, v in classes if n <= lim), None)
            total += c if c is not None else a.c50 * (n / 50.0) ** p
        print(f"  p = {p}: {total / 3600:.1f} CPU hours")


if __name__ == "__main__":
    main()
