#!/usr/bin/env python3
"""Tests of the Snakemake workflow (registered with CTest by tests/workflow/CMakeLists.txt).

    test_workflow.py CHECK --source SRC --bin TOOLS --work DIR
CHECK is one of
  dryrun   dry runs of config/quick.yaml (the embedded default), config/reference.yaml and the
           SLURM profile; the reference run's config resolves to docs/model.md table 1
  lint     snakemake --lint reports nothing
  schema   bad configs are rejected at start with a message naming the file and the key
  e2e      tiny end-to-end run with the ballistic resolver (tiny_ballistic.yaml)
  e2e-dem  the same with the Stokesian DEM for a few events (tiny_dem.yaml)
  resume   a run interrupted twice in mid-segment (SIGINT, then SIGKILL) and restarted (the second
           time with tools/dev.sh's run command, which must get past the stale lock) ends with
           exactly the result of an uninterrupted run; finished segments are not recomputed
  clone    a run stopped by SIGTERM, committed to a scratch git repository and cloned (fresh
           modification times, no .snakemake) continues without redoing its finished segments
  chain-end tiny_chain_end.yaml: chains end where gammadot t reaches end_gammadot_t (after
           end_min_events), the same as the run without the rule up to there; copies after; a
           raised rule continues them
  variants tiny_variants.yaml (A, and B at 5 and 10 1/s): complete outputs for every variant, the
           B variants share seeds and events, their times scale with 1/gammadot
  slurm    tiny_slurm.yaml run locally and through the SLURM profile on a one-node SLURM
           (tools/slurm-local.sh; root): every snapshot, table, fit and summary identical
Exit 0 = pass, 1 = fail, 77 = skipped.
"""
import argparse
import csv
import glob
import hashlib
import json
import math
import os
import re
import shutil
import signal
import subprocess
import sys
import time

import h5py
import numpy as np
import yaml

SKIP = 77
SNAKEMAKE = shutil.which("snakemake", path="/usr/bin:" + os.environ.get("PATH", "")) or "snakemake"
PY = "/usr/bin/python3" if os.path.exists("/usr/bin/python3") else sys.executable
HERE = os.path.dirname(os.path.abspath(__file__))


class Fail(Exception):
    pass


def check(cond, msg):
    if not cond:
        raise Fail(msg)


class Ctx:
    def __init__(self, a):
        self.src = os.path.abspath(a.source)
        self.bin = os.path.abspath(a.bin)
        self.work = os.path.abspath(a.work)

    def smk_cmd(self, workdir, configfile=None, extra=(), cores=2, config=()):
        # --configfile and --config take every following word: targets and options go first
        cmd = [SNAKEMAKE, *extra, "--snakefile", os.path.join(self.src, "workflow", "Snakefile"),
               "--directory", workdir, "--cores", str(cores)]
        if configfile:
            cmd += ["--configfile", configfile]
        return cmd + ["--config", f"bin_dir={self.bin}", f"python={PY}", *config]

    def smk(self, workdir, configfile=None, extra=(), expect_ok=True, timeout=600, config=()):
        os.makedirs(workdir, exist_ok=True)
        cmd = self.smk_cmd(workdir, configfile, extra, config=config)
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
        if expect_ok and p.returncode != 0:
            raise Fail(f"snakemake failed (exit {p.returncode}): {' '.join(cmd)}\n{p.stdout[-3000:]}\n{p.stderr[-6000:]}")
        return p

    def fresh(self, name):
        d = os.path.join(self.work, name)
        if os.path.exists(d):
            shutil.rmtree(d)
        os.makedirs(d)
        return d


# ---------------------------------------------------------------- dry runs, lint, schema
def t_dryrun(c):
    d = c.fresh("dryrun")
    p = c.smk(d, None, ["-n"])
    check("segment" in p.stdout + p.stderr, "dry run of the default config lists no segment job")
    quick = yaml.safe_load(open(os.path.join(c.src, "config", "quick.yaml")))
    for cfg, run in ((None, quick["run"]), (os.path.join(c.src, "config", "reference.yaml"), "reference")):
        p = c.smk(d, cfg, ["-n"])
        out = p.stdout + p.stderr
        check("segment" in out and "report" in out, f"dry run of {cfg or 'the default config'}: no segment/report job")
        check(f"results/{run}/report.html" in out, f"dry run of {cfg}: report of run '{run}' not planned")
    ref = os.path.join(c.src, "config", "reference.yaml")
    p = c.smk(d, ref, ["-n", "--profile", os.path.join(c.src, "workflow", "profiles", "slurm")])
    check("segment" in p.stdout + p.stderr, "dry run with the SLURM profile plans no segment")
    # The reference run resolves to docs/model.md table 1 (run only the run_config jobs).
    c.smk(d, ref, ["results/reference/A/r0/config.json", "results/reference/B/r2/config.json"])
    n_seg = None
    for pop, k in (("A", 0), ("B", 2)):
        doc = json.load(open(os.path.join(d, "results", "reference", pop, f"r{k}", "config.json")))
        check(doc["population"] == pop, f"reference {pop} r{k}: population {doc['population']}")
        check(doc["seed"] == 20240 + 1000 * "AB".index(pop) + k, f"reference {pop} r{k}: seed {doc['seed']}")
        s = doc["system"]
        table1 = {"radius": 5e-7, "volume_fraction": 1e-4, "n0": 200, "shear_rate": 10.0, "viscosity": 1e-3}
        for key, v in table1.items():
            check(math.isclose(s[key], v, rel_tol=1e-12), f"reference config system.{key} = {s[key]}, docs/model.md: {v}")
        check(doc["dem"]["n_rot"] == 8 and math.isclose(doc["dem"]["dt_base"], 1e-7), "reference dem defaults")
        check(math.isclose(doc["interactions"]["hamaker"], 0.97e-20), "reference hamaker")
        # The tools accept the written config (same schema).
        snap = os.path.join(d, f"init_{pop}.h5")
        q = subprocess.run([os.path.join(c.bin, "population-update"), "--init", "--config",
                            os.path.join(d, "results", "reference", pop, f"r{k}", "config.json"), "--out", snap],
                           capture_output=True, text=True)
        check(q.returncode == 0, f"population-update rejects the workflow's run config: {q.stderr}")
    ref_cfg = yaml.safe_load(open(ref))
    ref_events = [events_of(ref_cfg, v) for v in variant_names(ref_cfg)]
    check(ref_cfg["realizations"] == 3 and min(ref_events) >= 600, "reference: 3 realizations, >= 600 events")
    n_seg = math.ceil(max(ref_events) / ref_cfg["segment_events"])
    check(n_seg < 480 // 2, f"reference chain of {n_seg} segments is too close to Snakemake's recursion limit")


def t_lint(c):
    d = c.fresh("lint")
    for cfg in (None, os.path.join(c.src, "config", "reference.yaml")):
        p = c.smk(d, cfg, ["--lint"], expect_ok=False)
        out = p.stdout + p.stderr
        check(p.returncode == 0 and "Lints for" not in out, f"snakemake --lint is not clean:\n{out[-4000:]}")


BAD = {  # file -> strings the error message must contain (the file and the key)
    "bad_type.yaml": ["model.system.n0", "is not of type 'integer'"],
    "bad_unknown_key.yaml": ["model.dem", "modle"],
    "bad_seed_in_model.yaml": ["model.seed", "not allowed"],
    "bad_range.yaml": ["realizations", "less than the minimum"],
    "bad_fractal_every.yaml": ["analysis.fractal_every", "multiple"],
    "bad_too_many_segments.yaml": ["segment_events", "recursion"],
    "bad_yaml_number.yaml": ["model.system.radius", "is not of type 'number'"],
    "bad_variant_override.yaml": ["variants.B_slow.model.system.shear_rate", "minimum"],
    "bad_variants_and_populations.yaml": ["populations", "either"],
    "bad_variant_population.yaml": ["variants.C.population", "is not one of"],
}


def t_schema(c):
    d = c.fresh("schema")
    for name, needles in BAD.items():
        path = os.path.join(HERE, "bad", name)
        p = c.smk(d, path, ["-n"], expect_ok=False)
        out = p.stdout + p.stderr
        check(p.returncode != 0, f"{name}: the workflow accepted a bad config")
        line = next((ln for ln in out.splitlines() if "invalid workflow configuration" in ln), "")
        check(line, f"{name}: no 'invalid workflow configuration' message:\n{out[-2000:]}")
        for n in needles + [name]:
            check(n in line, f"{name}: message does not mention '{n}': {line}")
        print(f"  {name}: {line.strip()}")
    # A good config written from scratch passes.
    good = os.path.join(d, "good.yaml")
    yaml.safe_dump({"run": "good", "events": 10, "model": {"config_version": 1}}, open(good, "w"))
    c.smk(d, good, ["-n"])


# ---------------------------------------------------------------- end-to-end
def snapshot_data(path):
    """Every dataset and root attribute of an HDF5 file, for exact comparisons."""
    out = {}
    with h5py.File(path, "r") as f:
        for k, v in f.attrs.items():
            out["@" + k] = v
        f.visititems(lambda name, obj: out.__setitem__(name, obj[()]) if isinstance(obj, h5py.Dataset) else None)
    return out


def same_data(a, b):
    if a.keys() != b.keys():
        return False
    for k in a:
        x, y = a[k], b[k]
        if isinstance(x, np.ndarray):
            if not (x.shape == y.shape and (x.dtype.kind == "O" and list(x) == list(y) or np.array_equal(x, y))):
                return False
        elif x != y:
            return False
    return True


def events_of(cfg, variant=None):
    """Events of a variant's realizations: its own `events`, else the run's."""
    v = (cfg.get("variants") or {}).get(variant) or {}
    return v.get("events", cfg["events"])


def expected_bounds(cfg, variant=None):
    ev, seg, an = events_of(cfg, variant), cfg["segment_events"], cfg.get("analysis", {})
    se = an.get("sample_every", 100)
    ar = an.get("ar_event", 600)
    ar = ev if ar is None or ar > ev else ar
    samples = sorted(set(range(se, ev + 1, se)) | {ev, ar})
    return sorted(set(range(0, ev + 1, seg)) | {ev} | set(samples)), samples


def variant_names(cfg):
    """The variants of a workflow config (the populations when it has no `variants`)."""
    return list(cfg.get("variants") or cfg.get("populations", ["A", "B"]))


def population_of(cfg, name):
    return cfg["variants"][name]["population"] if cfg.get("variants") else name


def check_run(c, d, cfg):
    run = os.path.join(d, "results", cfg["run"])
    pops, nreal = variant_names(cfg), cfg["realizations"]
    n0 = cfg["model"]["system"]["n0"]
    # 1. Everything declared exists, nothing is left to do.
    p = c.smk(d, cfg["_path"], ["-n"])
    check("Nothing to be done" in p.stdout + p.stderr, f"a dry run after the run still plans jobs:\n{p.stdout[-2000:]}")
    p = c.smk(d, cfg["_path"], ["--summary"])
    files = [ln.split("\t")[0] for ln in p.stdout.splitlines()[1:] if ln.strip() and "\t" in ln]
    check(len(files) > 20, f"snakemake --summary lists only {len(files)} files")
    for f in files:
        check(os.path.exists(os.path.join(d, f)), f"declared output missing: {f}")
    figs = ["fig1_mean_size", "fig2_monomer_dimer_fractions", "fig3_sauter_diameter", "fig4_aggregate_pictures",
            "fig5_coordination", "fig6_trimer_angle", "fig7_aspect_ratio", "fig8_mass_size"]
    for fg in figs:
        for ext, magic in (("png", b"\x89PNG"), ("pdf", b"%PDF")):
            path = os.path.join(run, "figures", f"{fg}.{ext}")
            check(os.path.exists(path), f"missing figure {path}")
            with open(path, "rb") as fh:
                check(fh.read(4) == magic and os.path.getsize(path) > 5000, f"{path} is not a real {ext}")
    for f in ("summary.json", "report.html", "workflow_config.yaml"):
        check(os.path.exists(os.path.join(run, f)), f"missing {f}")
    html = open(os.path.join(run, "report.html"), encoding="utf-8").read()
    check(html.count("<img src=\"data:image/png;base64,") == 8, "report.html does not embed the 8 figures")
    for word in ("mc-schedule", "dem-encounter", "population-update", "analyze-morphology", "fit-fractal",
                 "h5py", "matplotlib", "snakemake", "seed"):
        check(word in html, f"report.html does not mention {word}")
    check("http://" not in html.replace("http://json-schema.org", "") and "https://" not in html,
          "report.html refers to the network")
    check(not glob.glob(os.path.join(run, "*", "r*", "work", "*")), "per-segment work folders left behind")
    leftovers = [f for f in glob.glob(os.path.join(run, "**", ".*tmp*"), recursive=True)]
    check(not leftovers, f"temporary files left behind: {leftovers[:3]}")
    # 2-3. History consistent with the snapshots, particles conserved.
    for pop in pops:
        bounds, samples = expected_bounds(cfg, pop)
        ev = events_of(cfg, pop)
        for k in range(nreal):
            rd = os.path.join(run, pop, f"r{k}")
            final = snapshot_data(os.path.join(rd, "snapshots", f"e{ev:07d}.h5"))
            fh = {c_: final[f"history/{c_}"] for c_ in ("event_index", "time", "n_aggregates", "mean_size",
                                                          "n_doublings", "d32", "outcome")}
            check(list(fh["event_index"]) == list(range(-1, ev)),
                  f"{pop} r{k}: final history event_index is not -1..{ev - 1}")
            check(np.all(np.diff(fh["time"]) > 0), f"{pop} r{k}: history time not increasing")
            for b in bounds:
                sp = os.path.join(rd, "snapshots", f"e{b:07d}.h5")
                check(os.path.exists(sp), f"missing snapshot {sp}")
                s = snapshot_data(sp)
                check(s["@next_event"] == b, f"{sp}: next_event {s['@next_event']} != {b}")
                n = b + 1
                for col, v in fh.items():
                    hv = s[f"history/{col}"]
                    check(len(hv) == n and (list(hv) == list(v[:n])),
                          f"{sp}: history/{col} is not the first {n} rows of the final history")
                check(s["@time"] == fh["time"][b], f"{sp}: @time differs from its last history row")
                sizes = np.diff(s["aggregates/particle_offset"])
                nd = int(s["@n_doublings"])
                check(int(sizes.sum()) == n0 * 2 ** nd, f"{sp}: {sizes.sum()} particles, expected N0 2^{nd}")
                check(len(s["aggregates/position"]) == sizes.sum(), f"{sp}: positions do not match offsets")
                check(fh["n_aggregates"][b] == len(sizes), f"{sp}: n_aggregates in the history differs")
                # <P> * N_a = particles (relative rounding of the stored double, 1e-12 is generous)
                check(abs(fh["mean_size"][b] * len(sizes) - sizes.sum()) <= 1e-12 * sizes.sum(),
                      f"{sp}: mean_size * n_aggregates != particles")
                check(fh["n_doublings"][b] == nd, f"{sp}: n_doublings differs from the history")
            hist = open(os.path.join(rd, "history.csv")).read().splitlines()
            check(len(hist) == ev + 2, f"{rd}/history.csv has {len(hist)} lines")
            last = dict(zip(hist[0].split(","), hist[-1].split(",")))
            check(float(last["time_s"]) == fh["time"][-1] and float(last["mean_size"]) == fh["mean_size"][-1],
                  f"{rd}/history.csv last row differs from the final snapshot")
            for n in samples:
                check(os.path.exists(os.path.join(rd, "morphology", f"e{n:07d}.csv")), f"{rd}: no morphology at {n}")
            if cfg.get("keep_encounters"):
                for b0, b1 in zip(bounds[:-1], bounds[1:]):
                    kd = os.path.join(rd, "encounters", f"e{b0:07d}-e{b1:07d}")
                    for e in range(b0, b1):
                        for f in (f"ev{e:07d}.json", f"enc{e:07d}.h5", f"e{e + 1:07d}.h5"):
                            check(os.path.exists(os.path.join(kd, f)), f"keep_encounters: missing {kd}/{f}")
            else:
                check(not os.path.exists(os.path.join(rd, "encounters")), f"{rd}: encounters kept although off")
            cj = json.load(open(os.path.join(rd, "config.json")))
            pp = population_of(cfg, pop)
            check(cj["population"] == pp and cj["seed"] == cfg["seed_base"] + 1000 * "AB".index(pp) + k,
                  f"{rd}/config.json: population/seed")
    # 4. Summary numbers finite and within physical bounds.
    s = json.load(open(os.path.join(run, "summary.json")))
    check(sorted(s["variants"]) == sorted(pops), "summary variants")
    for pop, r in s["variants"].items():
        check(r["population"] == population_of(cfg, pop), f"summary {pop}: population {r['population']}")
        def val(x, name):
            check(x is not None and math.isfinite(x), f"summary {pop}.{name} = {x} is not finite")
            return x
        n_max = max(n0 * 2 ** d_ for d_ in r["n_doublings"])
        mp = val(r["final_mean_size"]["mean"], "final_mean_size")
        check(1 <= mp <= n_max, f"summary {pop}: <P> = {mp} outside [1, {n_max}]")
        if nreal > 1:
            check(val(r["final_mean_size"]["sd"], "final_mean_size.sd") >= 0, "sd < 0")
        # d32 >= 2a (monomers); 1e-12 relative for rounding
        check(val(r["final_d32_a"]["mean"], "final_d32_a") >= 2 * (1 - 1e-12), f"summary {pop}: d32 < 2a")
        fr = val(r["final_monomer_plus_dimer_fraction"]["mean"], "monomer_plus_dimer")
        check(0 <= fr <= 1, f"summary {pop}: monomer + dimer fraction {fr}")
        check(r["events_simulated"] == [events_of(cfg, pop)] * nreal, f"summary {pop}: events {r['events_simulated']}")
        f = r["fractal"]
        df, kf = val(f["d_f"], "fractal.d_f"), val(f["k_f"], "fractal.k_f")
        # A mass-size exponent lies between a straight chain (1) and a compact cluster (3); tiny
        # samples of small aggregates scatter, so allow 0.2 on either side.
        check(0.8 <= df <= 3.2 and kf > 0, f"summary {pop}: d_f = {df}, k_f = {kf}")
        ci = f["ci95_over_aggregates"]["d_f"]
        check(ci and ci["lo"] <= df <= ci["hi"], f"summary {pop}: d_f outside its own CI {ci}")
        check(r["largest_size_bins"], f"summary {pop}: no size bins")
        for b in r["largest_size_bins"]:
            check(0 <= val(b["mean_coordination"], "mean_coordination") <= 12, f"{pop}: <n_c> outside [0, 12]")
            if b["mean_theta_deg"] is not None:  # touching spheres: 60 <= theta <= 180 degrees
                check(60 - 1e-6 <= b["mean_theta_deg"] <= 180 + 1e-6, f"{pop}: <theta> = {b['mean_theta_deg']}")
        ar = r["aspect_ratio"]
        if ar["count"]:
            check(val(ar["mode"], "ar.mode") >= 1, f"{pop}: AR mode < 1")
            check(0 <= val(ar["fraction_above_threshold"], "ar.fraction") <= 1, f"{pop}: AR fraction")
        w = r["wall_time_s"]
        check(all(x > 0 for x in w["per_realization"]), f"{pop}: wall time not positive")
        check(w["segments_per_realization"] == [len(expected_bounds(cfg, pop)[0]) - 1] * nreal,
              f"{pop}: segments per realization")
    check_sample_sizes(run, cfg, s, html)
    check_movies(run, cfg, html)
    nseg = sum(len(expected_bounds(cfg, p)[0]) - 1 for p in pops) * nreal
    print(f"  checked {run}: {len(files)} declared files, {nseg} segments in {len(pops) * nreal} chains")


SHAPE = ("P", "n_bonds", "Rg_a", "a1_a", "a2_a", "a3_a")


def distinct_rows(tables, min_size):
    """(rows, distinct aggregates, realizations) of the morphology tables' rows with P >= min_size,
    counted here independently of summary.py: a distinct aggregate is a realization's row whose
    printed P and shape (the table's shortest round-trip decimals) no other row of that
    realization has (an unchanged aggregate in two snapshots, a doubling clone)."""
    rows, keys = 0, set()
    for t in tables:
        with open(t) as f:
            for r in csv.DictReader(f):
                if int(r["P"]) >= min_size:
                    rows += 1
                    keys.add((r["realization"],) + tuple(r[c] for c in SHAPE))
    return rows, len(keys), len({k[0] for k in keys})


def check_sample_sizes(run, cfg, s, html):
    """summary.json (format 3) gives n next to every headline figure and flags those below the
    stated minimum; report.html shows them."""
    an = cfg.get("analysis", {})
    min_s, min_r = an.get("min_samples", 30), an.get("min_realizations", 3)
    check(s["format_version"] == 3, f"summary format_version {s['format_version']}")
    check(s["samples"]["min_distinct_aggregates"] == min_s and s["samples"]["min_realizations"] == min_r,
          f"summary samples: {s['samples']}")
    flagged, n_few_cells, n_cells = [], 0, 0
    for pop, r in s["variants"].items():
        ev = events_of(cfg, pop)
        ar_ev = an.get("ar_event", 600)
        ar_ev = ev if ar_ev is None or ar_ev > ev else ar_ev
        fe = an.get("fractal_every", 100)
        fr_events = list(range(fe, ev + 1, fe)) or [ev]
        morph = lambda n: [os.path.join(run, pop, f"r{k}", "morphology", f"e{n:07d}.csv")  # noqa: E731
                           for k in range(cfg["realizations"])]
        nreal = cfg["realizations"]
        final_rows = sum(r["final_n_aggregates"])
        _, final_distinct, _ = distinct_rows(morph(ev), 1)
        for key in ("final_gammadot_t", "final_time_s", "final_mean_size", "final_d32_m", "final_d32_a",
                    "final_monomer_plus_dimer_fraction"):
            x = r[key]
            check(x["n"] == {"rows": final_rows, "distinct_aggregates": final_distinct, "realizations": nreal},
                  f"summary {pop}.{key}.n = {x['n']}, expected {final_rows} rows, {final_distinct} distinct, {nreal}")
            check(x["below_minimum"] == (nreal < min_r), f"summary {pop}.{key}: below_minimum {x['below_minimum']}")
        fr = r["fractal"]
        rows, dist, g = distinct_rows([t for n in fr_events for t in morph(n)], an.get("fractal_min_size", 8))
        check(fr["n"] == {"rows": rows, "distinct_aggregates": dist, "realizations": g},
              f"summary {pop}.fractal.n = {fr['n']}, expected ({rows}, {dist}, {g})")
        check(fr["n_aggregates"] == rows, f"{pop}: fit-fractal's n_aggregates {fr['n_aggregates']} != {rows} rows")
        check(fr["below_minimum"] == (dist < min_s), f"{pop}.fractal.below_minimum")
        ar = r["aspect_ratio"]
        rows, dist, g = distinct_rows(morph(ar_ev), an.get("ar_min_size", 5))
        check(ar["n"] == {"rows": rows, "distinct_aggregates": dist, "realizations": g} and ar["count"] == rows,
              f"summary {pop}.aspect_ratio.n = {ar['n']}, expected ({rows}, {dist}, {g})")
        check(ar["below_minimum"] == (dist < min_s), f"{pop}.aspect_ratio.below_minimum")
        for b in r["largest_size_bins"]:
            check(b["n"]["rows"] == b["count"] and 1 <= b["n"]["distinct_aggregates"] <= b["count"],
                  f"{pop} size bin {b['P_min']}: n = {b['n']}, count {b['count']}")
            check(b["below_minimum"] == (b["n"]["distinct_aggregates"] < min_s), f"{pop} size bin below_minimum")
        flagged += [f"{pop}.{k}" for k, v in r.items() if isinstance(v, dict) and v.get("below_minimum")]
        flagged += [f"{pop}.largest_size_bins[{i}]" for i, b in enumerate(r["largest_size_bins"]) if b["below_minimum"]]
        # The report's headline row: gammadot t, <P>, d32/a, mono+dimer over realizations, d_f and k_f,
        # every size bin, the AR: each with its n, each flag shown.
        cells = [r[k] for k in ("final_gammadot_t", "final_mean_size", "final_d32_a",
                                "final_monomer_plus_dimer_fraction")] + [fr, fr] + r["largest_size_bins"] + [ar]
        n_cells += len(cells)
        n_few_cells += sum(1 for x in cells if x["below_minimum"])
    check(sorted(s["samples"]["flagged"]) == sorted(flagged), f"summary samples.flagged {s['samples']['flagged']}")
    shown, flags = html.count('<span class="n">n = '), html.count('<span class="few" title=')
    check(shown == n_cells, f"report.html: {shown} sample sizes shown, {n_cells} headline figures")
    check(flags == n_few_cells, f"report.html flags {flags} figures, summary {n_few_cells}")
    print(f"  sample sizes: {n_cells} headline figures with n, {n_few_cells} flagged below the minimum "
          f"({min_s} distinct aggregates, {min_r} realizations)")


def check_movies(run, cfg, html):
    """With the Stokesian DEM and movies on: per variant the trajectory pair, the movie and its
    still exist and are what they claim, the manifest names a candidate event that was
    re-run, and report.html embeds the movie and links every file."""
    mov = cfg.get("movies", {})
    stokes = cfg["model"].get("dem", {}).get("model", "stokesian") == "stokesian"
    if not (mov.get("enabled", True) and stokes):
        check(not os.path.exists(os.path.join(run, "movies")), "movies made although off or not Stokesian")
        check("No movies in this run" in html, "report.html does not say why it has no movies")
        return
    fmt = mov.get("format", "mp4") if shutil.which("ffmpeg") else "gif"
    magic = {"mp4": (4, b"ftyp"), "gif": (0, b"GIF8")}[fmt]
    for v in variant_names(cfg):
        d = os.path.join(run, "movies")
        m = json.load(open(os.path.join(d, f"{v}.json")))
        check(m["variant"] == v and m["movie"] == f"{v}.{fmt}" and m["still"] == f"{v}.png", f"movie manifest {m}")
        check(m["reproduced"] and m["outcome_again"] == m["outcome_in_run"],
              f"{v}: the re-run encounter's outcome {m['outcome_again']} is not the run's {m['outcome_in_run']}")
        check(sum(m["sizes"]) <= mov.get("max_particles", 40), f"{v}: chosen pair larger than max_particles")
        check(m["event"] in expected_bounds(cfg, v)[0][:-1], f"{v}: event {m['event']} has no stored input snapshot")
        with open(os.path.join(d, m["movie"]), "rb") as f:
            head = f.read(16)
        check(head[magic[0]:magic[0] + len(magic[1])] == magic[1], f"{v}: {m['movie']} is not a {fmt}")
        with open(os.path.join(d, m["still"]), "rb") as f:
            check(f.read(4) == b"\x89PNG", f"{v}: the still is not a PNG")
        with h5py.File(os.path.join(d, f"{v}.h5"), "r") as f:
            check(f.attrs["format"] in (b"shearagg-trajectory", "shearagg-trajectory") and len(f["time"]) == m["frames"]
                  and m["frames"] >= 2, f"{v}: trajectory {v}.h5 ({m['frames']} frames)")
        check(os.path.exists(os.path.join(d, f"{v}.xdmf")), f"{v}: no {v}.xdmf")
        for ref in (f'href="movies/{v}.{fmt}"', f'href="movies/{v}.png"', f'href="movies/{v}.xdmf"'):
            check(ref in html, f"report.html does not reference {ref}")
    tag = '<video controls' if fmt == "mp4" else '<img class="movie" src="data:image/gif;base64,'
    check(html.count(tag) == len(variant_names(cfg)), f"report.html does not show the {len(variant_names(cfg))} movies")
    if fmt == "mp4":
        check(html.count('poster="data:image/png;base64,') == len(variant_names(cfg)) and
              html.count('<source src="data:video/mp4;base64,') == len(variant_names(cfg)),
              "report.html: every video with its still as poster and the movie embedded")
    print(f"  movies: {len(variant_names(cfg))} ({fmt}) with still and trajectory, shown in report.html")


def load_cfg(name):
    path = os.path.join(HERE, name)
    cfg = yaml.safe_load(open(path))
    cfg["_path"] = path
    return cfg


def t_e2e(c):
    d = c.fresh("e2e")
    cfg = load_cfg("tiny_ballistic.yaml")
    t0 = time.time()
    c.smk(d, cfg["_path"])
    print(f"  tiny ballistic run: {time.time() - t0:.1f} s")
    check_run(c, d, cfg)
    check_orphans_cleaned(c, d, cfg)


def check_orphans_cleaned(c, d, cfg):
    """A figure script killed mid-write leaves its temporary next to its output
    (workflow/scripts/wfutil.py atomic_path: .<stem>.<8 characters>.tmp<ext>; the C++ tools':
    .<name>.tmp.<pid>). The rule that rewrites the output removes its own (checked with
    --no-hooks, which skips the run-start sweep), and a run that starts removes the others."""
    figs = os.path.join(d, "results", cfg["run"], "figures")
    mine = [os.path.join(figs, ".fig3_sauter_diameter.k1ll3d_x.tmp.png"),
            os.path.join(figs, ".fig3_sauter_diameter.pdf.tmp.4242")]
    others = [os.path.join(figs, ".fig1_mean_size.a8Z_0q2w.tmp.pdf"),
              os.path.join(d, "results", cfg["run"], ".summary.gU3_k2pq.tmp.json")]  # (the report is remade)
    keep = os.path.join(figs, ".fig3_sauter_diameter.notes")  # not a temporary: stays
    for p in mine + others + [keep]:
        with open(p, "wb") as f:
            f.write(b"half a figure")
    for ext in ("png", "pdf"):
        os.remove(os.path.join(figs, f"fig3_sauter_diameter.{ext}"))  # the killed job's output is missing
    p = c.smk(d, cfg["_path"], ["--no-hooks"])
    check(re.search(r"^figure\s+1\b", p.stdout, re.M) or "fig3_sauter_diameter" in p.stdout + p.stderr,
          f"figure 3 was not made again:\n{p.stdout[-2000:]}")
    check(os.path.exists(os.path.join(figs, "fig3_sauter_diameter.png")), "figure 3 not rewritten")
    check(not any(os.path.exists(x) for x in mine), "the figure rule left the orphaned temporaries of its output")
    check(all(os.path.exists(x) for x in others), "--no-hooks: other outputs' temporaries already gone")
    p = c.smk(d, cfg["_path"])  # nothing to do, but a run starts
    check("Nothing to be done" in p.stdout + p.stderr, "the second run had work to do")
    check(not any(os.path.exists(x) for x in others), f"a starting run left orphaned temporaries: "
          f"{[x for x in others if os.path.exists(x)]}")
    check("orphaned temporary" in p.stdout + p.stderr, "the run start does not say what it removed")
    check(os.path.exists(keep), "the run start removed a file that is not a temporary")
    os.remove(keep)
    print("  orphaned figure temporaries: removed by the rule that rewrites the figure and at the run start")


def t_e2e_dem(c):
    # Probe the DEM on a real event first, so a broken DEM fails with its own message.
    d = c.fresh("e2e_dem")
    cfgj = os.path.join(d, "probe.json")
    json.dump({"config_version": 1, "population": "A", "seed": 1, "system": {"n0": 4},
               "dem": {"model": "stokesian"}}, open(cfgj, "w"))
    b = lambda t: os.path.join(c.bin, t)  # noqa: E731
    s0, ev, out = (os.path.join(d, x) for x in ("s0.h5", "e0.json", "r0.h5"))
    for cmd in ([b("population-update"), "--init", "--config", cfgj, "--out", s0],
                [b("mc-schedule"), "--config", cfgj, "--snapshot", s0, "--out", ev]):
        q = subprocess.run(cmd, capture_output=True, text=True)
        check(q.returncode == 0, f"{cmd[0]}: {q.stderr}")
    q = subprocess.run([b("dem-encounter"), "--config", cfgj, "--snapshot", s0, "--event", ev, "--out", out,
                        "--model", "stokesian", "--quiet"], capture_output=True, text=True, timeout=1800)
    check(q.returncode == 0, f"dem-encounter --model stokesian failed: {q.stderr}")
    cfg = load_cfg("tiny_dem.yaml")
    t0 = time.time()
    c.smk(d, cfg["_path"], timeout=3600)
    print(f"  tiny DEM run: {time.time() - t0:.1f} s")
    check_run(c, d, cfg)
    return 0


# ---------------------------------------------------------------- resume
def run_until(c, d, cfg, cond, sig, label):
    """Start the workflow and send `sig` to its process group once cond() holds."""
    cmd = c.smk_cmd(d, cfg["_path"], ["summary"])  # the figures are not needed to compare results
    log = open(os.path.join(d, f"{label}.log"), "w")
    p = subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT, start_new_session=True)
    t0 = time.time()
    while not cond():
        if p.poll() is not None:
            raise Fail(f"{label}: the workflow ended (exit {p.returncode}) before the interruption point")
        if time.time() - t0 > 300:
            os.killpg(p.pid, signal.SIGKILL)
            raise Fail(f"{label}: interruption point not reached in 300 s")
        time.sleep(0.02)
    # SIGINT to the whole process group is what Ctrl-C in a terminal does (snakemake, the
    # job's shell, run_segment.py and the running tool all get it); SIGKILL to the group is a
    # power cut (nothing can clean up).
    os.killpg(p.pid, sig)
    p.wait(timeout=120)
    log.close()
    print(f"  {label}: interrupted with {signal.Signals(sig).name} after {time.time() - t0:.1f} s")


def intermediate_at_least(work, n):
    def cond():
        for f in glob.glob(os.path.join(work, "e*.h5")):
            m = re.fullmatch(r"e(\d{7})\.h5", os.path.basename(f))
            if m and int(m.group(1)) >= n:
                return True
        return False
    return cond


def compare_runs(da, db, cfg, what):
    """Every snapshot, history, morphology table, fractal fit and summary (but the wall
    times) of run cfg in workdir db equal to those in da; returns the snapshot count."""
    ra, rb = (os.path.join(x, "results", cfg["run"]) for x in (da, db))
    n = 0
    for pop in variant_names(cfg):
        for k in range(cfg["realizations"]):
            chain = os.path.join(pop, f"r{k}")
            snaps = sorted(glob.glob(os.path.join(ra, chain, "snapshots", "*.h5")))
            check(len(snaps) == len(expected_bounds(cfg, pop)[0]), f"{what}: {chain} has {len(snaps)} snapshots")
            for sp in snaps:
                other = sp.replace(ra, rb)
                check(os.path.exists(other), f"{other} is missing")
                check(same_data(snapshot_data(sp), snapshot_data(other)), f"{other} differs from {what}")
            n += len(snaps)
            tables = [os.path.join(chain, "history.csv")] + [
                os.path.relpath(p, ra) for p in glob.glob(os.path.join(ra, chain, "morphology", "*.csv"))]
            for rel in tables:
                check(open(os.path.join(ra, rel)).read() == open(os.path.join(rb, rel)).read(), f"{rel} differs")
        fa, fb = (json.load(open(os.path.join(x, pop, "fractal_fit.json"))) for x in (ra, rb))
        fa.pop("inputs", None), fb.pop("inputs", None)
        check(fa == fb, f"{pop}/fractal_fit.json differs from {what}")
    sa, sb = (json.load(open(os.path.join(x, "summary.json"))) for x in (ra, rb))
    for s in (sa, sb):
        s.pop("wall_time_s")
        for r in s["variants"].values():
            r.pop("wall_time_s")
    check(sa == sb, f"summary.json differs from {what} (apart from wall times)")
    return n



def t_resume(c):
    cfg = load_cfg("tiny_resume.yaml")
    base = c.fresh("resume")
    ref, intr = os.path.join(base, "uninterrupted"), os.path.join(base, "interrupted")
    t0 = time.time()
    c.smk(ref, cfg["_path"], ["summary"])
    print(f"  uninterrupted run: {time.time() - t0:.1f} s")
    rd = os.path.join(intr, "results", cfg["run"], "A", "r0")
    os.makedirs(intr)
    # 1) Ctrl-C in the middle of the second segment (events 20 -> 40).
    run_until(c, intr, cfg, intermediate_at_least(os.path.join(rd, "work", "e0000040"), 26), signal.SIGINT, "sigint")
    done1 = {f: os.stat(f).st_mtime_ns for f in glob.glob(os.path.join(rd, "snapshots", "*.h5"))}
    check(os.path.join(rd, "snapshots", "e0000020.h5") in done1, "segment 0 -> 20 was not finished before Ctrl-C")
    check(not os.path.exists(os.path.join(rd, "snapshots", "e0000040.h5")), "interrupted segment left its output")
    # 2) Restart, then a hard kill of everything in the middle of the third segment (40 -> 60).
    run_until(c, intr, cfg, intermediate_at_least(os.path.join(rd, "work", "e0000060"), 47), signal.SIGKILL, "sigkill")
    check(not os.path.exists(os.path.join(rd, "snapshots", "e0000060.h5")), "killed segment left its output")
    done2 = {f: os.stat(f).st_mtime_ns for f in glob.glob(os.path.join(rd, "snapshots", "*.h5"))}
    # 3) Restart after the hard kill with the README's run command (tools/dev.sh run without its
    #    build): Snakemake's lock is stale and must not stop it; the incomplete job is rerun.
    check(os.listdir(os.path.join(intr, ".snakemake", "locks")), "the hard kill left no lock to test with")
    q = subprocess.run(["bash", os.path.join(c.src, "tools", "dev.sh"), "workflow", intr, "summary",
                        "--configfile", cfg["_path"], "--config", f"bin_dir={c.bin}", f"python={PY}"],
                       capture_output=True, text=True, timeout=600, env=dict(os.environ, JOBS="2"))
    check(q.returncode == 0, f"tools/dev.sh workflow after the hard kill failed (exit {q.returncode}):\n"
                             f"{q.stdout[-2000:]}\n{q.stderr[-4000:]}")
    check("removing the stale Snakemake lock" in q.stdout, f"dev.sh did not report the stale lock:\n{q.stdout[-2000:]}")
    for f, m in list(done1.items()) + list(done2.items()):
        check(os.stat(f).st_mtime_ns == m, f"{f} was recomputed after the restart")
    prog = {int(os.path.basename(p)[1:8]): json.load(open(p)) for p in glob.glob(os.path.join(rd, "progress", "*.json"))}
    check(prog[40]["resumed_from_event"] is not None and prog[40]["resumed_from_event"] >= 26,
          f"segment 20 -> 40 did not resume from its intermediate snapshot: {prog[40]['resumed_from_event']}")
    check(prog[60]["resumed_from_event"] is not None and prog[60]["resumed_from_event"] >= 47,
          f"segment 40 -> 60 did not resume from its intermediate snapshot: {prog[60]['resumed_from_event']}")
    # 3b) The records of the two interrupted segments keep every attempt: the first ended by the
    #     Ctrl-C (Snakemake may pass it on as SIGTERM) or the hard kill (no word: "killed"), the
    #     second finished; the attempts' events tile the segment, their outcomes are the history's
    #     and add up to the record's, and the record's wall times are their sums.
    final = snapshot_data(os.path.join(rd, "snapshots", "e0000060.h5"))
    hist_out = [x.decode() if isinstance(x, bytes) else str(x) for x in final["history/outcome"]]
    for end, first in ((40, ("interrupted", "terminated")), (60, ("killed",))):
        r = prog[end]
        att = r.get("attempts") or []
        check(r.get("format_version") == 4 and len(att) == 2, f"segment -> {end}: attempts {att}")
        # one set of binaries throughout: every attempt names those of the record's "tools"
        check(r["tools_same_for_all_events"] is True
              and all(t["tools_sha256"] == {n: x["sha256"] for n, x in r["tools"].items()} for t in att),
              f"segment -> {end}: binaries of the attempts {[t['tools_sha256'] for t in att]}, tools {r['tools']}")
        check(att[0]["status"] in first and att[1]["status"] == "finished",
              f"segment -> {end}: attempt statuses {[t['status'] for t in att]}, expected {first[0]}, finished")
        check(att[0]["events"][0] == end - 20 and att[0]["events"][1] == att[1]["events"][0] == r["resumed_from_event"]
              and att[1]["events"][1] == end, f"segment -> {end}: attempt events {[t['events'] for t in att]}")
        total = {}
        for t in att:
            lo, hi = t["events"]
            want = {}
            for o in hist_out[lo + 1:hi + 1]:  # history row e + 1 is event e
                want[o] = want.get(o, 0) + 1
            check(t["outcomes"] == want, f"segment -> {end} attempt {t['attempt']}: outcomes {t['outcomes']}, "
                                         f"history {want}")
            for o, n in want.items():
                total[o] = total.get(o, 0) + n
            # every attempt ran events (>= 6 before its kill, test points above) and took time
            check(t["wall_s"] > 0 and t["dem_wall_s"] > 0 and hi - lo >= 6, f"segment -> {end}: attempt {t}")
        check(r["outcomes"] == total and sum(total.values()) == 20, f"segment -> {end}: outcomes {r['outcomes']}")
        # sums of the attempts' times (the same floats added in the same order)
        check(r["wall_s"] == sum(t["wall_s"] for t in att) and r["dem_wall_s"] == sum(t["dem_wall_s"] for t in att),
              f"segment -> {end}: wall_s {r['wall_s']} is not the attempts' sum")
    check([t["status"] for t in prog[20]["attempts"]] == ["finished"], "segment -> 20 ran once")
    print("  resumed segments' records: both attempts each (interrupted/killed + finished), outcomes and times")
    # 4) Same result as the uninterrupted run: every snapshot, table and fit.
    snaps = compare_runs(ref, intr, cfg, "the uninterrupted run")
    # 5) Settings that do not change results do not trigger recomputation.
    p = c.smk(intr, cfg["_path"], ["-n", "summary"], config=["keep_encounters=True", f"bin_dir={c.bin}/"])
    check(not re.search(r"^segment\s+\d+", p.stdout, re.M), f"toggling keep_encounters reruns segments:\n{p.stdout[-2000:]}")
    print(f"  resumed run equals the uninterrupted one ({snaps} snapshots, history, tables, fit, summary)")
    # 6) A segment stopped half-way and resumed with other binaries: run_segment.py by hand
    #    for events 20 -> 40 of the finished run, SIGTERM in the middle, then again with a
    #    dem-encounter that is another file (a wrapper script: same results, another sha256).
    #    The running attempt must not call the new file; the next one continues from the
    #    intermediate snapshot with it, says so, and the record names each attempt's binaries.
    t_other_binaries(c, cfg, ref, os.path.join(base, "other_binaries"))
    # 7) A stop between an event's snapshot and the record of its cost (population-update has
    #    written the next snapshot; SIGTERM before run_segment.py noted the event): the resumed
    #    segment runs that event again, and its record has every event's cost.
    t_stop_before_cost(c, cfg, ref, os.path.join(base, "stop_before_cost"))
    # 8) A stop in the middle of an encounter (the Stokesian model, population B): the
    #    segment resumes that encounter from dem-encounter's checkpoint of its last leg and
    #    ends as the uninterrupted segment, bit for bit.
    t_stop_mid_encounter(c, os.path.join(base, "mid_encounter"))


def t_stop_mid_encounter(c, d):
    os.makedirs(d)
    cfg_path = os.path.join(d, "config.json")
    # n_rot 40: encounters of ~500/gammadot, ~50 legs of 10/gammadot, so that a stop lands
    # inside one with its checkpoint written
    json.dump({"config_version": 1, "population": "B", "seed": 31, "system": {"n0": 8}, "dem": {"n_rot": 40}},
              open(cfg_path, "w"))
    e0 = os.path.join(d, "e0000000.h5")
    q = subprocess.run([os.path.join(c.bin, "population-update"), "--init", "--config", cfg_path, "--out", e0],
                       capture_output=True, text=True)
    check(q.returncode == 0, f"population-update --init: {q.stderr}")

    def seg(name):
        w = os.path.join(d, name)
        return w, [PY, os.path.join(c.src, "workflow", "scripts", "run_segment.py"), "--bin-dir", c.bin,
                   "--config", cfg_path, "--snapshot", e0, "--start", "0", "--end", "3",
                   "--out", os.path.join(w, "e0000003.h5"), "--progress", os.path.join(w, "e0000003.json"),
                   "--log", os.path.join(w, "segment.log"), "--work", os.path.join(w, "work"),
                   "--keep-dir", os.path.join(w, "kept"), "--total", "3", "--checkpoint-every", "0"]

    wu, cmd = seg("uninterrupted")
    q = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
    check(q.returncode == 0, f"the uninterrupted segment failed: {q.stdout[-2000:]}{q.stderr[-2000:]}")

    def stop_after_checkpoint(name):
        w, cmd = seg(name)
        p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        t0 = time.time()
        while not glob.glob(os.path.join(w, "work", "ck*.json")):
            if p.poll() is not None:
                raise Fail(f"run_segment.py ended before a checkpoint was written: {p.stdout.read()[-2000:]}")
            if time.time() - t0 > 300:
                p.kill()
                raise Fail("no checkpoint written in 300 s")
            time.sleep(0.01)
        p.send_signal(signal.SIGTERM)
        p.wait(timeout=120)
        return w, cmd

    wi, cmd = stop_after_checkpoint("interrupted")
    cks = glob.glob(os.path.join(wi, "work", "ck*.json"))
    check(len(cks) == 1 and not os.path.exists(os.path.join(wi, "e0000003.h5")),
          f"after the stop: checkpoints {cks}, output written: {os.path.exists(os.path.join(wi, 'e0000003.h5'))}")
    n = int(os.path.basename(cks[0])[2:9])
    t_ck = json.load(open(cks[0]))["t"]
    q = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
    check(q.returncode == 0, f"the resumed segment failed: {q.stdout[-2000:]}{q.stderr[-2000:]}")
    log = open(os.path.join(wi, "kept", f"dem{n:07d}.log")).read()
    check(f"continuing from {cks[0]} at t = " in log, f"event {n} did not continue from its checkpoint:\n{log[-1500:]}")
    check(same_data(snapshot_data(os.path.join(wi, "e0000003.h5")), snapshot_data(os.path.join(wu, "e0000003.h5"))),
          "the segment resumed in mid-encounter differs from the uninterrupted one")
    for k in range(3):
        a, b = (open(os.path.join(w, "kept", f"enc{k:07d}.h5"), "rb").read() for w in (wu, wi))
        check(a == b, f"encounter {k}: the result file differs from the uninterrupted one")
    check(not glob.glob(os.path.join(wi, "kept", "ck*.json")), "a used checkpoint was kept")
    r = json.load(open(os.path.join(wi, "e0000003.json")))
    check(r["encounters_resumed"] == [{"event": n, "from_gammadot_t": t_ck, "begun_by_attempts": [1]}]
          and json.load(open(os.path.join(wu, "e0000003.json")))["encounters_resumed"] == [],
          f"the record does not name the resumed encounter: {r.get('encounters_resumed')}")
    print(f"  stop in the middle of encounter {n} (checkpoint at t = {t_ck:g}/gammadot): resumed from it, "
          "the same encounter files and snapshot")
    # A checkpoint that dem-encounter refuses (here: its event digest altered, as after a
    # change of mc-schedule's output) is removed and the encounter run from its start.
    wr, cmd = stop_after_checkpoint("refused")
    ck = glob.glob(os.path.join(wr, "work", "ck*.json"))[0]
    doc = json.load(open(ck))
    doc["identity"]["event_digest"] = "0" * 16
    json.dump(doc, open(ck, "w"))
    q = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
    check(q.returncode == 0, f"the segment with a refused checkpoint failed: {q.stdout[-2000:]}{q.stderr[-2000:]}")
    check(f"dem-encounter refused {ck}" in q.stdout and "the encounter starts again" in q.stdout,
          f"no word of the refused checkpoint:\n{q.stdout[-2000:]}")
    check(same_data(snapshot_data(os.path.join(wr, "e0000003.h5")), snapshot_data(os.path.join(wu, "e0000003.h5"))),
          "the segment whose checkpoint was refused differs from the uninterrupted one")
    check(json.load(open(os.path.join(wr, "e0000003.json")))["encounters_resumed"] == [],
          "an encounter run from its start is listed as resumed")
    print("  a refused checkpoint: removed with a word, the encounter run from its start, the same snapshot")


def t_stop_before_cost(c, cfg, ref, d):
    rd = os.path.join(ref, "results", cfg["run"], "A", "r0")
    bdir = os.path.join(d, "bin")
    os.makedirs(bdir)
    for name in ("mc-schedule", "dem-encounter"):
        shutil.copy2(os.path.join(c.bin, name), os.path.join(bdir, name))
    count = os.path.join(d, "updates.txt")
    wrap = os.path.join(bdir, "population-update")
    # the third update (event 22) signals run_segment.py once its output is written
    with open(wrap, "w") as f:
        f.write(f'#!/bin/sh\n"{os.path.join(c.bin, "population-update")}" "$@" || exit $?\n'
                f'n=$(cat "{count}" 2>/dev/null || echo 0); n=$((n + 1)); echo $n > "{count}"\n'
                'if [ $n -eq 3 ]; then kill -TERM $PPID; sleep 30; fi\n')
    os.chmod(wrap, 0o755)
    work, out, prog, log = (os.path.join(d, x) for x in ("work", "e0000040.h5", "e0000040.json", "segment.log"))
    seg = [PY, os.path.join(c.src, "workflow", "scripts", "run_segment.py"), "--bin-dir", bdir,
           "--config", os.path.join(rd, "config.json"), "--snapshot", os.path.join(rd, "snapshots", "e0000020.h5"),
           "--start", "20", "--end", "40", "--out", out, "--progress", prog, "--log", log, "--work", work,
           "--keep-dir", "", "--total", "60"]
    q = subprocess.run(seg, capture_output=True, text=True, timeout=300)
    check(q.returncode == 143 and not os.path.exists(out), f"run_segment.py was not stopped by the SIGTERM: "
                                                            f"exit {q.returncode}, {q.stderr[-1000:]}")
    costs = [e["event"] for e in json.load(open(os.path.join(work, "events.json")))]
    check(costs == [20, 21], f"costs recorded before the stop: {costs}")
    q = subprocess.run(seg, capture_output=True, text=True, timeout=600)
    check(q.returncode == 0, f"run_segment.py after the stop failed: {q.stdout[-2000:]}{q.stderr[-2000:]}")
    r = json.load(open(prog))
    check(r["resumed_from_event"] == 22, f"resumed from {r['resumed_from_event']}, expected 22 (event 22 again)")
    rows = [dict(zip(r["event_costs_columns"], x)) for x in r["event_costs"]]
    check([x["event"] for x in rows] == list(range(20, 40)) and all(x["dem_cpu_s"] is not None for x in rows),
          f"the record's event costs: {[x['event'] for x in rows]}")
    check(same_data(snapshot_data(out), snapshot_data(os.path.join(rd, "snapshots", "e0000040.h5"))),
          "the resumed segment differs from the uninterrupted run")
    print("  stop between an event's snapshot and its cost: the event ran again, every cost in the record")


def t_other_binaries(c, cfg, ref, d):
    rd = os.path.join(ref, "results", cfg["run"], "A", "r0")
    os.makedirs(d)
    bdir = os.path.join(d, "bin")
    os.makedirs(bdir)
    for name in ("mc-schedule", "dem-encounter", "population-update"):
        shutil.copy2(os.path.join(c.bin, name), os.path.join(bdir, name))
    calls = os.path.join(d, "wrapper_calls.txt")
    wrap = os.path.join(bdir, "dem-encounter")
    work, out, prog, log = (os.path.join(d, x) for x in ("work", "e0000040.h5", "e0000040.json", "segment.log"))

    def seg():
        return [PY, os.path.join(c.src, "workflow", "scripts", "run_segment.py"), "--bin-dir", bdir,
                "--config", os.path.join(rd, "config.json"), "--snapshot", os.path.join(rd, "snapshots", "e0000020.h5"),
                "--start", "20", "--end", "40", "--out", out, "--progress", prog, "--log", log, "--work", work,
                "--keep-dir", "", "--total", "60"]

    def wait_for(p, n):
        t0 = time.time()
        while not intermediate_at_least(work, n)():
            if p.poll() is not None:
                raise Fail(f"run_segment.py ended (exit {p.returncode}) before event {n}: {p.stdout.read()[-2000:]}")
            if time.time() - t0 > 300:
                p.kill()
                raise Fail(f"run_segment.py did not reach event {n} in 300 s")
            time.sleep(0.02)

    p = subprocess.Popen(seg(), stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    wait_for(p, 23)
    # a new dem-encounter in bin_dir while the segment runs: a wrapper (same results, another
    # sha256) that counts its calls; the running segment must not call it
    tmp = wrap + ".new"
    with open(tmp, "w") as f:
        f.write(f'#!/bin/sh\necho "$1" >> "{calls}"\nexec "{os.path.join(c.bin, "dem-encounter")}" "$@"\n')
    os.chmod(tmp, 0o755)
    os.replace(tmp, wrap)
    wait_for(p, 26)
    p.send_signal(signal.SIGTERM)
    p.wait(timeout=120)
    check(os.path.isdir(work) and not os.path.exists(out), "the stopped segment left no work folder or wrote its output")
    check(not os.path.exists(calls), "the running segment ran the dem-encounter that replaced its own in bin_dir")
    q = subprocess.run(seg(), capture_output=True, text=True, timeout=600)
    check(q.returncode == 0, f"run_segment.py with the other binaries failed: {q.stdout[-2000:]}{q.stderr[-2000:]}")
    r = json.load(open(prog))
    n = r["resumed_from_event"]
    check(n is not None and n >= 26 and [t["status"] for t in r["attempts"]] == ["terminated", "finished"]
          and [t["events"] for t in r["attempts"]] == [[20, n], [n, 40]],
          f"the segment did not continue from its intermediate snapshot: {r['attempts']}")
    msg = (f"events 20-{n - 1} were computed by other binaries than this attempt's (changed: dem-encounter); "
           f"events {n}-39 are computed by these")
    check(msg in q.stdout and msg in open(log).read(), f"no word of the change of binaries:\n{q.stdout[-2000:]}")
    ran = open(calls).read().split()
    check(ran.count("--config") == 40 - n, f"the resumed attempt did not run the new dem-encounter for its {40 - n} events: {ran}")
    old, new = (t["tools_sha256"] for t in r["attempts"])
    check(old["dem-encounter"] == sha256_file(os.path.join(c.bin, "dem-encounter"))
          and new["dem-encounter"] == sha256_file(wrap) == r["tools"]["dem-encounter"]["sha256"]
          and all(old[x] == new[x] == sha256_file(os.path.join(c.bin, x)) for x in ("mc-schedule", "population-update"))
          and r["tools_same_for_all_events"] is False,
          f"the record does not name the binaries of each attempt: {old}, {new}, {r['tools']}")
    check(not os.path.exists(work), "the finished segment left its work folder")
    check(same_data(snapshot_data(out), snapshot_data(os.path.join(rd, "snapshots", "e0000040.h5"))),
          "the segment resumed with the other binaries differs from the uninterrupted run")
    print(f"  binaries replaced mid-segment: the attempt ran its own copies; the next continued from event {n} "
          "with the new ones, each attempt's binaries recorded, same result")


def sha256_file(path):
    """Computed here, not with the workflow's wfutil.sha256: the test checks that code's record."""
    with open(path, "rb") as f:
        return hashlib.file_digest(f, "sha256").hexdigest()


# ---------------------------------------------------------------- committed run, fresh clone
def git(cwd, *args):
    p = subprocess.run(["git", "-c", "user.name=shearagg test", "-c", "user.email=test@example.invalid",
                        "-c", "init.defaultBranch=main", *args], cwd=cwd, capture_output=True, text=True)
    check(p.returncode == 0, f"git {' '.join(args)} failed in {cwd}: {p.stderr}")
    return p.stdout


def planned_chain_jobs(out):
    """The chain jobs a dry run plans, from the rules' messages (workflow/rules/simulate.smk):
    ('config' | 'init', variant, k, 0) and ('segment', variant, k, end)."""
    jobs = set()
    for m in re.finditer(r"Writing the run configuration of population (\S+), realization (\d+)", out):
        jobs.add(("config", m.group(1), int(m.group(2)), 0))
    for m in re.finditer(r"Initial population \(N0 monomers\) of population (\S+), realization (\d+)", out):
        jobs.add(("init", m.group(1), int(m.group(2)), 0))
    for m in re.finditer(r"Segment of population (\S+), realization (\d+): events (\d+) -> (\d+)", out):
        jobs.add(("segment", m.group(1), int(m.group(2)), int(m.group(4))))
    return jobs


def committed_chain_jobs(files, rel):
    """The chain jobs whose outputs are among the committed files."""
    jobs = set()
    for f in files:
        if "/work/" in f:  # a checkpoint: its segment is still to run
            continue
        m = re.fullmatch(re.escape(rel) + r"/([^/]+)/r(\d+)/(config\.json|snapshots/e(\d{7})\.h5|progress/e(\d{7})\.json)", f)
        check(m, f"unexpected committed file {f}")
        pop, k = m.group(1), int(m.group(2))
        if m.group(3) == "config.json":
            jobs.add(("config", pop, k, 0))
        else:
            end = int(m.group(4) or m.group(5))
            jobs.add(("init", pop, k, 0) if end == 0 else ("segment", pop, k, end))
    return jobs


def t_clone(c):
    """A run committed to git (as results/reference is) continues from a fresh clone: the
    clone's files have other modification times (scrambled here: config.json the newest, the
    chain in reverse order) and there is no .snakemake, yet the finished segments are not run
    again (their files byte for byte as committed, no log of theirs), the run continues with
    the next segment and ends with the result of the original folder's own continuation.
    Before the commit the run is stopped by SIGTERM in mid-segment (as a session's end stops
    the reference run): the repository's .gitignore files let only the verified finished
    segments and the checkpoint of the stopped one in (workflow/scripts/chain_state.py files),
    and the clone continues the stopped segment from that checkpoint."""
    cfg = load_cfg("tiny_clone.yaml")
    base = c.fresh("clone")
    orig, clone = os.path.join(base, "orig"), os.path.join(base, "clone")
    rel = os.path.join("results", cfg["run"])
    os.makedirs(os.path.join(orig, rel))
    git(orig, "init", "-q")
    with open(os.path.join(orig, ".git", "info", "exclude"), "a") as f:
        f.write("/sigterm.log\n")  # run_until's log of the workflow's output
    # The repository's ignore files, with the reference run's name replaced by this run's.
    root_ignore = open(os.path.join(c.src, ".gitignore")).read()
    check("!/results/reference/\n" in root_ignore, ".gitignore does not let results/reference/ in")
    open(os.path.join(orig, ".gitignore"), "w").write(root_ignore.replace("!/results/reference/", f"!/{rel}/"))
    shutil.copy(os.path.join(c.src, "results", "reference", ".gitignore"), os.path.join(orig, rel, ".gitignore"))
    # 1) Run, stopped by SIGTERM to the process group in the middle of A's third segment.
    ra = os.path.join(orig, rel, "A", "r0")
    run_until(c, orig, cfg, intermediate_at_least(os.path.join(ra, "work", "e0000030"), 25), signal.SIGTERM, "sigterm")
    check(not os.path.exists(os.path.join(ra, "progress", "e0000030.json"))
          and not os.path.exists(os.path.join(ra, "snapshots", "e0000030.h5")), "the stopped segment left its output")
    att = json.load(open(os.path.join(ra, "work", "e0000030", "attempts.json")))
    check([t["status"] for t in att] == ["terminated"], f"the stopped segment's attempts: {att}")
    # 2) What is committed: `git add -A` under the ignore files stages exactly the verified files
    #    of every chain (config, snapshots and records of finished segments; no work/, logs,
    #    temporaries, records without their snapshot).
    lister = [PY, os.path.join(c.src, "workflow", "scripts", "chain_state.py"), "files", rel]
    verified = subprocess.run(lister, cwd=orig, capture_output=True, text=True, check=True).stdout.split()
    check(os.path.join(rel, "A", "r0", "progress", "e0000020.json") in verified
          and not any(f.startswith(os.path.join(rel, "A", "r0", x, "e0000030")) for x in ("snapshots", "progress")
                      for f in verified), f"verified files: {verified}")
    # the stopped segment's checkpoint: its segment.json, attempts, event costs and last snapshot
    cpw = os.path.join(rel, "A", "r0", "work", "e0000030")
    cp = sorted(os.path.basename(f) for f in verified if f.startswith(cpw + "/"))
    snaps = [x for x in cp if re.fullmatch(r"e\d{7}\.h5", x)]
    cp_event = int(snaps[0][1:8]) if len(snaps) == 1 else -1
    check(cp_event >= 25 and sorted(set(cp) - set(snaps)) == ["attempts.json", "events.json", "segment.json"],
          f"the stopped segment's checkpoint: {cp}")
    check(all(re.fullmatch(r"(segment|attempts|events)\.json|e\d{7}\.h5|ck\d{7}\.json", os.path.basename(f))
              for f in verified if "/work/" in f), f"other work/ files listed: {verified}")
    # The ignore files let in those kinds only: `git add -A` would stage the listed files and at
    # most an older intermediate snapshot of a checkpoint (the stop came before its removal).
    ignores = {".gitignore", os.path.join(rel, ".gitignore")}
    would = {ln[5:-1] for ln in git(orig, "add", "-A", "--dry-run").splitlines()}
    extra = would - set(verified) - ignores
    check(set(verified) | ignores <= would and all(re.fullmatch(re.escape(rel) + r"/[AB]/r0/work/e\d{7}/e\d{7}\.h5", f)
                                                    for f in extra),
          f"the ignore files let in other files than the verified ones: extra {sorted(extra)}, "
          f"missing {sorted(set(verified) | ignores - would)}")
    git(orig, "add", *ignores)
    st = subprocess.run([PY, os.path.join(c.src, "workflow", "scripts", "chain_state.py"), "stage", rel], cwd=orig,
                        capture_output=True, text=True)
    check(st.returncode == 0, f"chain_state.py stage failed: {st.stdout}{st.stderr}")
    staged = set(git(orig, "diff", "--cached", "--name-only").split())
    want = set(verified) | ignores
    check(staged == want, f"staged files differ from the verified ones: extra {sorted(staged - want)}, "
                          f"missing {sorted(want - staged)}")
    git(orig, "commit", "-q", "-m", "a piece of the run")
    committed = {f: open(os.path.join(orig, f), "rb").read() for f in verified}
    n_seg = sum(1 for f in verified if "/progress/" in f)
    print(f"  committed {len(verified)} files ({n_seg} finished segments, the checkpoint at event {cp_event}); "
          "the tools' copies, logs and the rest ignored")
    # 3) A fresh clone with scrambled modification times.
    git(base, "clone", "-q", orig, clone)
    check(not os.path.exists(os.path.join(clone, ".snakemake")), "the clone has Snakemake metadata")
    t0 = time.time_ns()
    for i, f in enumerate(verified):  # in chain order per chain: the later, the older
        os.utime(os.path.join(clone, f), ns=(t0, t0 - i * 1_000_000_000))
    # 3a) The dry run plans none of the committed outputs again (without the repair of the
    #     modification times, every segment is planned: its input is newer than its output).
    p = c.smk(clone, cfg["_path"], ["-n", "summary"])
    done_jobs = committed_chain_jobs(verified, rel)
    planned = planned_chain_jobs(p.stdout)
    check(planned and not planned & done_jobs, f"the dry run in the clone plans committed jobs again: "
                                              f"{sorted(planned & done_jobs)}\n{p.stdout[-3000:]}")
    all_segments = {("segment", v, 0, b) for v in variant_names(cfg) for b in expected_bounds(cfg, v)[0][1:]}
    check(planned == all_segments - done_jobs, f"the dry run plans {sorted(planned)}, expected the "
                                               f"segments not committed {sorted(all_segments - done_jobs)}")
    check("restored the modification-time order" in p.stdout + p.stderr, "the workflow does not say it repaired times")
    # 3b) A configuration that differs from the committed one is refused (the clone has no
    #     record of config.json, so Snakemake could not see the change); in the original
    #     folder Snakemake has one and plans the chain again (not refused).
    other = dict(cfg)
    other.pop("_path")
    other["model"] = {"config_version": 1, "system": {"n0": 22}, "dem": {"model": "ballistic"}}
    other_path = os.path.join(base, "other.yaml")
    yaml.safe_dump(other, open(other_path, "w"))
    p = c.smk(clone, other_path, ["-n", "summary"], expect_ok=False)
    line = next((ln for ln in (p.stdout + p.stderr).splitlines() if "config.json" in ln and "system.n0" in ln), "")
    check(p.returncode != 0 and "delete" in line, f"a changed configuration is not refused in the clone:\n"
                                                  f"{(p.stdout + p.stderr)[-2000:]}")
    print(f"  changed configuration refused: {line.strip()[:160]}")
    p = c.smk(orig, other_path, ["-n", "summary"])
    check(("segment", "A", 0, 10) in planned_chain_jobs(p.stdout),
          "in the original folder a changed configuration does not rerun the chain")
    # 4) The real run in the clone continues: the finished segments unchanged byte for byte and
    #    never run (no log of theirs: logs are not committed), every other segment run.
    c.smk(clone, cfg["_path"], ["summary"])
    for f, data in committed.items():
        if "/work/" in f:  # the checkpoint is used up: its segment finished and removed its folder
            check(not os.path.exists(os.path.join(clone, f)), f"{f} is still there after its segment finished")
            continue
        check(open(os.path.join(clone, f), "rb").read() == data, f"{f} changed in the clone")
    logs = {os.path.basename(x) for x in glob.glob(os.path.join(clone, rel, "logs", "segment", "*.log"))}
    bounds = expected_bounds(cfg)[0]
    for pop in variant_names(cfg):
        for b in bounds[1:]:
            done = os.path.join(rel, pop, "r0", "progress", f"e{b:07d}.json") in committed
            ran = f"{pop}_r0_e{b:07d}.log" in logs
            check(ran != done, f"{pop} segment -> {b}: committed {done}, run in the clone {ran}")
    rec = json.load(open(os.path.join(clone, rel, "A", "r0", "progress", "e0000030.json")))
    check(rec["resumed_from_event"] == cp_event and [t["status"] for t in rec["attempts"]] == ["terminated", "finished"]
          and rec["tools_same_for_all_events"] is True,
          f"the clone's segment -> 30 did not continue from the committed checkpoint at {cp_event}: "
          f"resumed from {rec['resumed_from_event']}, attempts {rec['attempts']}")
    # 4b) Staging the clone's state: the checkpoint's folder is gone (its segment finished), so
    #     `chain_state.py stage` takes its files out of the index and adds the new segments.
    st = subprocess.run([PY, os.path.join(c.src, "workflow", "scripts", "chain_state.py"), "stage", rel], cwd=clone,
                        capture_output=True, text=True)
    check(st.returncode == 0, f"chain_state.py stage failed: {st.stdout}{st.stderr}")
    status = git(clone, "diff", "--cached", "--name-status")
    gone = {ln.split("\t")[1] for ln in status.splitlines() if ln.startswith("D\t")}
    check(gone == {f for f in verified if "/work/" in f} and not git(clone, "ls-files", "--", f"{rel}/*/r*/work"),
          f"staged after the clone's run:\n{status}")
    check(os.path.join(rel, "A", "r0", "progress", "e0000030.json") in
          {ln.split("\t")[1] for ln in status.splitlines() if ln.startswith("A\t")}, f"not staged: the new segments\n{status}")
    # Every record has each event's pair sizes, outcome and cost (docs/workflow.md "Outputs").
    for pr in glob.glob(os.path.join(clone, rel, "*", "r0", "progress", "e*.json")):
        r = json.load(open(pr))
        cols = r["event_costs_columns"]
        rows = [dict(zip(cols, x)) for x in r["event_costs"]]
        outc = {}
        for x in rows:
            outc[x["outcome"]] = outc.get(x["outcome"], 0) + 1
        check([x["event"] for x in rows] == list(range(r["start"], r["end"])) and outc == r["outcomes"]
              and all(x["size_i"] >= 1 and x["size_j"] >= 1 and x["wall_s"] >= x["dem_wall_s"] >= 0
                  and x["dem_cpu_s"] > 0 for x in rows),
              f"{pr}: event costs {rows}")
        tools = r.get("tools", {})
        check(sorted(tools) == ["dem-encounter", "mc-schedule", "population-update"]
              and all(len(t["sha256"]) == 64 and os.path.isabs(t["path"]) and t["version"].startswith("shearagg")
                      for t in tools.values()), f"{pr}: tools {tools}")
    p = c.smk(clone, cfg["_path"], ["-n", "summary"])
    check("Nothing to be done" in p.stdout + p.stderr, f"the clone has work left after its run:\n{p.stdout[-2000:]}")
    # 5) The original folder resumes its stopped segment from work/; both end with the same result.
    c.smk(orig, cfg["_path"], ["summary"])
    att = json.load(open(os.path.join(ra, "progress", "e0000030.json")))["attempts"]
    check([t["status"] for t in att] == ["terminated", "finished"], f"segment -> 30 attempts {att}")
    n = compare_runs(orig, clone, cfg, "the original folder's continuation")
    print(f"  the clone continued from {n_seg} committed segments and equals the original's continuation "
          f"({n} snapshots, histories, tables, fits, summary)")


# ---------------------------------------------------------------- variants
def t_variants(c):
    """tiny_variants.yaml: A (its own 30 events), and B at 5 and 10 1/s (60 events). Every
    output as in e2e, for every variant; the two B variants share their seed, and with the ballistic resolver (geometry
    only) the same random streams give the same events in gammadot t: the histories agree
    event by event, and the times in s differ by the ratio of the shear rates."""
    d = c.fresh("variants")
    cfg = load_cfg("tiny_variants.yaml")
    t0 = time.time()
    c.smk(d, cfg["_path"])
    print(f"  tiny variants run: {time.time() - t0:.1f} s")
    check_run(c, d, cfg)
    run = os.path.join(d, "results", cfg["run"])
    conf = {v: json.load(open(os.path.join(run, v, "r0", "config.json"))) for v in variant_names(cfg)}
    check(conf["B_5"]["system"]["shear_rate"] == 5.0 and conf["B_10"]["system"]["shear_rate"] == 10.0,
          "the override did not reach the run configuration")
    check(conf["B_5"]["seed"] == conf["B_10"]["seed"] != conf["A"]["seed"], "seeds of the variants")
    b5, b10 = conf["B_5"], conf["B_10"]
    b5["system"].pop("shear_rate"), b10["system"].pop("shear_rate")
    check(b5 == b10, "the B variants' configurations differ in more than the shear rate")
    h = {v: D_read_history(os.path.join(run, v, "r0", "history.csv")) for v in ("B_5", "B_10")}
    check(h["B_5"]["outcome"] == h["B_10"]["outcome"] and h["B_5"]["n_aggregates"] == h["B_10"]["n_aggregates"],
          "the B variants' event sequences differ")
    # Same draws, rates proportional to gammadot: equal gammadot t, time in s in the ratio 2.
    # The sums of ~60 waiting times are rounded in another order: 1e-12 relative.
    for col, ratio in (("gammadot_t", 1.0), ("time_s", 2.0)):
        a5, a10 = np.array(h["B_5"][col], float), np.array(h["B_10"][col], float)
        check(np.allclose(a5, ratio * a10, rtol=1e-12, atol=0), f"{col}: B_5 is not {ratio} x B_10")
    s = json.load(open(os.path.join(run, "summary.json")))
    check({v: r["population"] for v, r in s["variants"].items()} == {"A": "A", "B_5": "B", "B_10": "B"},
          "summary: variants and their populations")
    # A's own length: its chain ends at 30 (check_run checked its files), and the summary's
    # AR sample (ar_event null = the last event) is at each variant's own last event.
    check(not os.path.exists(os.path.join(run, "A", "r0", "snapshots", "e0000060.h5")), "A ran past its 30 events")
    check({v: r["aspect_ratio"]["event"] for v, r in s["variants"].items()} == {"A": 30, "B_5": 60, "B_10": 60},
          "summary: the AR events are not the variants' own last events")
    html = open(os.path.join(run, "report.html"), encoding="utf-8").read()
    check(all(f"<td>{v}</td>" in html for v in variant_names(cfg)), "report.html does not list every variant")
    # stop_at_event: the outputs at a common earlier event from the same chains, no segment run.
    p = c.smk(d, cfg["_path"], ["-n"], config=["stop_at_event=30"])
    check(not any(j[0] == "segment" for j in planned_chain_jobs(p.stdout)) and "Headline numbers" in p.stdout,
          f"stop_at_event=30 plans segments, or not the summary:\n{p.stdout[-2000:]}")
    c.smk(d, cfg["_path"], config=["stop_at_event=30"])
    s = json.load(open(os.path.join(run, "summary.json")))
    check({v: r["events_simulated"] for v, r in s["variants"].items()} == {v: [30] for v in variant_names(cfg)},
          f"stop_at_event=30: summary events {[r['events_simulated'] for r in s['variants'].values()]}")
    print("  3 variants: outputs complete; B at 5 and 10 1/s: same events, time scaled by 2; "
          "stop_at_event=30 remakes the outputs at event 30")


def D_read_history(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return {k: [r[k] for r in rows] for k in rows[0]}


# ---------------------------------------------------------------- chain ends
def first_end(hist, rule_g, min_events, bounds):
    """The event at which a chain ends by the rule, from its full history: the first segment
    boundary b >= min_events whose state (history row b) has gammadot t >= rule_g."""
    t = {int(e): float(g) for e, g in zip(hist["events_done"], hist["gammadot_t"])}
    return next((b for b in bounds if b >= min_events and t[b] >= rule_g), bounds[-1])


def t_chain_state(c):
    """workflow/scripts/chain_state.py on a chain made by hand (no tools run): a segment stopped
    in its first event has no intermediate snapshot, and its checkpoint is dem-encounter's
    checkpoint of that event, ck<start>.json, with segment.json and attempts.json; later in
    the segment the checkpoint is the last intermediate snapshot with the ck of its event
    (an older ck no longer). `stage` commits exactly the verified files and the checkpoint,
    and takes a checkpoint file out of the index when the checkpoint moves on."""
    d = c.fresh("chain_state")
    rel = os.path.join("runs", "X", "r0")
    rd = os.path.join(d, rel)
    for sub in ("snapshots", "progress", os.path.join("work", "e0000020")):
        os.makedirs(os.path.join(rd, sub))

    def write(path, data):
        with open(os.path.join(rd, path), "wb") as f:
            f.write(data)
        return os.path.join(rd, path)

    def sha(path):
        return hashlib.sha256(open(path, "rb").read()).hexdigest()

    cfg_p = write("config.json", b'{"seed": 1}\n')
    s0 = write(os.path.join("snapshots", "e0000000.h5"), b"snapshot 0")
    s10 = write(os.path.join("snapshots", "e0000010.h5"), b"snapshot 10")
    rec = write(os.path.join("progress", "e0000010.json"), json.dumps({
        "format": "shearagg-segment-record", "format_version": 4, "start": 0, "end": 10,
        "inputs": {"config_sha256": sha(cfg_p), "start_snapshot_sha256": sha(s0)},
        "snapshot_sha256": sha(s10)}).encode())
    w = os.path.join("work", "e0000020")
    seg = write(os.path.join(w, "segment.json"), json.dumps({
        "start": 10, "end": 20, "config_sha256": sha(cfg_p), "start_snapshot_sha256": sha(s10)}).encode())
    att = write(os.path.join(w, "attempts.json"), b'[{"status": "terminated"}]')
    tool = [PY, os.path.join(c.src, "workflow", "scripts", "chain_state.py")]

    def run(cmd):
        p = subprocess.run(tool + [cmd, "runs"], cwd=d, capture_output=True, text=True)
        check(p.returncode == 0, f"chain_state.py {cmd}: {p.stdout}{p.stderr}")
        return p.stdout

    def listed():
        return {os.path.join(d, f) for f in run("files").split()}

    chain = {cfg_p, s0, s10, rec}
    # 1) Stopped before dem-encounter wrote a checkpoint: nothing in work/ is worth keeping.
    check(listed() == chain, f"files without a checkpoint: {sorted(listed())}")
    check("checkpoint" not in run("show"), "show names a checkpoint that is not there")
    # 2) Stopped in the segment's first event (event 10) after its encounter's checkpoint.
    ck10 = write(os.path.join(w, "ck0000010.json"), b'{"t": 4.5}')
    write(os.path.join(w, "enc0000010.h5.tmp"), b"partial")  # a temporary: never listed
    check(listed() == chain | {seg, att, ck10}, f"files of a first-event checkpoint: {sorted(listed())}")
    out = run("show")
    check("segment 10 -> 20 has a checkpoint in work/ at event 10 (its first event's encounter checkpointed)" in out,
          f"show: {out}")
    git(d, "init", "-q")
    run("stage")
    staged = {os.path.join(d, f) for f in git(d, "diff", "--cached", "--name-only").split()}
    check(staged == chain | {seg, att, ck10}, f"staged: {sorted(staged)}")
    git(d, "commit", "-q", "-m", "first-event checkpoint")
    # 3) Later: events 10-12 done (intermediate snapshot 13) and event 13's encounter
    #    checkpointed; ck0000010 is from an older attempt and no longer the checkpoint.
    s13 = write(os.path.join(w, "e0000013.h5"), b"snapshot 13")
    ev = write(os.path.join(w, "events.json"), b"[]")
    ck13 = write(os.path.join(w, "ck0000013.json"), b'{"t": 12.5}')
    check(listed() == chain | {seg, att, ev, ck13, s13}, f"files of a later checkpoint: {sorted(listed())}")
    check("at event 13 (events 10-12 done)" in run("show"), "show does not name events 10-12 as done")
    run("stage")
    status = git(d, "diff", "--cached", "--name-status", "--no-renames")
    check({ln.split("\t")[1] for ln in status.splitlines() if ln.startswith("D\t")} == {os.path.relpath(ck10, d)}
          and {os.path.join(d, f) for f in git(d, "ls-files").split()} == chain | {seg, att, ev, ck13, s13},
          f"staged after the checkpoint moved on:\n{status}")
    print("  a first-event checkpoint (ck<start>.json) is listed, shown and staged; a later one replaces it")


def t_chain_end(c):
    """tiny_chain_end.yaml: each chain ends at the first segment boundary at or after
    end_min_events where its gammadot t has reached end_gammadot_t. Against the same run
    without the rule (made here): the chains end where the rule, applied to the full chains'
    histories, says; every snapshot up to the end is the full chain's; the segments after it
    are byte copies of the end with records naming it; the history, the summary's events and
    the fit count each snapshot once. Raising the rule removes the copies and each chain
    continues to the full chain's state at its new end."""
    cfg = load_cfg("tiny_chain_end.yaml")
    g, e_min = float(cfg["end_gammadot_t"]), int(cfg["end_min_events"])
    full = dict(cfg)
    full.pop("_path"), full.pop("end_gammadot_t"), full.pop("end_min_events")
    df, d = c.fresh("chain_end_full"), c.fresh("chain_end")
    full_path = os.path.join(df, "full.yaml")
    with open(full_path, "w") as f:
        yaml.safe_dump(full, f)
    c.smk(df, full_path)
    c.smk(d, cfg["_path"])
    run_f, run = os.path.join(df, "results", cfg["run"]), os.path.join(d, "results", cfg["run"])
    bounds, _ = expected_bounds(cfg, "A")
    hist_f = {k: D_read_history(os.path.join(run_f, "A", f"r{k}", "history.csv")) for k in range(cfg["realizations"])}
    ends = {k: first_end(hist_f[k], g, e_min, bounds) for k in hist_f}
    check(len(set(ends.values())) > 1 and all(e < cfg["events"] for e in ends.values()),
          f"the test config should end its chains early at different events: {ends}")

    def snap(r, k, n):
        return os.path.join(r, "A", f"r{k}", "snapshots", f"e{n:07d}.h5")

    for k, end in ends.items():
        for b in bounds:
            if b <= end:
                check(same_data(snapshot_data(snap(run, k, b)), snapshot_data(snap(run_f, k, b))),
                      f"r{k}: the snapshot at event {b} (before the chain's end at {end}) differs from the full chain's")
                continue
            check(sha256_file(snap(run, k, b)) == sha256_file(snap(run, k, end)),
                  f"r{k}: e{b:07d}.h5 is not a copy of the snapshot at the chain's end {end}")
            rec = json.load(open(os.path.join(run, "A", f"r{k}", "progress", f"e{b:07d}.json")))
            ended = rec.get("chain_ended") or {}
            check(ended.get("at_event") == end and ended.get("end_gammadot_t") == g and rec["outcomes"] == {}
                  and rec["event_costs"] == [], f"r{k}: the record of segment -> {b} does not name the end {end}: {ended}")
        hist = D_read_history(os.path.join(run, "A", f"r{k}", "history.csv"))
        check(len(hist["events_done"]) == end + 1, f"r{k}: history has {len(hist['events_done'])} rows, not {end + 1}")
    s = json.load(open(os.path.join(run, "summary.json")))["variants"]["A"]
    check(s["events_simulated"] == [ends[k] for k in sorted(ends)], f"summary events {s['events_simulated']}, ends {ends}")
    # the fit: the aggregates with P >= min_size of each chain's own snapshots at the fitting events
    every, mins = cfg["analysis"]["fractal_every"], cfg["analysis"]["fractal_min_size"]
    rows = 0
    for k, end in ends.items():
        for n in range(every, end + 1, every):
            with open(os.path.join(run, "A", f"r{k}", "morphology", f"e{n:07d}.csv")) as f:
                rows += sum(1 for r in csv.DictReader(f) if int(r["P"]) >= mins)
    fit = json.load(open(os.path.join(run, "A", "fractal_fit.json")))
    check(fit["n_aggregates"] == rows == s["fractal"]["n"]["rows"],
          f"the fit has {fit['n_aggregates']} aggregates, the summary {s['fractal']['n']['rows']}, the own snapshots {rows}")
    p = c.smk(d, cfg["_path"], ["-n"])
    check("Nothing to be done" in p.stdout + p.stderr, "a dry run after the run still plans jobs")
    out = subprocess.run([PY, os.path.join(c.src, "workflow", "scripts", "progress.py"), run],
                         capture_output=True, text=True).stdout
    check(all(f"ended at event {e}" in out for e in ends.values()), f"progress.py does not show the ends:\n{out}")
    # A later end: the copies go, each chain continues from where it ended.
    g2 = max(float(hist_f[k]["gammadot_t"][ends[k]]) for k in ends) + 1.0
    ends2 = {k: first_end(hist_f[k], g2, e_min, bounds) for k in hist_f}
    check(all(ends2[k] > ends[k] for k in ends), f"the raised rule does not move every end: {ends} -> {ends2}")
    c.smk(d, cfg["_path"], config=[f"end_gammadot_t={g2!r}"])
    for k, end in ends2.items():
        check(same_data(snapshot_data(snap(run, k, end)), snapshot_data(snap(run_f, k, end))),
              f"r{k}: after raising the rule, the snapshot at its new end {end} differs from the full chain's")
        rec = json.load(open(os.path.join(run, "A", f"r{k}", "progress", f"e{end:07d}.json")))
        check("chain_ended" not in rec, f"r{k}: the segment -> {end} was passed through, not run")
    s = json.load(open(os.path.join(run, "summary.json")))["variants"]["A"]
    check(s["events_simulated"] == [ends2[k] for k in sorted(ends2)], f"summary events {s['events_simulated']} after raising")
    print(f"  chains ended at {ends} (end_gammadot_t {g:g}), as the full chains' histories say; copies after the "
          f"end; raised to {g2:.6g}: continued to {ends2}, equal to the full chains")


# ---------------------------------------------------------------- SLURM
def free_port_pair():
    """Two consecutive free TCP ports (slurmctld, slurmd) on localhost."""
    import socket
    for _ in range(200):
        with socket.socket() as a:
            a.bind(("127.0.0.1", 0))
            port = a.getsockname()[1]
            if port > 65000:
                continue
            with socket.socket() as b:
                try:
                    b.bind(("127.0.0.1", port + 1))
                except OSError:
                    continue
            return port
    raise Fail("no two consecutive free ports")


def t_slurm(c):
    """tiny_slurm.yaml locally and through workflow/profiles/slurm on a one-node SLURM
    started by tools/slurm-local.sh (root; slurm-wlm and munge): identical results."""
    if os.geteuid() != 0:
        raise Fail("needs root to start the one-node SLURM (tools/slurm-local.sh)")
    cfg = load_cfg("tiny_slurm.yaml")
    base = c.fresh("slurm")
    local, viaslurm = os.path.join(base, "local"), os.path.join(base, "slurm")
    script = os.path.join(c.src, "tools", "slurm-local.sh")
    env = dict(os.environ, SHEARAGG_SLURM_DIR=os.path.join(base, "cluster"), SHEARAGG_SLURM_PORT=str(free_port_pair()))
    env.pop("USER", None)  # the script must provide it (Snakemake 7.21 reads $USER)
    t0 = time.time()
    c.smk(local, cfg["_path"], timeout=1800)
    t_local = time.time() - t0
    p = subprocess.run(["bash", script, "start"], env=env, capture_output=True, text=True, timeout=600)
    check(p.returncode == 0, f"slurm-local.sh start failed: {p.stdout}{p.stderr}")
    try:
        exports = subprocess.run(["bash", script, "env"], env=env, capture_output=True, text=True, check=True).stdout
        for m in re.finditer(r"^export (\w+)=(.*)$", exports, re.M):
            env[m.group(1)] = m.group(2)
        check("SLURM_CONF" in env and "USER" in env, f"slurm-local.sh env printed {exports!r}")
        os.makedirs(viaslurm)
        cmd = c.smk_cmd(viaslurm, cfg["_path"], ["--profile", os.path.join(c.src, "workflow", "profiles", "slurm")])
        t0 = time.time()
        q = subprocess.run(cmd, capture_output=True, text=True, timeout=3600, env=env)
        t_slurm = time.time() - t0
        check(q.returncode == 0, f"snakemake --profile slurm failed (exit {q.returncode}):\n{q.stdout[-3000:]}\n{q.stderr[-6000:]}")
        # The jobs did go through SLURM: one sbatch log per submitted job.
        submitted = len(re.findall(r"has been submitted with SLURM jobid", q.stdout + q.stderr))
        logs = glob.glob(os.path.join(viaslurm, ".snakemake", "slurm_logs", "*", "*.log"))
        check(submitted >= 10 and len(logs) == submitted, f"{submitted} SLURM submissions, {len(logs)} SLURM logs")
    finally:
        p = subprocess.run(["bash", script, "stop"], env=env, capture_output=True, text=True, timeout=120)
        if p.returncode != 0:
            print(f"  slurm-local.sh stop: {p.stdout}{p.stderr}", file=sys.stderr)
    n = compare_runs(local, viaslurm, cfg, "the local run")
    listed = c.smk(local, cfg["_path"], ["--summary"]).stdout.splitlines()[1:]
    files = [ln.split("\t")[0] for ln in listed if "\t" in ln]
    check(len(files) > 20, f"snakemake --summary lists only {len(files)} files")
    for f in files:
        check(os.path.exists(os.path.join(viaslurm, f)), f"the SLURM run lacks {f}")
    print(f"  local run {t_local:.1f} s, SLURM run {t_slurm:.1f} s ({submitted} SLURM jobs); "
          f"{n} snapshots, histories, tables, fits and summary identical; {len(files)} outputs present")


TESTS = {"dryrun": t_dryrun, "lint": t_lint, "schema": t_schema, "e2e": t_e2e, "e2e-dem": t_e2e_dem,
         "resume": t_resume, "slurm": t_slurm, "variants": t_variants, "clone": t_clone,
         "chain-end": t_chain_end, "chain-state": t_chain_state}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("check", choices=sorted(TESTS))
    ap.add_argument("--source", required=True, help="project source folder")
    ap.add_argument("--bin", required=True, help="folder of the shearagg executables")
    ap.add_argument("--work", required=True, help="scratch folder (emptied per check)")
    a = ap.parse_args()
    c = Ctx(a)
    for t in ("mc-schedule", "dem-encounter", "population-update", "analyze-morphology", "fit-fractal"):
        if not os.access(os.path.join(c.bin, t), os.X_OK):
            print(f"test_workflow: {os.path.join(c.bin, t)} is missing (build the tools first)", file=sys.stderr)
            return 1
    t0 = time.time()
    try:
        rc = TESTS[a.check](c) or 0
    except Fail as e:
        print(f"FAIL ({a.check}): {e}", file=sys.stderr)
        return 1
    except subprocess.TimeoutExpired as e:
        print(f"FAIL ({a.check}): timeout: {e}", file=sys.stderr)
        return 1
    if rc == 0:
        print(f"PASS ({a.check}) in {time.time() - t0:.1f} s")
    return rc


if __name__ == "__main__":
    sys.exit(main())
