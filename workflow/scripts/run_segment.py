#!/usr/bin/env python3
"""Run one segment of the Monte Carlo chain: events [start, end) of one realization.

Every event is three calls of the shearagg executables (docs/model.md section 2 and 5):
    mc-schedule       --config C --snapshot S_n --out work/ev_n.json
    dem-encounter     --config C --snapshot S_n --event ev_n.json --out work/enc_n.h5
    population-update --config C --snapshot S_n --event ev_n.json --encounter enc_n.h5 --out work/e_{n+1}.h5
Every file is written atomically by the tools (temp + rename), so an intermediate
snapshot in work/ is always complete: a segment that was interrupted resumes from
its last intermediate snapshot (after checking that it continues the segment's start
snapshot with the same configuration). An attempt runs copies of the tools in work/bin,
so replacing the binaries while it runs does not change its later events; each attempt
records the sha256 of the binaries it ran, so a segment resumed with other binaries (a
rebuild, or a fresh machine continuing a committed work folder) names the code of each
of its event ranges.
The random stream of event n depends only on (seed, n), so a resumed segment gives
exactly the uninterrupted result.

A chain ends (docs/workflow.md "Chain ends") when the snapshot a segment starts from is at
or after event --end-min-events and its gammadot t has reached --end-gammadot-t: the segment
then runs no event, copies that snapshot onto --out and writes a record whose
"chain_ended" says where and why (so does every later segment, from the copy).

On success the last snapshot is moved onto --out and a progress record (JSON) is
written; the per-event files are moved to --keep-dir (if given) or deleted. On
failure everything in work/ is kept for debugging.

Every attempt at the segment (a first run, and each resume after an interruption, a
failure or a hard kill) is recorded in work/attempts.json as it goes (rewritten after each
event), so the progress record lists all of them: the events each contributed, their
outcomes, wall and DEM times, and how the attempt ended (finished, interrupted,
terminated, failed, or killed = it ended without a word; its wall time then runs to its
last finished event).
"""
import argparse
import glob
import json
import math
import os
import re
import resource
import shutil
import signal
import subprocess
import sys
import time
from collections import Counter
from datetime import datetime, timezone

from wfutil import WorkflowScriptError, atomic_path, read_snapshot, sha256, write_json

PROG = "run_segment"
TOOLS = ("mc-schedule", "dem-encounter", "population-update")
# 2: with "attempts"; 3: with the sha256 of its files; 4: each attempt with the sha256 of its binaries
RECORD_FORMAT, RECORD_VERSION = "shearagg-segment-record", 4


class Terminated(Exception):
    """SIGTERM (a cluster's time limit, Snakemake stopping its jobs)."""


def _on_sigterm(signum, frame):
    raise Terminated()


def now_iso():
    return datetime.now(timezone.utc).isoformat(timespec="seconds")


class Segment:
    def __init__(self, a):
        self.a = a
        self.log = open(a.log, "a", encoding="utf-8")
        self.bin = a.bin_dir
        self.attempts = None  # the attempts of this segment (work/attempts.json), once work/ is known
        self.exe = {}  # the copies of the tools in work/bin that the segment runs (freeze_tools)
        self.src = {}  # where they were copied from
        self.t_attempt = time.monotonic()
        self.last_returncode, self.last_stderr = None, ""  # of the last tool run (run)

    def say(self, msg, console=False):
        line = f"[{now_iso()}] {msg}"
        self.log.write(line + "\n")
        self.log.flush()
        if console:
            print(f"shearagg {self.a.label}: {msg}", flush=True)

    def tool(self, name):
        return os.path.join(self.bin, name) if self.bin else name

    def tool_path(self, name):
        path = shutil.which(self.tool(name))
        if path is None:
            raise WorkflowScriptError(
                f"cannot find {self.tool(name)} (set bin_dir in the workflow config to the folder "
                "of the shearagg executables, e.g. build/tools)")
        return os.path.realpath(path)

    def tools_sha256(self):
        """The identity of the code that computes the segment: the sha256 of each tool it runs."""
        return {name: sha256(self.tool_path(name)) for name in TOOLS}

    def freeze_tools(self, want):
        """Copy the tools into work/bin and run those copies: a rebuild or a new copy into
        bin_dir while the attempt runs does not change the code of its later events (the
        next attempt runs the new binaries and records them, start_state)."""
        d = os.path.join(self.a.work, "bin")
        if os.path.isdir(d):
            shutil.rmtree(d)
        os.makedirs(d)
        for name in TOOLS:
            src = self.tool_path(name)
            dst = os.path.join(d, name)
            shutil.copy2(src, dst)
            if sha256(dst) != want[name]:
                raise WorkflowScriptError(f"{src} changed while it was being copied to {dst}; run again")
            self.src[name], self.exe[name] = src, dst

    def tools_record(self):
        """The binaries of the attempt that finished the segment: the resolved path they were
        copied from, the sha256 and the --version line of each tool (docs/workflow.md, the
        progress record; every attempt's sha256 are in its entry of 'attempts')."""
        out = {}
        for name in TOOLS:
            exe = self.exe[name]
            r = subprocess.run([exe, "--version"], capture_output=True, text=True, timeout=60)
            # the copy's hash, checked against segment.json's when it was made (freeze_tools)
            out[name] = {"path": self.src[name], "sha256": self.ident["tools_sha256"][name],
                         "version": (r.stdout.strip().splitlines() or [""])[0]}
        return out

    def run(self, name, args, event, stderr_path=None):
        cmd = [self.exe.get(name, self.tool(name))] + args
        t0 = time.monotonic()
        r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
        try:
            if stderr_path:
                with open(stderr_path, "w", encoding="utf-8") as err:
                    p = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=err, text=True)
                with open(stderr_path, encoding="utf-8", errors="replace") as err:
                    errtext = err.read()
            else:
                p = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
                errtext = p.stderr
        except FileNotFoundError:
            raise WorkflowScriptError(
                f"cannot run {cmd[0]}: not found (set bin_dir in the workflow config to the folder "
                "of the shearagg executables, e.g. build/tools)") from None
        self.last_returncode, self.last_stderr = p.returncode, errtext
        if p.returncode != 0:
            tail = errtext.strip().splitlines()[-5:]
            raise WorkflowScriptError(
                f"{name} failed at event {event} with exit code {p.returncode}: " + " | ".join(tail)
                + f" (command: {' '.join(cmd)}; per-event files kept in {self.a.work})")
        r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
        # CPU time of the tool (user + system): the cost independent of the machine's load
        self.last_cpu = (r1.ru_utime - r0.ru_utime) + (r1.ru_stime - r0.ru_stime)
        return time.monotonic() - t0

    def dem_model(self):
        """dem.model of the run configuration (the schema's default: stokesian)."""
        try:
            with open(self.a.config, encoding="utf-8") as f:
                cfg = json.load(f)
        except (OSError, ValueError) as e:
            raise WorkflowScriptError(f"cannot read {self.a.config}: {e}") from None
        dem = cfg.get("dem") if isinstance(cfg, dict) else None
        return dem.get("model", "stokesian") if isinstance(dem, dict) else "stokesian"

    # -- resume ---------------------------------------------------------------
    def start_state(self):
        """(event, path) to continue from: the start snapshot or a valid intermediate one."""
        a = self.a
        start = read_snapshot(a.snapshot)
        if int(start["attrs"]["next_event"]) != a.start:
            raise WorkflowScriptError(
                f"{a.snapshot}: attribute next_event = {start['attrs']['next_event']}, expected {a.start}")
        self.digest = start["attrs"]["config_digest"]
        self.n0 = int(start["attrs"]["n0"])
        marker = os.path.join(a.work, "segment.json")
        # The per-event snapshots in work/ continue the segment only if the same inputs made
        # them. They may come from other binaries than this attempt's (a rebuild; a fresh
        # machine continuing a committed work folder): each attempt records the sha256 of the
        # binaries it ran, so the record names the code of every event (docs/workflow.md,
        # "Segments, resume, nothing half-written").
        ident = {"start": a.start, "end": a.end, "start_snapshot_sha256": sha256(a.snapshot),
                 "config_sha256": sha256(a.config), "tools_sha256": self.tools_sha256()}
        self.earlier_tools = None  # the binaries of the earlier attempts, from their segment.json
        if os.path.isdir(a.work):
            why, self.earlier_tools = self.foreign_work(marker, ident)
            if why:
                self.say(f"discarding {a.work}: {why}; the segment starts again from {a.snapshot}", console=True)
                shutil.rmtree(a.work)
        os.makedirs(a.work, exist_ok=True)
        # a killed tool's temporary file, and a snapshot whose event had no recorded cost yet
        # (main: that event runs again)
        for tmp in glob.glob(os.path.join(a.work, ".*.tmp*")) + glob.glob(os.path.join(a.work, "pending-e*.h5")):
            os.remove(tmp)
        # The earlier attempts get the binaries of the segment.json they ran under, saved
        # before segment.json names this attempt's (a stop in between must not credit these
        # binaries with their events).
        self.load_attempts(self.earlier_tools)
        self.save_attempts()
        write_json(marker, ident)
        self.freeze_tools(ident["tools_sha256"])
        self.ident = ident
        self.load_events(a.start)
        best = (a.start, a.snapshot)
        t_start = list(start["history"]["time"])
        for path in glob.glob(os.path.join(a.work, "e*.h5")):
            m = re.fullmatch(r"e(\d+)\.h5", os.path.basename(path))
            if not m:
                continue
            n = int(m.group(1))
            if not (a.start < n <= a.end) or n <= best[0]:
                continue
            try:
                s = read_snapshot(path)
            except WorkflowScriptError as e:
                self.say(f"ignoring {path}: {e}")
                continue
            ok = (int(s["attrs"]["next_event"]) == n and s["attrs"]["config_digest"] == self.digest
                  and list(s["history"]["time"][: len(t_start)]) == t_start)
            if ok:
                best = (n, path)
            else:
                self.say(f"ignoring {path}: it does not continue {a.snapshot}")
        return best

    @staticmethod
    def foreign_work(marker, ident):
        """(why, tools): why the work folder whose segment.json is `marker` cannot be resumed
        with `ident` ('' if it can), and the sha256 of the binaries its last attempt ran."""
        try:
            with open(marker, encoding="utf-8") as f:
                old = json.load(f)
        except (OSError, ValueError):
            return "it has no readable segment.json", None
        if not isinstance(old, dict):
            return "its segment.json is not an object", None
        if any(old.get(k) != ident[k] for k in ident if k != "tools_sha256"):
            return "it belongs to another start snapshot or configuration", None
        was = old.get("tools_sha256")
        if not isinstance(was, dict) or sorted(was) != sorted(TOOLS):
            return "its events were computed by binaries that were not recorded (an older run_segment.py)", None
        return "", was

    # -- attempts -------------------------------------------------------------
    def attempts_path(self):
        return os.path.join(self.a.work, "attempts.json")

    def _read_work_list(self, path, what):
        """A JSON list kept in the work folder; [] when absent, and [] with a word when
        unreadable (`what` is lost, nothing else)."""
        try:
            with open(path, encoding="utf-8") as f:
                items = json.load(f)
            if not isinstance(items, list):
                raise ValueError("not a list")
            return items
        except FileNotFoundError:
            return []
        except (OSError, ValueError) as e:
            self.say(f"ignoring {path}: {e} ({what} are lost)")
            return []

    def load_attempts(self, earlier_tools):
        """The earlier attempts at this segment (kept in its work folder); one that is still
        'running' ended without a word (kill -9, power cut): it was killed. An attempt made
        before the attempts carried their binaries ran those of the folder's segment.json
        (one set per segment then)."""
        att = self._read_work_list(self.attempts_path(), "the earlier attempts' times")
        for t in att:
            if t.get("status") == "running":
                t["status"] = "killed"
            if not isinstance(t.get("tools_sha256"), dict):
                t["tools_sha256"] = earlier_tools
        self.attempts = att

    # -- per-event costs --------------------------------------------------------
    def events_path(self):
        return os.path.join(self.a.work, "events.json")

    def load_events(self, upto):
        """Per-event costs of the earlier attempts (work/events.json), kept for the events
        before `upto` (those the resumed attempt does not run again)."""
        ev = self._read_work_list(self.events_path(), "the earlier events' costs")
        self.events = [e for e in ev if isinstance(e, dict) and self.a.start <= e.get("event", -1) < upto]

    def add_event(self, entry):
        self.events = [e for e in self.events if e["event"] != entry["event"]] + [entry]
        try:
            write_json(self.events_path(), self.events)
        except OSError as e:  # the event is not done without its cost (main: it runs again)
            raise WorkflowScriptError(f"cannot write {self.events_path()}: {e}") from None

    def begin_attempt(self, n):
        self.attempts.append({"attempt": len(self.attempts) + 1, "status": "running", "from_event": n,
                              "to_event": n, "wall_s": 0.0, "dem_wall_s": 0.0, "started": now_iso(),
                              "ended": now_iso(), "tools_sha256": dict(self.ident["tools_sha256"])})
        self.save_attempts()

    def update_attempt(self, status=None, to_event=None, dem_wall=None, message=None):
        if not self.attempts:
            return
        t = self.attempts[-1]
        t["wall_s"] = time.monotonic() - self.t_attempt
        t["ended"] = now_iso()
        if to_event is not None:
            t["to_event"] = to_event
        if dem_wall is not None:
            t["dem_wall_s"] = dem_wall
        if status is not None:
            t["status"] = status
        if message is not None:
            t["message"] = message
        self.save_attempts()

    def save_attempts(self):
        if not os.path.isdir(self.a.work):  # finished and cleaned: nothing to keep
            return
        try:
            write_json(self.attempts_path(), self.attempts)
        except OSError as e:  # the record of the times is not worth failing the segment for
            self.say(f"cannot write {self.attempts_path()}: {e}")

    def attempts_record(self, outcome_rows):
        """The attempts as the progress record lists them: attempt i contributed the events
        from its start to the next attempt's start (the event it resumed from), and their
        outcomes are those of the final history (outcome_rows[e - start] for event e)."""
        a = self.a
        out = []
        for i, t in enumerate(self.attempts):
            lo = int(t["from_event"])
            hi = int(self.attempts[i + 1]["from_event"]) if i + 1 < len(self.attempts) else a.end
            hi = max(lo, hi)
            rec = {k: t[k] for k in ("attempt", "status", "wall_s", "dem_wall_s", "started", "ended")}
            rec["events"] = [lo, hi]
            rec["tools_sha256"] = t.get("tools_sha256")  # the binaries that computed these events
            rec["outcomes"] = dict(Counter(outcome_rows[lo - a.start:hi - a.start]))
            if "message" in t:
                rec["message"] = t["message"]
            out.append(rec)
        return out

    # -- main loop ------------------------------------------------------------
    def ended_chain(self):
        """(event, gammadot t, snapshot) where the chain ended by the end rule, if the segment's
        start snapshot is that end or a copy of it; None if the segment has events to run."""
        a = self.a
        if a.end_gammadot_t is None:
            return None
        s = read_snapshot(a.snapshot)
        n = int(s["attrs"]["next_event"])
        gt = float(s["attrs"]["time"]) * float(s["attrs"]["shear_rate"])
        if n <= a.start and n >= a.end_min_events and gt >= a.end_gammadot_t:
            return n, gt, s
        return None

    def pass_through(self, ended):
        """The segment of a chain that has ended: the start snapshot copied onto --out, and a
        record of the same format whose chain_ended names the event and the rule."""
        a = self.a
        n, gt, s = ended
        started = now_iso()
        if os.path.isdir(a.work):
            self.say(f"discarding {a.work}: the chain ended at event {n} (gammadot t {gt:.6g} >= {a.end_gammadot_t:g}, "
                     f"events >= {a.end_min_events})", console=True)
            shutil.rmtree(a.work)
        sizes = s["sizes"]
        digest = sha256(a.snapshot)
        record = {
            "format": RECORD_FORMAT, "format_version": RECORD_VERSION,
            "run": a.label, "start": a.start, "end": a.end, "total_events": a.total,
            "chain_ended": {"at_event": n, "gammadot_t": gt, "end_gammadot_t": a.end_gammadot_t,
                            "end_min_events": a.end_min_events},
            "resumed_from_event": None, "events_this_attempt": 0,
            "time_s": s["attrs"]["time"], "gammadot_t": gt,
            "n_aggregates": int(len(sizes)), "largest_P": int(sizes.max()),
            "mean_P": float(sizes.mean()), "n_particles": int(sizes.sum()), "n_doublings": int(s["attrs"]["n_doublings"]),
            "outcomes": {}, "wall_s": 0.0, "dem_wall_s": 0.0, "attempts": [],
            "wall_s_this_attempt": 0.0, "dem_wall_s_this_attempt": 0.0,
            "started": started, "started_this_attempt": started, "finished": now_iso(),
            "seed": int(s["attrs"]["seed"]), "population": s["attrs"]["population"],
            "inputs": {"config_sha256": sha256(a.config), "start_snapshot_sha256": digest},
            "snapshot_sha256": digest, "tools": {}, "tools_same_for_all_events": True,
            "event_costs": [], "event_costs_columns": ["event", "size_i", "size_j", "outcome", "dem_wall_s",
                                                      "dem_cpu_s", "wall_s"],
            "encounters_resumed": [],
        }
        with atomic_path(a.out) as tmp:
            shutil.copyfile(a.snapshot, tmp)
        write_json(a.progress, record)
        self.say(f"the chain ended at event {n}: gammadot t {gt:.6g} >= end_gammadot_t {a.end_gammadot_t:g} (and "
                 f"events >= {a.end_min_events}); segment {a.start} -> {a.end} copies its snapshot, no event run",
                 console=True)

    def main(self):
        a = self.a
        ended = self.ended_chain()
        if ended:
            return self.pass_through(ended)
        t0 = time.monotonic()
        started = now_iso()
        n, cur = self.start_state()
        # dem-encounter's checkpoint of the event in progress (stokesian model: work/ck<n>.json,
        # docs/dem.md "Legs and checkpoints"): only the one of event n can continue
        stokesian = self.dem_model() == "stokesian"
        for old in glob.glob(os.path.join(a.work, "ck*.json")):
            if os.path.basename(old) != f"ck{n:07d}.json":
                os.remove(old)
        self.load_events(n)
        self.begin_attempt(n)
        resumed = n if n != a.start else None
        self.say(f"segment events {a.start} -> {a.end} (of {a.total}); "
                 + (f"resuming from intermediate snapshot at event {n}" if resumed else "starting"),
                 console=bool(resumed))
        if resumed:
            changed = sorted({name for t in self.attempts[:-1] if int(t["from_event"]) < n
                              for name in TOOLS if (t["tools_sha256"] or {}).get(name) != self.ident["tools_sha256"][name]})
            if changed:
                self.say(f"events {a.start}-{n - 1} were computed by other binaries than this attempt's (changed: "
                         f"{', '.join(changed)}); events {n}-{a.end - 1} are computed by these, and the record names "
                         "the binaries of every attempt", console=True)
        keep = bool(a.keep_dir)
        outcomes = Counter()
        dem_wall = 0.0
        while n < a.end:
            ev = os.path.join(a.work, f"ev{n:07d}.json")
            enc = os.path.join(a.work, f"enc{n:07d}.h5")
            demlog = os.path.join(a.work, f"dem{n:07d}.log")
            nxt = os.path.join(a.work, f"e{n + 1:07d}.h5")
            # population-update writes the next snapshot under a name that resume does not look
            # at; it becomes e<n+1>.h5 only after the event's cost is in events.json, so a stop
            # at any point leaves either the event done with its cost or the event to run again.
            pending = os.path.join(a.work, f"pending-e{n + 1:07d}.h5")
            t_ev = time.monotonic()
            self.run("mc-schedule", ["--config", a.config, "--snapshot", cur, "--out", ev], n)
            with open(ev, encoding="utf-8") as f:
                pair_sizes = [int(x) for x in json.load(f)["sizes"]]
            ckpath = os.path.join(a.work, f"ck{n:07d}.json")
            ck = ["--checkpoint", ckpath, "--checkpoint-every", repr(a.checkpoint_every)] if stokesian else []
            # An encounter continued from a checkpoint was begun by an earlier attempt (the
            # last one before this): the record says which, so its first legs' binaries are known.
            resumed_enc = None
            if stokesian and os.path.isfile(ckpath):
                try:
                    with open(ckpath, encoding="utf-8") as f:
                        t_ck = float(json.load(f)["t"])
                except (OSError, ValueError, KeyError, TypeError):
                    t_ck = None  # dem-encounter itself refuses a bad file, naming it
                # the earlier attempts that were in this event when they ended
                begun = [t["attempt"] for t in self.attempts[:-1] if int(t.get("to_event", -1)) == n]
                if t_ck is not None:
                    resumed_enc = {"from_gammadot_t": t_ck, "begun_by_attempts": begun}
            dem_args = ["--config", a.config, "--snapshot", cur, "--event", ev, "--out", enc] + ck
            try:
                dt = self.run("dem-encounter", dem_args, n, stderr_path=demlog)
            except WorkflowScriptError:
                # A checkpoint that dem-encounter refuses as another encounter's (exit 6 naming
                # it: e.g. the event file differs after a change of mc-schedule) would stop every
                # retry: it is removed and the encounter run from its start.
                if not (ck and self.last_returncode == 6 and f"{ckpath}: " in self.last_stderr
                        and os.path.isfile(ckpath)):
                    raise
                self.say(f"event {n}: dem-encounter refused {ckpath} ("
                         + self.last_stderr.strip().splitlines()[-1] + "); removed, the encounter starts again",
                         console=True)
                os.remove(ckpath)
                resumed_enc = None
                dt = self.run("dem-encounter", dem_args, n, stderr_path=demlog)
            dem_wall += dt
            dem_cpu = self.last_cpu
            self.run("population-update", ["--config", a.config, "--snapshot", cur, "--event", ev,
                                           "--encounter", enc, "--out", pending], n)
            s = read_snapshot(pending)
            outcome = s["history"]["outcome"][-1]
            outcomes[outcome] += 1
            entry = {"event": n, "sizes": pair_sizes, "outcome": outcome, "dem_wall_s": round(dt, 3),
                     "dem_cpu_s": round(dem_cpu, 3), "wall_s": round(time.monotonic() - t_ev, 3)}
            if resumed_enc:
                entry["encounter_resumed"] = resumed_enc
            self.add_event(entry)
            self.say(f"event {n}: pair {pair_sizes[0]}+{pair_sizes[1]}, {outcome}, N_a = {len(s['sizes'])}, largest P = {int(s['sizes'].max())}, "
                     f"gammadot*t = {s['attrs']['time'] * s['attrs']['shear_rate']:.6g}, DEM {dt:.2f} s (CPU {dem_cpu:.2f} s)")
            os.replace(pending, nxt)
            if not keep:
                for p in (ev, enc, demlog):
                    os.remove(p)
                if cur != a.snapshot:
                    os.remove(cur)
            cur, n = nxt, n + 1
            self.update_attempt(to_event=n, dem_wall=dem_wall)
        final = read_snapshot(cur)
        self.check(final)
        self.update_attempt(status="finished", to_event=n, dem_wall=dem_wall)
        # Outcomes of every event of the segment, whichever attempt ran it: the final history
        # (row 0 is the initial state, row e + 1 event e).
        rows = list(final["history"]["outcome"][a.start + 1:a.end + 1])
        attempts = self.attempts_record(rows)
        nd = int(final["attrs"]["n_doublings"])
        sizes = final["sizes"]
        wall = time.monotonic() - t0
        gt = final["attrs"]["time"] * final["attrs"]["shear_rate"]
        record = {
            "format": RECORD_FORMAT, "format_version": RECORD_VERSION,
            "run": a.label, "start": a.start, "end": a.end, "total_events": a.total,
            "resumed_from_event": resumed, "events_this_attempt": a.end - (resumed or a.start),
            "time_s": final["attrs"]["time"], "gammadot_t": gt,
            "n_aggregates": int(len(sizes)), "largest_P": int(sizes.max()),
            "mean_P": float(sizes.mean()), "n_particles": int(sizes.sum()), "n_doublings": nd,
            # all attempts: the segment's outcomes, and the sums of their wall and DEM times
            "outcomes": dict(Counter(rows)), "wall_s": sum(t["wall_s"] for t in attempts),
            "dem_wall_s": sum(t["dem_wall_s"] for t in attempts), "attempts": attempts,
            "wall_s_this_attempt": wall, "dem_wall_s_this_attempt": dem_wall,
            "started": attempts[0]["started"], "started_this_attempt": started, "finished": now_iso(),
            "seed": int(final["attrs"]["seed"]), "population": final["attrs"]["population"],
            # what the segment ran from and what it wrote: a committed run is verified by these
            # (workflow/scripts/chain_state.py, docs/workflow.md "Committed runs")
            "inputs": {"config_sha256": self.ident["config_sha256"],
                       "start_snapshot_sha256": self.ident["start_snapshot_sha256"]},
            "snapshot_sha256": sha256(cur),
            # the binaries of the attempt that finished the segment; each attempt's are in its
            # entry of "attempts", and this says whether all events came from the same ones
            "tools": self.tools_record(),
            "tools_same_for_all_events": all(
                t["tools_sha256"] == self.ident["tools_sha256"] for t in attempts
                if t["events"][1] > t["events"][0] or any(t["attempt"] in e.get("encounter_resumed", {}).get(
                    "begun_by_attempts", []) for e in self.events)),
            # every event's pair sizes P_i, P_j, outcome and cost (s): the wall time per event class
            # (dem_cpu_s: user + system CPU time of dem-encounter; null for an event run before
            # this column existed)
            "event_costs": [[e["event"], e["sizes"][0], e["sizes"][1], e["outcome"], e["dem_wall_s"],
                             e.get("dem_cpu_s"), e["wall_s"]] for e in sorted(self.events, key=lambda e: e["event"])],
            "event_costs_columns": ["event", "size_i", "size_j", "outcome", "dem_wall_s", "dem_cpu_s", "wall_s"],
            # events whose encounter continued from dem-encounter's checkpoint: from which
            # time, and the earlier attempts (with their binaries, "attempts") that were in it
            # when they ended; its dem times above are those of the continuation only
            "encounters_resumed": [dict(e["encounter_resumed"], event=e["event"]) for e in
                                   sorted(self.events, key=lambda e: e["event"]) if e.get("encounter_resumed")],
        }
        if Counter(rows) != outcomes + Counter(r for t in attempts[:-1] for r in
                                                rows[t["events"][0] - a.start:t["events"][1] - a.start]):
            raise WorkflowScriptError("the outcomes of this attempt differ from the final history's")
        if cur == a.snapshot:  # empty segment cannot happen (start < end), but stay safe
            raise WorkflowScriptError("empty segment")
        # Copy (temp + rename) rather than move: if this process dies before the work
        # folder is cleaned, a restart still finds the segment's last snapshot in work/.
        # The record is written last: it marks the segment as finished (a snapshot without
        # its record is not, and its segment runs again).
        with atomic_path(a.out) as tmp:
            shutil.copyfile(cur, tmp)
        write_json(a.progress, record)
        shutil.rmtree(os.path.join(a.work, "bin"), ignore_errors=True)  # the copies of the tools
        if keep:
            if os.path.isdir(a.keep_dir):
                shutil.rmtree(a.keep_dir)
            os.makedirs(os.path.dirname(a.keep_dir), exist_ok=True)
            os.replace(a.work, a.keep_dir)
        else:
            shutil.rmtree(a.work)
        try:
            os.rmdir(os.path.dirname(os.path.abspath(a.work)))  # the realization's work/ if now empty
        except OSError:
            pass
        self.say(f"events {a.end}/{a.total} done, gammadot*t = {gt:.6g} (t = {final['attrs']['time']:.6g} s), "
                 f"largest aggregate P = {int(sizes.max())}, N_a = {len(sizes)}, <P> = {sizes.mean():.3g}, "
                 f"doublings {nd}, segment wall {wall:.1f} s", console=True)

    def check(self, s):
        a = self.a
        if int(s["attrs"]["next_event"]) != a.end:
            raise WorkflowScriptError(f"final snapshot has next_event {s['attrs']['next_event']}, expected {a.end}")
        expected = self.n0 * 2 ** int(s["attrs"]["n_doublings"])
        if int(s["sizes"].sum()) != expected:
            raise WorkflowScriptError(
                f"particle count {int(s['sizes'].sum())} != N0 * 2^doublings = {expected}")
        if int(s["history"]["event_index"][-1]) != a.end - 1:
            raise WorkflowScriptError("the last history row is not event end - 1")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--bin-dir", default="", help="folder of the shearagg executables (default: PATH)")
    ap.add_argument("--config", required=True, help="run configuration (JSON)")
    ap.add_argument("--snapshot", required=True, help="snapshot at event --start")
    ap.add_argument("--start", type=int, required=True)
    ap.add_argument("--end", type=int, required=True)
    ap.add_argument("--out", required=True, help="snapshot at event --end to write (<rdir>/snapshots/e<end>.h5)")
    ap.add_argument("--progress", required=True, help="progress record (JSON) to write")
    ap.add_argument("--log", required=True)
    ap.add_argument("--work", default=None, help="folder for the per-event files (default <rdir>/work/e<end>)")
    ap.add_argument("--keep-dir", default=None,
                    help="move the per-event files here on success (default: <rdir>/encounters/e<start>-e<end> "
                         "if SHEARAGG_KEEP_ENCOUNTERS=1, else delete them)")
    ap.add_argument("--checkpoint-every", type=float, default=600.0,
                    help="wall seconds between dem-encounter's checkpoints of a long encounter (stokesian model; "
                         "default 600)")
    ap.add_argument("--total", type=int, default=None, help="events of the whole run (progress only; "
                    "default SHEARAGG_TOTAL_EVENTS)")
    ap.add_argument("--end-gammadot-t", type=float, default=None,
                    help="the chain ends once its gammadot t has reached this (default: SHEARAGG_CHAIN_END; none)")
    ap.add_argument("--end-min-events", type=int, default=None,
                    help="no chain end before this event (default: SHEARAGG_CHAIN_END, else 0)")
    ap.add_argument("--label", default=None, help="run label for messages (default '<run> <pop> r<k>' from the path)")
    a = ap.parse_args()
    rd = os.path.dirname(os.path.dirname(os.path.abspath(a.out)))
    if a.work is None:
        a.work = os.path.join(rd, "work", f"e{a.end:07d}")
    if a.keep_dir is None:
        keep = os.environ.get("SHEARAGG_KEEP_ENCOUNTERS", "0") == "1"
        a.keep_dir = os.path.join(rd, "encounters", f"e{a.start:07d}-e{a.end:07d}") if keep else ""
    if a.total is None:  # "n", or "variant=n,..." when the variants run for different lengths
        total = os.environ.get("SHEARAGG_TOTAL_EVENTS", str(a.end))
        if "=" in total:
            per = dict(w.rsplit("=", 1) for w in total.split(","))
            total = per.get(os.path.basename(os.path.dirname(rd)), str(a.end))
        a.total = int(total)
    if a.end_gammadot_t is None:  # "none", "G@E", or "variant=G@E,..." (common.smk)
        rule = os.environ.get("SHEARAGG_CHAIN_END", "none")
        if "=" in rule:
            rule = dict(w.rsplit("=", 1) for w in rule.split(",")).get(os.path.basename(os.path.dirname(rd)), "none")
        if rule != "none":
            g, _, e = rule.partition("@")
            try:
                a.end_gammadot_t = float(g)
                if a.end_min_events is None:
                    a.end_min_events = int(e or 0)
            except ValueError:
                print(f"{PROG}: SHEARAGG_CHAIN_END: '{rule}' is not G@E", file=sys.stderr)
                return 2
    if a.end_min_events is None:
        a.end_min_events = 0
    if a.end_gammadot_t is not None and not (math.isfinite(a.end_gammadot_t) and a.end_gammadot_t > 0):
        print(f"{PROG}: --end-gammadot-t {a.end_gammadot_t} must be a positive number", file=sys.stderr)
        return 2
    if a.label is None:
        parts = rd.split(os.sep)
        a.label = " ".join(parts[-3:]) if len(parts) >= 3 else rd
    if not 0 <= a.start < a.end:
        print(f"{PROG}: --start {a.start} must be >= 0 and < --end {a.end}", file=sys.stderr)
        return 2
    os.makedirs(os.path.dirname(os.path.abspath(a.log)), exist_ok=True)
    seg = Segment(a)
    signal.signal(signal.SIGTERM, _on_sigterm)
    try:
        seg.main()
    except WorkflowScriptError as e:
        seg.update_attempt(status="failed", message=str(e))
        seg.say(f"FAILED: {e}")
        print(f"{PROG}: {a.label} events {a.start}-{a.end}: {e}", file=sys.stderr)
        return 1
    except (KeyboardInterrupt, Terminated) as e:
        how = "terminated" if isinstance(e, Terminated) else "interrupted"
        seg.update_attempt(status=how)
        seg.say(f"{how}; {a.work} is kept, a restart resumes from its last snapshot")
        print(f"{PROG}: {a.label} events {a.start}-{a.end}: {how}", file=sys.stderr)
        return 130 if how == "interrupted" else 143
    return 0


if __name__ == "__main__":
    sys.exit(main())
