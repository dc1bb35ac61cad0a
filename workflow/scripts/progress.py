#!/usr/bin/env python3
"""Show the progress of a workflow run: per realization, events done, simulated time,
largest aggregate, segments done and wall time, plus the segment that is running now.

Usage: /usr/bin/python3 workflow/scripts/progress.py [--costs] results/quick   (repeat, or `watch -n 10 ...`)
--costs adds the cost per event class: per variant and pair size P_i + P_j (classes 2, 3-4, 5-8, ...),
the events, their mean DEM and wall time and the total wall time (the records' event_costs,
format_version 3; segments without them are left out and counted).
Reads only finished segment records (<variant>/r<k>/progress/*.json), the running segments'
logs (logs/segment/*.log) and dem-encounter's checkpoints of the encounters in progress
(work/e<end>/ck<n>.json), so it is safe to call while the workflow runs.
"""
import glob
import json
import os
import sys


def last_line(path):
    try:
        with open(path, encoding="utf-8", errors="replace") as f:
            lines = [ln.strip() for ln in f if ln.strip()]
        return lines[-1] if lines else ""
    except OSError:
        return ""


def size_class(n):
    """Pair size classes 2, 3-4, 5-8, ..., (2^(m-1), 2^m]."""
    hi = 2
    while hi < n:
        hi *= 2
    return (hi // 2 + 1 if hi > 2 else 2, hi)


def print_costs(recs_by_chain):
    table, missing = {}, 0
    for (pop, _real), recs in recs_by_chain.items():
        for r in recs:
            if "event_costs" not in r:
                missing += 1
                continue
            cols = r["event_costs_columns"]
            for row in r["event_costs"]:
                e = dict(zip(cols, row))
                t = table.setdefault((pop, size_class(e["size_i"] + e["size_j"])), [0, 0.0, 0.0, 0, 0.0])
                t[0] += 1
                t[1] += e["dem_wall_s"]
                t[2] += e["wall_s"]
                if e.get("dem_cpu_s") is not None:  # (not in the first records of format 3)
                    t[3] += 1
                    t[4] += e["dem_cpu_s"]
    print()
    print(f"{'variant':7} {'P_i+P_j':>9} {'events':>7} {'DEM s/event':>11} {'wall s/event':>12} {'wall (s)':>9} "
          f"{'DEM CPU s/event (n)':>19}")
    for (pop, (lo, hi)), (n, dem, wall, ncpu, cpu) in sorted(table.items()):
        label = f"{lo}" if lo == hi else f"{lo}-{hi}"
        cpu_txt = f"{cpu / ncpu:.3g} ({ncpu})" if ncpu else "-"
        print(f"{pop:7} {label:>9} {n:>7} {dem / n:>11.3g} {wall / n:>12.3g} {wall:>9.1f} {cpu_txt:>19}")
    if missing:
        print(f"({missing} segment(s) without per-event costs: records older than format_version 3)")


def main(argv):
    costs = "--costs" in argv[1:]
    argv = [a for a in argv if a != "--costs"]
    if len(argv) != 2 or not os.path.isdir(argv[1]):
        print(__doc__.strip(), file=sys.stderr)
        return 2
    run_dir = argv[1]
    rows = []
    recs_by_chain = {}
    # every <variant>/r<k>/ chain folder (one with a config.json)
    chains = glob.glob(os.path.join(run_dir, "*", "r*", "config.json"))
    for rd in sorted(os.path.dirname(c) for c in chains):
        pop, real = rd.split(os.sep)[-2], rd.split(os.sep)[-1]
        recs = []
        for p in glob.glob(os.path.join(rd, "progress", "e*.json")):
            try:
                with open(p, encoding="utf-8") as f:
                    recs.append(json.load(f))
            except (OSError, ValueError):
                pass
        recs.sort(key=lambda r: r["end"])
        recs_by_chain[(pop, real)] = recs
        last = recs[-1] if recs else None
        running = ""
        for work in glob.glob(os.path.join(rd, "work", "e*")):
            log = os.path.join(run_dir, "logs", "segment", f"{pop}_{real}_{os.path.basename(work)}.log")
            running = last_line(log)
            # the encounter in progress, if dem-encounter has written its checkpoint
            for ck in glob.glob(os.path.join(work, "ck*.json")):
                try:
                    with open(ck, encoding="utf-8") as f:
                        d = json.load(f)
                    running += (f"\n         event {int(os.path.basename(ck)[2:9])}: its encounter checkpointed at "
                                f"t = {d['t']:.4g} of {d['identity']['duration']:.4g}/gammadot, "
                                f"{d['report']['steps']} steps")
                except (OSError, ValueError, KeyError, TypeError):
                    pass
        rows.append((pop, real, last, len(recs), sum(r["wall_s"] for r in recs), running))
    if not rows:
        print(f"{run_dir}: no realization started yet")
        return 0
    w = max([7] + [len(r[0]) for r in rows])
    print(f"{'variant':{w}} {'real':4} {'events':>13} {'gammadot*t':>11} {'t (s)':>9} {'largest P':>9} "
          f"{'N_a':>5} {'<P>':>6} {'segments':>8} {'wall (s)':>9}")
    for pop, real, last, nseg, wall, running in rows:
        ended = next((r["chain_ended"] for r in recs_by_chain[(pop, real)] if isinstance(r.get("chain_ended"), dict)),
                     None)
        if last:
            done = ended["at_event"] if ended else last["end"]
            print(f"{pop:{w}} {real:4} {done:>6}/{last['total_events']:<6} {last['gammadot_t']:>11.5g} "
                  f"{last['time_s']:>9.4g} {last['largest_P']:>9} {last['n_aggregates']:>5} {last['mean_P']:>6.3g} "
                  f"{nseg:>8} {wall:>9.1f}")
        else:
            print(f"{pop:{w}} {real:4} {'0':>6}/{'?':<6} (no segment finished yet)")
        if ended:
            print(f"         ended at event {ended['at_event']}: gammadot t {ended['gammadot_t']:.6g} >= "
                  f"end_gammadot_t {ended['end_gammadot_t']:g} (docs/workflow.md \"Chain ends\")")
        if running:
            print(f"         running: {running}")
    if costs:
        print_costs(recs_by_chain)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
