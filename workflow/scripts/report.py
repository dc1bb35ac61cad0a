#!/usr/bin/env python3
"""Self-contained HTML report of a run (results/<run>/report.html): the figures (embedded
PNG), the headline numbers, the workflow config and the run configs, the versions of every
tool and library, the seeds and the wall times per realization and segment.

(Snakemake 7.21's own --report downloads its style sheets and scripts; this one needs no network.)
"""
import argparse
import base64
import html
import json
import os
import platform
import shutil
import subprocess
import sys
from datetime import datetime, timezone

import wfdata as D
from wfutil import read_json, write_text

PROG = "report"
TOOLS = ["mc-schedule", "dem-encounter", "population-update", "analyze-morphology", "fit-fractal"]
CAPTIONS = {
    "fig1_mean_size": "Mean aggregate size &lt;P&gt; against &gamma;&#775;t.",
    "fig2_monomer_dimer_fractions": "Number fractions of monomers and dimers against &gamma;&#775;t.",
    "fig3_sauter_diameter": "Sauter diameter d<sub>32</sub> (E27) against &gamma;&#775;t.",
    "fig4_aggregate_pictures": "Aggregates of similar P from both populations.",
    "fig5_coordination": "Mean coordination number against P with the isostatic line 2(P-1)/P.",
    "fig6_trimer_angle": "Mean trimer angle &lt;&theta;&gt; (E22) against P.",
    "fig7_aspect_ratio": "Distribution of the aspect ratio AR (E26).",
    "fig8_mass_size": "Mass-size law P = k<sub>f</sub> (R<sub>g</sub>/a)<sup>d<sub>f</sub></sup> (E28).",
}


def esc(x):
    return html.escape(str(x))


def versions(bin_dir, snakemake_version):
    rows = []
    for t in TOOLS:
        exe = os.path.join(bin_dir, t) if bin_dir else (shutil.which(t) or t)
        try:
            p = subprocess.run([exe, "--version"], capture_output=True, text=True, timeout=30)
            v = (p.stdout or p.stderr).strip() or f"exit code {p.returncode}"
        except (OSError, subprocess.TimeoutExpired) as e:
            v = f"not available ({e})"
        rows.append((t, v, exe))
    rows.append(("snakemake", snakemake_version, ""))
    rows.append(("python", sys.version.split()[0], sys.executable))
    for mod in ("numpy", "scipy", "matplotlib", "h5py", "yaml", "jsonschema"):
        try:
            m = __import__(mod)
            v = getattr(m, "__version__", "?")
            if mod == "h5py":
                v += f" (HDF5 {m.version.hdf5_version})"
        except ImportError:
            v = "not installed"
        rows.append((mod, v, ""))
    rows.append(("platform", platform.platform(), platform.processor() or platform.machine()))
    try:
        src = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
        commit = subprocess.run(["git", "-C", src, "rev-parse", "HEAD"], capture_output=True, text=True,
                                timeout=10).stdout.strip()
        dirty = subprocess.run(["git", "-C", src, "status", "--porcelain"], capture_output=True, text=True,
                               timeout=10).stdout.strip()
        rows.append(("source (git)", (commit or "unknown") + (" + uncommitted changes" if dirty else ""), src))
    except OSError:
        pass
    return rows


def table(header, rows):
    h = "".join(f"<th>{esc(c)}</th>" for c in header)
    b = "".join("<tr>" + "".join(f"<td>{esc(c)}</td>" for c in r) + "</tr>" for r in rows)
    return f"<table><thead><tr>{h}</tr></thead><tbody>{b}</tbody></table>"


def fmt(x, spec=".4g"):
    if x is None:
        return "n/a"
    if isinstance(x, dict) and "mean" in x:
        s = format(x["mean"], spec) if x["mean"] is not None else "n/a"
        return s + (f" &plusmn; {format(x['sd'], spec)}" if x.get("sd") is not None else "")
    if isinstance(x, dict) and "lo" in x:
        return f"[{format(x['lo'], spec)}, {format(x['hi'], spec)}]"
    if isinstance(x, float):
        return format(x, spec)
    return str(x)


SUMMARY_VERSION = 3  # the summary.json format this report reads (workflow/scripts/summary.py)


def ncell(x, what="agg"):
    """The sample size of a headline figure next to it, and the flag when it is below the
    stated minimum (summary.json "samples"; docs/workflow.md "Sample sizes")."""
    n = x.get("n") if isinstance(x, dict) else None
    if not n:
        return ""
    if what == "real":
        text = f"n = {n['realizations']} real. ({n['rows']} agg.)"
    else:
        text = f"n = {n['rows']} rows, {n['distinct_aggregates']} distinct"
    flag = ' <span class="few" title="below the minimum sample size">&#9888; few</span>' if x.get("below_minimum") else ""
    return f'<br><span class="n">{text}</span>{flag}'


MOVIE_EMBED_MAX = 20 * 2 ** 20  # larger movies are linked, not embedded (the report stays openable)


def movies_section(manifests, reason):
    """One chosen encounter per variant (docs/workflow.md "Movies"): the movie embedded
    (video tag with its first frame as poster, or the animated GIF) and linked by its
    relative path, with the still and the trajectory."""
    out = ["<h2>Movies</h2>"]
    if not manifests:
        return out[0] + f"<p>No movies in this run ({esc(reason or 'none made')}).</p>"
    out.append("<p>One encounter per variant, run again with <code>dem-encounter --trajectory</code> from the "
               "stored snapshot before it (runs are deterministic) and rendered by "
               "<code>tools/render-movie.py</code>: viewed along the vorticity axis (flow to the right, gradient "
               "up), aggregate i blue, j orange, &gamma;&#775;t on every frame.</p>")
    for path in manifests:
        m = read_json(path)
        d = os.path.dirname(path)
        with open(os.path.join(d, m["still"]), "rb") as f:
            still = base64.b64encode(f.read()).decode()
        mv = os.path.join(d, m["movie"])
        rel = f"movies/{m['movie']}"
        kind = "video/mp4" if m["movie"].endswith(".mp4") else "image/gif"
        if os.path.getsize(mv) <= MOVIE_EMBED_MAX:
            with open(mv, "rb") as f:
                src = f"data:{kind};base64," + base64.b64encode(f.read()).decode()
        else:
            src = rel
        if kind == "video/mp4":
            player = (f'<video controls loop muted width="640" poster="data:image/png;base64,{still}">'
                      f'<source src="{src}" type="video/mp4">'
                      f'<a href="{esc(rel)}">{esc(rel)}</a></video>')
        else:
            player = f'<img class="movie" src="{src}" alt="movie {esc(m["variant"])}">'
        again = "" if m["reproduced"] else (f' <span class="few">re-run outcome {esc(m["outcome_again"])} differs'
                                            "</span>")
        out.append(
            f'<figure class="movie">{player}<figcaption><b>{esc(m["variant"])}</b>: realization {m["realization"]} '
            f'(seed {m["seed"]}), event {m["event"]}, aggregates {m["pair"][0]} + {m["pair"][1]} '
            f'({m["sizes"][0]} + {m["sizes"][1]} particles), outcome {esc(m["outcome_in_run"])}{again}; '
            f'{m["frames"]} trajectory frames to &gamma;&#775;t = {m["gammadot_t_end"]:.3g}. Chosen as '
            f'{esc(m["rule"])} ({m["candidates"]} candidates). Files: <a href="{esc(rel)}">{esc(rel)}</a>, still '
            f'<a href="movies/{esc(m["still"])}">movies/{esc(m["still"])}</a>, trajectory '
            f'<a href="movies/{esc(m["trajectory"])}">movies/{esc(m["trajectory"])}</a> (+ .h5, ParaView).'
            "</figcaption></figure>")
    return "".join(out)


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--out", required=True)
    ap.add_argument("--run", required=True)
    ap.add_argument("--summary", required=True)
    ap.add_argument("--workflow-config", required=True)
    ap.add_argument("--run-configs", nargs="+", required=True)
    ap.add_argument("--progress", nargs="+", required=True)
    ap.add_argument("--figures", nargs="+", required=True, help="PNG files")
    ap.add_argument("--movies", nargs="*", default=[], help="movie manifests (movies/<variant>.json)")
    ap.add_argument("--no-movies-reason", default="", help="why there are no movies (report text)")
    ap.add_argument("--bin-dir", default="")
    ap.add_argument("--snakemake-version", default="?")
    a = ap.parse_args()
    s = read_json(a.summary)
    if s.get("format") != "shearagg-run-summary" or s.get("format_version") != SUMMARY_VERSION:
        print(f"{PROG}: {a.summary}: format {s.get('format')!r} version {s.get('format_version')!r}, expected "
              f"'shearagg-run-summary' version {SUMMARY_VERSION} (remake it: delete it and rerun the workflow)",
              file=sys.stderr)
        return 3
    with open(a.workflow_config, encoding="utf-8") as f:
        wf_config = f.read()
    pops = s["variants"]
    parts = []
    # headline numbers
    rows = []
    for pop, r in sorted(pops.items()):
        fr = r["fractal"]
        bins = "<br>".join(f"{b['P_min']}&le;P&lt;{b['P_max_exclusive']}: "
                           f"&lt;n<sub>c</sub>&gt; {fmt(b['mean_coordination'], '.3f')}, "
                           f"&lt;&theta;&gt; {fmt(b['mean_theta_deg'], '.1f')}&deg;{ncell(b)}"
                           for b in r["largest_size_bins"])
        ar = r["aspect_ratio"]
        rows.append([pop, str(r["realizations"]), ", ".join(map(str, r["events_simulated"])),
                     fmt(r["final_gammadot_t"], ".4g") + ncell(r["final_gammadot_t"], "real"),
                     fmt(r["final_mean_size"], ".3f") + ncell(r["final_mean_size"], "real"),
                     fmt(r["final_d32_a"], ".3f") + ncell(r["final_d32_a"], "real"),
                     fmt(r["final_monomer_plus_dimer_fraction"], ".3f")
                     + ncell(r["final_monomer_plus_dimer_fraction"], "real"),
                     f"{fmt(fr['d_f'], '.3f')} {fmt(fr['ci95_over_aggregates']['d_f'], '.3f')}" + ncell(fr),
                     f"{fmt(fr['k_f'], '.3f')} {fmt(fr['ci95_over_aggregates']['k_f'], '.3f')}" + ncell(fr),
                     bins, f"{fmt(ar.get('mode'), '.3g')} / {fmt(ar.get('fraction_above_threshold'), '.3f')}"
                     + ncell(ar),
                     fmt(r["wall_time_s"]["mean_per_realization"], ".1f")])
    head = ["variant", "real.", "events", "final γ̇t", "final <P>", "final d32/a", "mono+dimer fraction",
            "d_f [95% CI]", "k_f [95% CI]", "largest size bins", "AR mode / fraction > threshold",
            "wall s / realization"]
    hrow = "".join(f"<th>{esc(c)}</th>" for c in head)
    brow = "".join("<tr>" + "".join(f"<td>{c}</td>" for c in r) + "</tr>" for r in rows)
    parts.append(f"<h2>Headline numbers</h2><table><thead><tr>{hrow}</tr></thead><tbody>{brow}</tbody></table>"
                 "<p>Mean &plusmn; sample standard deviation over realizations. Under every figure its sample "
                 "size: realizations (and aggregates in the final snapshots) for the numbers over realizations; "
                 "table rows and distinct aggregates (rows of one realization with the same P and shape count "
                 "once: an unchanged aggregate in two snapshots, a doubling clone) for the shape statistics. "
                 f"<span class=\"few\">&#9888; few</span> marks a figure from fewer than "
                 f"{s['samples']['min_distinct_aggregates']} distinct aggregates or "
                 f"{s['samples']['min_realizations']} realizations: read it as an indication, not a measurement "
                 f"({len(s['samples']['flagged'])} flagged). Full numbers: <code>summary.json</code>.</p>")
    # figures
    parts.append("<h2>Figures</h2>")
    for png in a.figures:
        name = os.path.splitext(os.path.basename(png))[0]
        with open(png, "rb") as f:
            data = base64.b64encode(f.read()).decode()
        parts.append(f'<figure><img src="data:image/png;base64,{data}" alt="{esc(name)}">'
                     f"<figcaption><b>{esc(name)}</b>: {CAPTIONS.get(name, '')} "
                     f"(PDF: figures/{esc(name)}.pdf)</figcaption></figure>")
    parts.append(movies_section(a.movies, a.no_movies_reason))
    # seeds and wall times
    prog = {}
    for p in a.progress:
        prog.setdefault(D.run_of(p), []).append(read_json(p))
    rows = []
    for (pop, k), recs in sorted(prog.items()):
        recs.sort(key=lambda r: r["end"])
        rows.append([pop, k, recs[0]["seed"], recs[-1]["end"], len(recs), f"{sum(r['wall_s'] for r in recs):.1f}",
                     f"{sum(r['dem_wall_s'] for r in recs):.1f}", f"{recs[-1]['gammadot_t']:.5g}",
                     recs[-1]["largest_P"], recs[-1]["n_doublings"]])
    parts.append("<h2>Realizations: seeds and wall times</h2>" + table(
        ["variant", "k", "seed", "events", "segments", "wall s", "DEM wall s", "final γ̇t", "largest P", "doublings"],
        rows))
    wt = s["wall_time_s"]
    parts.append(f"<p>Sum of the segment jobs' wall times: {wt['sum_of_segment_jobs']:.1f} s; from the first "
                 f"segment's start to the last one's end: {fmt(wt['first_segment_start_to_last_segment_end'], '.1f')}"
                 " s (includes any pause of an interrupted run).</p>")
    seg_rows = []
    for (pop, k), recs in sorted(prog.items()):
        for r in recs:
            seg_rows.append([pop, k, f"{r['start']}-{r['end']}", f"{r['gammadot_t']:.5g}", r["largest_P"],
                             r["n_aggregates"], f"{r['wall_s']:.1f}",
                             "" if r["resumed_from_event"] is None else r["resumed_from_event"],
                             ", ".join(f"{o} {n}" for o, n in sorted(r["outcomes"].items())), r["finished"]])
    parts.append("<details><summary>Every segment</summary>" + table(
        ["variant", "k", "events", "γ̇t", "largest P", "N_a", "wall s", "resumed at", "outcomes", "finished"],
        seg_rows) + "</details>")
    # configuration and versions
    parts.append("<h2>Configuration</h2><p>Workflow configuration (defaults filled in):</p>"
                 f"<pre>{esc(wf_config)}</pre>")
    # The first realization's configuration of every variant (the others differ in the seed only).
    firsts = {}
    for p in sorted(a.run_configs):
        firsts.setdefault(os.path.dirname(os.path.dirname(p)), p)
    for p in sorted(firsts.values()):
        with open(p, encoding="utf-8") as f:
            doc = json.load(f)
        parts.append(f"<details><summary>Run configuration {esc(p)}</summary>"
                     f"<pre>{esc(json.dumps(doc, indent=2, sort_keys=True))}</pre></details>")
    parts.append("<p>Every run configuration is <code>&lt;variant&gt;/r&lt;k&gt;/config.json</code>; they differ "
                 "in population, the variant's model overrides and the seed (seed = seed_base + 1000 p + k for "
                 "realization k of population p: variants of one population share their seeds).</p>")
    parts.append("<h2>Versions</h2>" + table(["component", "version", "path"], versions(a.bin_dir, a.snakemake_version)))
    now = datetime.now(timezone.utc).isoformat(timespec="seconds")
    css = ("body{font-family:sans-serif;max-width:1100px;margin:auto;padding:1em;color:#222}"
           "table{border-collapse:collapse;font-size:85%;margin:0.5em 0}td,th{border:1px solid #bbb;padding:2px 6px;"
           "vertical-align:top}th{background:#eee}img{max-width:100%;border:1px solid #ddd}"
           "figure{margin:1em 0}pre{background:#f6f6f6;padding:0.5em;overflow:auto;font-size:80%}"
           ".n{color:#555;font-size:90%;white-space:nowrap}.few{color:#b00;font-weight:bold;white-space:nowrap}")
    doc = (f"<!DOCTYPE html><html><head><meta charset='utf-8'><title>shearagg run {esc(a.run)}</title>"
           f"<style>{css}</style></head><body><h1>shearagg run <code>{esc(a.run)}</code></h1>"
           f"<p>Monte Carlo population balance of shear-induced aggregation with encounters resolved by "
           f"the DEM resolver <code>{esc(doc_model(a.run_configs[0]))}</code>. Report generated {now}.</p>"
           + "".join(parts) + "</body></html>\n")
    write_text(a.out, doc)
    print(f"{PROG}: wrote {a.out}")
    return 0


def doc_model(path):
    with open(path, encoding="utf-8") as f:
        return json.load(f).get("dem", {}).get("model", "?")


if __name__ == "__main__":
    sys.exit(main())
