#!/usr/bin/env python3
"""Run fit-fractal (E28) on per-aggregate morphology tables of one population.

If the tables hold fewer than 3 aggregates with P >= --min-size (short runs), E28 cannot
be fitted: the output then records d_f = k_f = null with the reason, instead of failing the
whole workflow; every other failure of fit-fractal is passed on.
Usage: fit_fractal.py --tool fit-fractal --out fit.json --min-size 8 --every 100 --bootstrap 2000 CSV...
"""
import argparse
import csv
import subprocess
import sys

from wfdata import without_copies
from wfutil import WorkflowScriptError, fail, write_json

PROG = "fit_fractal"
MIN_POINTS = 3  # fit-fractal's own minimum


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--tool", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--min-size", type=int, required=True)
    ap.add_argument("--every", type=int, required=True)
    ap.add_argument("--bootstrap", type=int, required=True)
    ap.add_argument("tables", nargs="+")
    a = ap.parse_args()
    try:
        # the tables of a chain's passed-through segments are copies of its last snapshot's
        a.tables, copies = without_copies(a.tables, own_events_only=True)
    except WorkflowScriptError as e:
        fail(PROG, str(e), 3)
    for t in copies:
        print(f"{PROG}: {t}: a copy of an earlier snapshot of its chain (the chain ended early): not fitted")
    n = 0
    for t in a.tables:
        try:
            with open(t, newline="", encoding="utf-8") as f:
                n += sum(1 for r in csv.DictReader(f) if int(r["P"]) >= a.min_size)
        except (OSError, KeyError, ValueError) as e:
            fail(PROG, f"{t}: cannot read the morphology table (column P): {e}", 3)
    if n < MIN_POINTS:
        write_json(a.out, {
            "format": "shearagg-fractal-fit", "d_f": None, "k_f": None, "n_aggregates": n,
            "min_size": a.min_size, "every": a.every,
            "status": f"not fitted: only {n} aggregates with P >= {a.min_size} (at least {MIN_POINTS} needed)",
            "inputs": a.tables})
        print(f"{PROG}: WARNING only {n} aggregates with P >= {a.min_size}; E28 not fitted")
        return 0
    cmd = [a.tool, *a.tables, "-o", a.out, "--min-size", str(a.min_size), "--every", str(a.every),
           "--bootstrap", str(a.bootstrap)]
    print(" ".join(cmd), flush=True)
    return subprocess.call(cmd)


if __name__ == "__main__":
    sys.exit(main())
