#!/usr/bin/env python3
"""The finished part of every Monte Carlo chain of a run, verified by content (sha256), and
the repair of its files' modification times after a `git clone` (docs/workflow.md,
"Committed runs").

A finished segment of a chain `<run>/<variant>/r<k>/` is a progress record
`progress/e<end>.json` (format_version >= 3) whose `inputs` give the sha256 of the
configuration (`config.json`) and of the start snapshot it ran from and whose
`snapshot_sha256` is that of `snapshots/e<end>.h5`. run_segment.py writes the record last,
after the snapshot, so a record is the mark of a finished segment; the chain is finished up
to the last segment whose record matches its files, each link continuing the one before
(from `snapshots/e0000000.h5`).

A segment stopped half-way (a session's end) keeps its state in `work/e<end>/`: its
`segment.json` (which start snapshot and configuration it continues, by sha256), the
`attempts.json` and `events.json` of its attempts, its last intermediate snapshot
`e<n>.h5` and, if the encounter of event n was stopped after a leg, dem-encounter's
checkpoint `ck<n>.json` (in the segment's first event, n = start, that file alone: the start
snapshot is the chain's own). That is the chain's checkpoint if its segment starts where the verified chain
ends; run_segment.py resumes from it on any machine (and checks the snapshot again).

Snakemake 7.21 decides by modification times: a job whose inputs are newer than its outputs
runs again, and a fresh clone (or a copy) gives the files arbitrary times. Without its
.snakemake metadata the other rerun triggers (params, input, code, software-env) do not fire
(there is no record to differ from), so the times are all that matters. `repair_mtimes`
puts the verified files of each chain back in chain order: a file older than the file it was
made from gets that file's time (equal times are "not newer" to Snakemake). Files in order
are not touched, so a local run that never left its folder sees no change.

    chain_state.py files RUN_DIR    the verified files of every chain and its checkpoint, one per line
    chain_state.py stage RUN_DIR    git add those files and git rm --cached the chains' committed
                                    work/ files that are no longer a checkpoint (to commit a piece:
                                    /usr/bin/python3 workflow/scripts/chain_state.py stage results/reference)
    chain_state.py show RUN_DIR     per chain: finished up to which event, its checkpoint, and what
                                    is not verified
"""
import glob
import json
import os
import re
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from wfutil import sha256  # noqa: E402

RECORD_FORMAT = "shearagg-segment-record"
MIN_RECORD_VERSION = 3  # the first with the sha256 of the segment's inputs and output


def _tag(n):
    return f"e{int(n):07d}"


class Chain:
    """The verified finished part of one chain folder."""

    def __init__(self, rdir, bounds=None):
        self.rdir = rdir
        self.config = os.path.join(rdir, "config.json")
        self.links = []  # [(start, end, start snapshot, end snapshot, record)], in chain order
        self.unverified = []  # (path, why) for records that exist but do not continue the chain
        self._hash = {}
        self._verify(bounds)

    def _sha(self, path):
        if path not in self._hash:
            self._hash[path] = sha256(path)
        return self._hash[path]

    def snapshot(self, n):
        return os.path.join(self.rdir, "snapshots", _tag(n) + ".h5")

    def record(self, n):
        return os.path.join(self.rdir, "progress", _tag(n) + ".json")

    def _records(self):
        out = {}
        for p in glob.glob(os.path.join(glob.escape(self.rdir), "progress", "e*.json")):
            m = re.fullmatch(r"e(\d{7})\.json", os.path.basename(p))
            if not m:
                continue
            try:
                with open(p, encoding="utf-8") as f:
                    out[int(m.group(1))] = json.load(f)
            except (OSError, ValueError) as e:
                self.unverified.append((p, f"unreadable: {e}"))
        return out

    def _verify(self, bounds):
        if not os.path.isfile(self.config) or not os.path.isfile(self.snapshot(0)):
            return
        recs = self._records()
        by_start = {}
        for end, r in recs.items():
            by_start.setdefault(r.get("start"), []).append(end)
        cur = 0
        while True:
            ends = [e for e in by_start.get(cur, []) if e > cur]
            if not ends:
                break
            end = min(ends)
            why = self._check(recs[end], cur, end, bounds)
            if why:
                self.unverified.append((self.record(end), why))
                break
            self.links.append((cur, end, self.snapshot(cur), self.snapshot(end), self.record(end)))
            cur = end
        done = {link[1] for link in self.links}
        for end in sorted(recs):
            if end not in done and not any(p == self.record(end) for p, _ in self.unverified):
                self.unverified.append((self.record(end), f"does not continue the chain finished up to event {cur}"))

    def _check(self, r, start, end, bounds):
        """Why the record of segment start -> end does not verify (None if it does)."""
        if r.get("format") != RECORD_FORMAT or not isinstance(r.get("format_version"), int):
            return "not a segment record"
        if r["format_version"] < MIN_RECORD_VERSION:
            return f"format_version {r['format_version']} has no sha256 of its files (needs {MIN_RECORD_VERSION})"
        if r.get("end") != end:
            return f"its 'end' is {r.get('end')}, its name says {end}"
        if bounds is not None and (start not in bounds or end not in bounds
                                   or any(start < b < end for b in bounds)):
            return f"segment {start} -> {end} is not one of this run's segments"
        snap = self.snapshot(end)
        if not os.path.isfile(snap):
            return f"{snap} is missing"
        inp = r.get("inputs") or {}
        if inp.get("config_sha256") != self._sha(self.config):
            return f"it ran with another {self.config}"
        if inp.get("start_snapshot_sha256") != self._sha(self.snapshot(start)):
            return f"it ran from another {self.snapshot(start)}"
        if r.get("snapshot_sha256") != self._sha(snap):
            return f"{snap} is not the snapshot it wrote"
        return None

    def ended(self):
        """The chain_ended entry of the first passed-through segment (run_segment.py: the
        chain reached its end rule), None if the chain has not ended early."""
        for _, _, _, _, rec in self.links:
            try:
                with open(rec, encoding="utf-8") as f:
                    ended = json.load(f).get("chain_ended")
            except (OSError, ValueError, AttributeError):
                continue
            if isinstance(ended, dict):
                return ended
        return None

    def checkpoint(self):
        """(end, files, last event) of the segment stopped half-way after the verified chain:
        its work/e<end>/ folder continues the chain's last verified snapshot with its config
        (segment.json), and files are segment.json, attempts.json and events.json (those
        present) and the last intermediate snapshot; None if there is none."""
        start = self.finished_event
        if not os.path.isfile(self.snapshot(start)):
            return None
        for marker in sorted(glob.glob(os.path.join(glob.escape(self.rdir), "work", "e*", "segment.json"))):
            d = os.path.dirname(marker)
            m = re.fullmatch(r"e(\d{7})", os.path.basename(d))
            try:
                with open(marker, encoding="utf-8") as f:
                    seg = json.load(f)
            except (OSError, ValueError):
                continue
            if not (m and isinstance(seg, dict) and seg.get("start") == start and seg.get("end") == int(m.group(1))
                    and seg.get("config_sha256") == self._sha(self.config)
                    and seg.get("start_snapshot_sha256") == self._sha(self.snapshot(start))):
                continue
            snaps = []
            for p in glob.glob(os.path.join(glob.escape(d), "e*.h5")):
                n = re.fullmatch(r"e(\d{7})\.h5", os.path.basename(p))
                if n and start < int(n.group(1)) <= seg["end"]:
                    snaps.append((int(n.group(1)), p))
            # the last intermediate snapshot; in the segment's first event only dem-encounter's
            # checkpoint of that event's encounter (the start snapshot is the chain's own)
            last, snap = max(snaps) if snaps else (start, None)
            if snap is None and not os.path.isfile(os.path.join(d, f"ck{start:07d}.json")):
                continue  # nothing computed yet: nothing worth keeping
            # and dem-encounter's checkpoint of the event in progress (event `last`), if any
            files = [marker] + [os.path.join(d, x) for x in ("attempts.json", "events.json", f"ck{last:07d}.json")
                                if os.path.isfile(os.path.join(d, x))] + ([snap] if snap else [])
            return seg["end"], files, last
        return None

    @property
    def finished_event(self):
        return self.links[-1][1] if self.links else 0

    def files(self):
        """The verified files in chain order: config, e0, then per segment snapshot and record."""
        if not self.links:
            return []
        out = [self.config, self.snapshot(0)]
        for _, _, _, snap, rec in self.links:
            out += [snap, rec]
        return out

    def repair_mtimes(self):
        """Give every verified file at least the time of the files it was made from; returns
        the files changed. config.json -> e0 (init_population), then config.json and
        e<start> -> e<end> and its record (segment)."""
        changed = []

        def at_least(path, t_ns):
            if os.stat(path).st_mtime_ns < t_ns:
                os.utime(path, ns=(os.stat(path).st_atime_ns, t_ns))
                changed.append(path)

        if not self.links:
            return changed
        t_cfg = os.stat(self.config).st_mtime_ns
        at_least(self.snapshot(0), t_cfg)
        for _, _, start_snap, snap, rec in self.links:
            t_in = max(t_cfg, os.stat(start_snap).st_mtime_ns)
            at_least(snap, t_in)
            at_least(rec, t_in)
        return changed


def chains(run_dir):
    return sorted(os.path.dirname(c) for c in glob.glob(os.path.join(glob.escape(run_dir), "*", "r*", "config.json")))


def _git(*args):
    p = subprocess.run(["git", *args], capture_output=True, text=True)
    if p.returncode != 0:
        raise RuntimeError(f"git {' '.join(args[:2])} ...: {p.stderr.strip()}")
    return p.stdout


def stage(run_dir, files):
    """git add the chains' files (those still there: a running segment may have replaced its
    last snapshot since they were listed), then git rm --cached what git tracks under a
    chain's work/ that is not among them (an older checkpoint, or the folder of a segment
    finished since) or under its snapshots/ and progress/ that no longer exists (the
    passed-through segments removed for a changed end rule). Returns (added, unstaged)."""
    present = [f for f in files if os.path.isfile(f)]
    for f in sorted(set(files) - set(present)):
        print(f"chain_state: {f}: gone since it was listed (a segment still running?), not staged", file=sys.stderr)
    for i in range(0, len(present), 200):
        _git("add", "--", *present[i:i + 200])
    top = _git("rev-parse", "--show-toplevel").strip()
    keep = {os.path.realpath(f) for f in present}
    stale = []
    for rd in chains(run_dir):
        tracked = _git("ls-files", "-z", "--full-name", "--", os.path.join(rd, "work")).split("\0")
        stale += [os.path.join(top, f) for f in tracked if f and os.path.realpath(os.path.join(top, f)) not in keep]
        # segment files that are gone: the passed-through segments the workflow removed when
        # the end rule changed (docs/workflow.md "Chain ends")
        for sub in ("snapshots", "progress"):
            tracked = _git("ls-files", "-z", "--full-name", "--", os.path.join(rd, sub)).split("\0")
            stale += [os.path.join(top, f) for f in tracked if f and not os.path.exists(os.path.join(top, f))]
    for i in range(0, len(stale), 200):
        _git("rm", "--cached", "-q", "--", *stale[i:i + 200])
    return present, stale


def main(argv):
    if len(argv) != 3 or argv[1] not in ("files", "stage", "show") or not os.path.isdir(argv[2]):
        print(__doc__.strip(), file=sys.stderr)
        return 2
    listed = []
    for rd in chains(argv[2]):
        c = Chain(rd)
        cp = c.checkpoint()
        if argv[1] in ("files", "stage"):
            listed += c.files() + (cp[1] if cp else [])
        else:
            ended = c.ended()
            print(f"{rd}: finished up to event {c.finished_event} ({len(c.links)} segments verified)"
                  + (f"; the chain ended at event {ended['at_event']} (gammadot t {ended['gammadot_t']:.6g} >= "
                     f"end_gammadot_t {ended['end_gammadot_t']:g}), the segments after it copy its snapshot"
                     if ended else "")
                  + (f"; segment {c.finished_event} -> {cp[0]} has a checkpoint in work/ at event {cp[2]} "
                     + (f"(events {c.finished_event}-{cp[2] - 1} done)" if cp[2] > c.finished_event
                        else "(its first event's encounter checkpointed)")
                     if cp else ""))
        for path, why in c.unverified:
            print(f"chain_state: {path}: not verified: {why}", file=sys.stderr)
    if argv[1] == "files":
        for f in listed:
            print(f)
    elif argv[1] == "stage":
        try:
            added, stale = stage(argv[2], listed)
        except (OSError, RuntimeError) as e:
            print(f"chain_state: {e}", file=sys.stderr)
            return 1
        print(f"chain_state: staged {len(added)} file(s)" + (f", unstaged {len(stale)} old work/ file(s)" if stale else ""))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
