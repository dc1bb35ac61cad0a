"""Reading the workflow's tables and the statistics over realizations (figures, summary)."""
import csv
import math
import re

import numpy as np

from wfutil import WorkflowScriptError

# <variant>/r<k>/ (a variant is named like a population, A or B, or as the config names it)
RUN_RE = re.compile(r"(?:^|/)(?P<pop>[A-Za-z][A-Za-z0-9_-]*)/r(?P<k>\d+)/")
EVENT_RE = re.compile(r"e(?P<n>\d{7})(?:\.csv|\.stats\.json|\.h5|\.json)$")


class PerVariant:
    """An event count given per variant on the command line: one number for every variant
    ("600") or one per variant ("A=600 B=1200", the workflow's form when variants run for
    different numbers of events). ev[name] is the variant's; str(ev) labels a figure."""

    def __init__(self, words, option):
        self.default, self.values = None, {}
        for w in words:
            name, sep, num = w.rpartition("=")
            try:
                n = int(num)
            except ValueError:
                raise WorkflowScriptError(f"{option}: '{w}' is neither a number nor name=number") from None
            if sep:
                self.values[name] = n
            else:
                self.default = n
        if not self.values and self.default is None:
            raise WorkflowScriptError(f"{option}: no event count given")

    def __getitem__(self, name):
        if name in self.values:
            return self.values[name]
        if self.default is None:
            raise WorkflowScriptError(f"no event count for variant '{name}' (given: {self})")
        return self.default

    def __str__(self):
        if self.default is not None and not self.values:
            return str(self.default)
        return ", ".join(f"{k}: {v}" for k, v in sorted(self.values.items()))


def run_of(path):
    """(variant, realization index) from a path .../<variant>/r<k>/..."""
    m = RUN_RE.search(path.replace("\\", "/"))
    if not m:
        raise WorkflowScriptError(f"{path}: cannot tell population and realization from the path (.../<pop>/r<k>/...)")
    return m.group("pop"), int(m.group("k"))


def event_of(path):
    m = EVENT_RE.search(path)
    if not m:
        raise WorkflowScriptError(f"{path}: cannot tell the event count from the file name (e<7 digits>)")
    return int(m.group("n"))


def read_csv(path, numeric=True):
    try:
        with open(path, newline="", encoding="utf-8") as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        raise WorkflowScriptError(f"{path}: cannot read: {e}") from None
    if not rows:
        raise WorkflowScriptError(f"{path}: empty table")
    cols = {}
    for key in rows[0]:
        vals = [r[key] for r in rows]
        if numeric:
            try:
                vals = np.array([float(v) if v != "" else math.nan for v in vals])
            except ValueError:
                pass
        cols[key] = vals
    return cols


def load_histories(paths):
    """{pop: {k: columns}} of the history CSVs."""
    out = {}
    for p in paths:
        pop, k = run_of(p)
        out.setdefault(pop, {})[k] = read_csv(p)
    return out


def table_event(path):
    """The `event` column of a morphology table: the event of the snapshot it was made from."""
    try:
        with open(path, newline="", encoding="utf-8") as f:
            row = next(csv.DictReader(f), None)
    except OSError as e:
        raise WorkflowScriptError(f"{path}: cannot read: {e}") from None
    if row is None or "event" not in row:
        raise WorkflowScriptError(f"{path}: no rows, or no column 'event'")
    try:
        return int(float(row["event"]))
    except ValueError:
        raise WorkflowScriptError(f"{path}: column 'event' is '{row['event']}', not an event count") from None


def without_copies(paths, own_events_only=False):
    """(kept, dropped) of morphology tables. A chain that ended early (docs/workflow.md
    "Chain ends") has, at the planned events after its end, copies of its last snapshot,
    whose tables say that earlier event in their `event` column. Of the tables of one chain
    made from the same snapshot only one is kept: the one named after its own event if
    given, else the first copy (its final state: statistics of the final snapshots). With
    own_events_only, copies are never kept (the mass-size fit, which samples fixed events)."""
    seen, kept, dropped = set(), [], []
    info = [(p, run_of(p), event_of(p), table_event(p)) for p in paths]
    own = {(run, ce) for _, run, fe, ce in info if fe == ce}
    for p, run, fe, ce in info:
        copy = fe != ce
        if (copy and (own_events_only or (run, ce) in own)) or (run, ce) in seen:
            dropped.append(p)
            continue
        seen.add((run, ce))
        kept.append(p)
    return kept, dropped


def load_morph(paths, own_events_only=False):
    """{pop: {k: {event: columns}}} of the per-aggregate morphology CSVs, keyed by the events
    their names give; copies of one snapshot counted once (without_copies)."""
    out = {}
    for p in without_copies(paths, own_events_only)[0]:
        pop, k = run_of(p)
        out.setdefault(pop, {}).setdefault(k, {})[event_of(p)] = read_csv(p)
    return out


def sd(values, axis=0):
    """Sample standard deviation over realizations (ddof = 1); NaN for a single one."""
    values = np.asarray(values, dtype=float)
    if values.shape[axis] < 2:
        return np.full(np.delete(values.shape, axis), math.nan)
    return values.std(axis=axis, ddof=1)


def aligned_by_time(hists):
    """Whether ensemble_curve aligns these realizations by gammadot t (they ended at
    different events) rather than by event."""
    return len({len(hists[k]["events_done"]) for k in hists}) > 1


def ensemble_curve(hists, column, every, scale=1.0):
    """Mean and sd over realizations, aligned by event index, every `every` events.

    Returns events_done, mean gammadot*t, sd gammadot*t, mean column, sd column.

    Realizations that ended at different events (a chain end by gammadot t, docs/workflow.md
    "Chain ends") are aligned by gammadot t instead, up to the earliest of their final times:
    on a grid of as many points as the longest shows, each realization's state at the last
    event at or before each time; events_done is then that of the longest realization at the
    grid's times (for labels only) and the sd of gammadot t is zero."""
    ks = sorted(hists)
    lengths = {len(hists[k]["events_done"]) for k in ks}
    if aligned_by_time(hists):
        t_end = min(float(hists[k]["gammadot_t"][-1]) for k in ks)
        n_max = max(lengths)
        grid = np.linspace(0.0, t_end, max(2, (n_max - 1) // max(1, every) + 1))
        ys = []
        for k in ks:
            t_k = np.asarray(hists[k]["gammadot_t"], dtype=float)
            idx = np.clip(np.searchsorted(t_k, grid, side="right") - 1, 0, len(t_k) - 1)
            ys.append(np.asarray(hists[k][column], dtype=float)[idx] * scale)
        longest = max(ks, key=lambda k: len(hists[k]["events_done"]))
        t_l = np.asarray(hists[longest]["gammadot_t"], dtype=float)
        ev = np.asarray(hists[longest]["events_done"]).astype(int)[
            np.clip(np.searchsorted(t_l, grid, side="right") - 1, 0, len(t_l) - 1)]
        y = np.array(ys)
        return ev, grid, np.zeros_like(grid), y.mean(axis=0), sd(y)
    n_common = min(lengths)
    events = hists[ks[0]]["events_done"][:n_common].astype(int)
    for k in ks:
        if not np.array_equal(hists[k]["events_done"][:n_common].astype(int), events):
            raise WorkflowScriptError(f"realization {k}: history event indices differ from realization {ks[0]}")
    sel = np.nonzero(events % every == 0)[0]
    if sel.size == 0 or sel[-1] != n_common - 1:
        sel = np.append(sel, n_common - 1)  # always show the last state
    t = np.array([hists[k]["gammadot_t"][sel] for k in ks])
    y = np.array([hists[k][column][sel] for k in ks]) * scale
    return events[sel], t.mean(axis=0), sd(t), y.mean(axis=0), sd(y)


def pooled(morph, pop, event, column):
    """One column of the morphology tables of every realization of pop at event, concatenated."""
    parts = [morph[pop][k][event][column] for k in sorted(morph.get(pop, {})) if event in morph[pop][k]]
    return np.concatenate(parts) if parts else np.array([])


def histogram_fractions(values, edges):
    counts, _ = np.histogram(values, bins=edges)
    total = counts.sum()
    return counts / total if total else np.full(len(counts), math.nan)


def ar_edges(max_value, width):
    top = max(2.0 * 1.0 + width, max_value + width)
    n = int(math.ceil((top - 1.0) / width))
    return 1.0 + width * np.arange(n + 1)


def finite_or_none(x):
    x = float(x)
    return x if math.isfinite(x) else None
