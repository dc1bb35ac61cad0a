#!/usr/bin/env python3
"""Write the history table of a population snapshot (group /history) as CSV, SI units.

Columns: event_index (-1 = the initial state), events_done (= event_index + 1), time_s,
gammadot_t, n_aggregates, delta_v_m3, mean_size, d32_m, d32_a, monomer_fraction,
dimer_fraction, n_doublings, outcome.
Usage: export_history.py SNAPSHOT.h5 OUT.csv
"""
import sys

from wfutil import WorkflowScriptError, fail, read_snapshot, write_text

PROG = "export_history"


def main(argv):
    if len(argv) != 3:
        fail(PROG, "usage: export_history.py SNAPSHOT.h5 OUT.csv", 2)
    src, out = argv[1], argv[2]
    try:
        s = read_snapshot(src)
    except WorkflowScriptError as e:
        fail(PROG, str(e), 3)
    h, at = s["history"], s["attrs"]
    g, a = float(at["shear_rate"]), float(at["radius"])
    rows = ["event_index,events_done,time_s,gammadot_t,n_aggregates,delta_v_m3,mean_size,d32_m,d32_a,"
            "monomer_fraction,dimer_fraction,n_doublings,outcome"]
    n = len(h["event_index"])
    for i in range(n):
        ev = int(h["event_index"][i])
        t = float(h["time"][i])
        d32 = float(h["d32"][i])
        rows.append(",".join([
            str(ev), str(ev + 1), repr(t), repr(t * g), str(int(h["n_aggregates"][i])),
            repr(float(h["delta_v"][i])), repr(float(h["mean_size"][i])), repr(d32), repr(d32 / a),
            repr(float(h["monomer_fraction"][i])), repr(float(h["dimer_fraction"][i])),
            str(int(h["n_doublings"][i])), h["outcome"][i]]))
    if int(h["event_index"][-1]) + 1 != int(at["next_event"]):
        fail(PROG, f"{src}: last history row is event {int(h['event_index'][-1])} but next_event = {at['next_event']}", 6)
    write_text(out, "\n".join(rows) + "\n")
    print(f"{PROG}: {src} -> {out} ({n} rows)")


if __name__ == "__main__":
    main(sys.argv)
