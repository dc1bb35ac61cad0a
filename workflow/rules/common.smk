# Configuration, validation, seeds, segment plan and path helpers of the shearagg workflow.
# docs/workflow.md describes every key; workflow/schemas/workflow.schema.yaml is the schema.
import copy
import json
import os
import shutil

import yaml
from snakemake.exceptions import WorkflowError
from snakemake.logging import logger
from snakemake.utils import validate, min_version

min_version("7.21")

WF_DIR = workflow.basedir
SCRIPTS = os.path.join(WF_DIR, "scripts")
SCHEMA = os.path.join(WF_DIR, "schemas", "workflow.schema.yaml")
RUN_SCHEMA = os.path.join(WF_DIR, "schemas", "config.schema.json")
DEFAULT_CONFIG = os.path.normpath(os.path.join(WF_DIR, "..", "config", "quick.yaml"))


# The embedded default is config/quick.yaml, used only when no --configfile is given
# (Snakemake would otherwise deep-merge quick.yaml under the user's file and leak its keys).
if not workflow.overwrite_configfiles:

    configfile: DEFAULT_CONFIG


CONFIG_SOURCE = (
    ", ".join(str(f) for f in workflow.overwrite_configfiles)
    if workflow.overwrite_configfiles
    else DEFAULT_CONFIG
)


def _config_error(key, message):
    raise WorkflowError(
        f"invalid workflow configuration ({CONFIG_SOURCE}): key '{key}': {message}"
    )


def _deep_merge(base, over):
    """base with the keys of over replacing its own, dictionaries merged key by key."""
    out = copy.deepcopy(base)
    for key, value in over.items():
        if isinstance(value, dict) and isinstance(out.get(key), dict):
            out[key] = _deep_merge(out[key], value)
        else:
            out[key] = copy.deepcopy(value)
    return out


def _check_config():
    """Validate config against workflow.schema.yaml (which $refs the tools' config.schema.json).

    A first pass with jsonschema directly gives one clear message naming the key; then
    snakemake.utils.validate validates again and fills in the schema defaults."""
    import jsonschema

    if "variants" in config and "populations" in config:
        _config_error("populations", "give either 'populations' or 'variants' (a variant names its population)")
    for name, v in (config.get("variants") or {}).items():
        over = v.get("model") if isinstance(v, dict) else None
        for key in ("population", "seed", "config_version"):
            if isinstance(over, dict) and key in over:
                _config_error(f"variants.{name}.model.{key}", "not allowed in a variant's model overrides")

    model = config.get("model")
    if isinstance(model, dict):
        for key in ("population", "seed"):
            if key in model:
                _config_error(
                    f"model.{key}",
                    "not allowed here: the workflow sets it per run "
                    "(keys 'populations' and 'seed_base')",
                )
    with open(SCHEMA, encoding="utf-8") as f:
        schema = yaml.safe_load(f)
    resolver = jsonschema.RefResolver(
        "file://" + os.path.abspath(SCHEMA),
        schema,
        handlers={"file": lambda uri: json.load(open(uri[len("file://"):], encoding="utf-8"))},
    )
    validator = jsonschema.Draft7Validator(schema, resolver=resolver)
    error = jsonschema.exceptions.best_match(validator.iter_errors(json.loads(json.dumps(config))))
    if error is not None:
        key = ".".join(str(p) for p in error.absolute_path) or "(top level)"
        _config_error(key, error.message)
    validate(config, SCHEMA)  # the Snakemake validation; fills in the workflow's defaults
    # Snakemake's default filling stops at the $ref (jsonschema switches to a plain validator
    # for a referenced document with its own $schema): fill the run config's defaults here, so
    # every config.json records every parameter. population and seed are set per run.
    with open(RUN_SCHEMA, encoding="utf-8") as f:
        _fill_defaults(json.load(f), config["model"])
    config["model"].pop("population", None)
    config["model"].pop("seed", None)
    # Every variant's run configuration (model + overrides) is a valid document of the
    # tools' schema; the message names the variant's key.
    with open(RUN_SCHEMA, encoding="utf-8") as f:
        run_validator = jsonschema.Draft7Validator(json.load(f))
    for name, v in (config.get("variants") or {}).items():
        doc = _deep_merge(config["model"], v.get("model", {}))
        doc.update(population=v["population"], seed=0)
        error = jsonschema.exceptions.best_match(run_validator.iter_errors(doc))
        if error is not None:
            key = ".".join(str(p) for p in error.absolute_path)
            _config_error(f"variants.{name}.model.{key}", error.message)


def _fill_defaults(schema, instance):
    for key, sub in schema.get("properties", {}).items():
        if key not in instance and "default" in sub:
            instance[key] = copy.deepcopy(sub["default"])
        if isinstance(instance.get(key), dict) and "properties" in sub:
            _fill_defaults(sub, instance[key])


_check_config()

RUN = config["run"]
RUN_DIR = os.path.join(config["results_dir"], RUN)
# The variants of the study (docs/workflow.md): name -> population and model overrides.
# Without `variants`, one per population, named after it. POPS are their names (the
# {population} wildcard and the folder <run>/<name>/ of each).
# A variant may set its own `events` (a run length per variant: e.g. the reference run's A
# reaches its time range long before B); the others run the run's `events`.
if config.get("variants"):
    VARIANTS = {
        n: {"population": v["population"], "model": v.get("model", {}), "events": int(v.get("events", config["events"])),
            "end_gammadot_t": v.get("end_gammadot_t", config["end_gammadot_t"]),
            "end_min_events": int(v.get("end_min_events", config["end_min_events"]))}
        for n, v in config["variants"].items()
    }
else:
    VARIANTS = {p: {"population": p, "model": {}, "events": int(config["events"]),
                    "end_gammadot_t": config["end_gammadot_t"], "end_min_events": int(config["end_min_events"])}
                for p in config["populations"]}
POPS = list(VARIANTS)
NREAL = int(config["realizations"])
REALS = list(range(NREAL))
# stop_at_event ends every variant there at the latest: an interim analysis of a long run.
EVENTS_OF = {
    v: VARIANTS[v]["events"] if config["stop_at_event"] is None else min(VARIANTS[v]["events"], config["stop_at_event"])
    for v in POPS
}
SEG = int(config["segment_events"])
AN = config["analysis"]
RES = config["resources"]
PY = config["python"]
BIN_DIR = os.path.abspath(config["bin_dir"]) if config["bin_dir"] else None


# Settings that do not change any result reach the jobs through the environment, not
# through params (Snakemake reruns a job whose params change): where the executables and
# scripts are, which Python runs the scripts, whether per-event files are kept, and the
# run length shown in progress messages. Cluster jobs re-read this Snakefile, so they get
# the same environment.
if BIN_DIR:
    os.environ["PATH"] = BIN_DIR + os.pathsep + os.environ.get("PATH", "")
os.environ["SHEARAGG_PYTHON"] = PY
os.environ["SHEARAGG_SCRIPTS"] = SCRIPTS
_KEEP = "1" if config["keep_encounters"] else "0"
os.environ["SHEARAGG_KEEP_ENCOUNTERS"] = _KEEP
def _one_or_each(values, sep):
    """One number when every variant has the same, else 'name=number' per variant joined
    by sep (read by run_segment.py and wfdata.PerVariant)."""
    if len(set(values.values())) == 1:
        return str(next(iter(values.values())))
    return sep.join(f"{v}={n}" for v, n in values.items())


os.environ["SHEARAGG_TOTAL_EVENTS"] = _one_or_each(EVENTS_OF, ",")


# Chain ends (docs/workflow.md "Chain ends"): a chain ends at the first segment boundary at or
# after end_min_events where its gammadot t has reached end_gammadot_t. Which segments that
# leaves to run is known only as the chain goes, so every planned segment stays a job and
# run_segment.py copies the chain's last snapshot for those after its end. The rule reaches
# the jobs through the environment ("G@E" or "none" per variant): the segments before a
# chain's end do not depend on it. Passed-through segments of an earlier rule are removed
# before the job graph is built (_restore_committed_chains), so they are made again.
def _chain_end_rule(v):
    g = VARIANTS[v]["end_gammadot_t"]
    return None if g is None else (float(g), VARIANTS[v]["end_min_events"])


def _chain_end_word(v):
    end = _chain_end_rule(v)
    return "none" if end is None else f"{end[0]!r}@{end[1]}"


os.environ["SHEARAGG_CHAIN_END"] = _one_or_each({v: _chain_end_word(v) for v in POPS}, ",")


envvars:
    "PATH",
    "SHEARAGG_PYTHON",
    "SHEARAGG_SCRIPTS",
    "SHEARAGG_KEEP_ENCOUNTERS",
    "SHEARAGG_TOTAL_EVENTS",
    "SHEARAGG_CHAIN_END",


if BIN_DIR and not os.path.isdir(BIN_DIR):
    logger.warning(f"shearagg: bin_dir {BIN_DIR} does not exist (yet); jobs will fail until it is built")


def seed_of(pop, k):
    """Deterministic seed of realization k of population pop (docs/workflow.md)."""
    return int(config["seed_base"]) + 1000 * ["A", "B"].index(pop) + int(k)


def run_config_doc(variant, k):
    """The run configuration of one (variant, realization): model with the variant's
    overrides, its population, and the seed of that population's realization k."""
    if variant not in VARIANTS:
        raise WorkflowError(f"'{variant}' is not a variant of run '{RUN}' (variants: {', '.join(POPS)})")
    v = VARIANTS[variant]
    doc = _deep_merge(config["model"], v["model"])
    doc["population"] = v["population"]
    doc["seed"] = seed_of(v["population"], k)
    return doc


# ------------------------------------------------------------------ segment plan
# Per variant (its own `events`): the final event, the AR event, the sampling and fitting
# events and the segment boundaries. PLAN[v]["prev"][b] is the start of the segment ending at b.
if AN["fractal_every"] % AN["sample_every"] != 0:
    _config_error(
        "analysis.fractal_every",
        f"{AN['fractal_every']} must be a multiple of analysis.sample_every ({AN['sample_every']})",
    )


def _plan(events, name):
    ar = events if AN["ar_event"] is None or AN["ar_event"] > events else int(AN["ar_event"])
    samples = sorted(set(range(AN["sample_every"], events + 1, AN["sample_every"])) | {events, ar})
    fractal = list(range(AN["fractal_every"], events + 1, AN["fractal_every"]))
    every = AN["fractal_every"]
    if not fractal:  # fewer events than fractal_every: fit the last snapshot only
        fractal, every = [events], 0
    bounds = sorted(set(range(0, events + 1, SEG)) | {events} | set(samples))
    prev = {b: a for a, b in zip(bounds[:-1], bounds[1:])}
    if len(prev) > config["max_segments"]:
        _config_error(
            "segment_events",
            f"{len(prev)} segments per realization of {name} exceed max_segments = {config['max_segments']} "
            "(Snakemake 7.21 overflows its recursion on chains of ~480 dependent jobs); "
            "raise segment_events",
        )
    return {"events": events, "ar": ar, "samples": samples, "fractal": fractal, "fractal_every": every,
            "bounds": bounds, "prev": prev}


PLAN = {v: _plan(EVENTS_OF[v], v) for v in POPS}


def _per_variant_arg(key):
    """PLAN[v][key] of every variant as a script argument (wfdata.PerVariant)."""
    return _one_or_each({v: PLAN[v][key] for v in POPS}, " ")


# Movies (docs/workflow.md "Movies"): the variants whose resolver writes a trajectory.
MOV = config["movies"]
MOVIE_VARIANTS = (
    [v for v in POPS if run_config_doc(v, 0)["dem"]["model"] == "stokesian"] if MOV["enabled"] else []
)
MOVIE_EXT = MOV["format"]
if MOVIE_VARIANTS and MOVIE_EXT == "mp4" and not shutil.which("ffmpeg"):
    logger.warning("shearagg: ffmpeg not found: the movies are animated GIFs (movies.format: gif)")
    MOVIE_EXT = "gif"


def movie_files(v):
    d = os.path.join(RUN_DIR, "movies")
    return {
        "trajectory": os.path.join(d, f"{v}.xdmf"),
        "trajectory_h5": os.path.join(d, f"{v}.h5"),
        "movie": os.path.join(d, f"{v}.{MOVIE_EXT}"),
        "still": os.path.join(d, f"{v}.png"),
        "manifest": os.path.join(d, f"{v}.json"),
    }


FIGURES = [
    "fig1_mean_size",
    "fig2_monomer_dimer_fractions",
    "fig3_sauter_diameter",
    "fig4_aggregate_pictures",
    "fig5_coordination",
    "fig6_trimer_angle",
    "fig7_aspect_ratio",
    "fig8_mass_size",
]


# ------------------------------------------------------------------ paths
def ev_tag(n):
    return f"{int(n):07d}"


def rdir(pop, k):
    return os.path.join(RUN_DIR, pop, f"r{k}")


def snapshot(pop, k, n):
    return os.path.join(rdir(pop, k), "snapshots", f"e{ev_tag(n)}.h5")


def progress_file(pop, k, n):
    return os.path.join(rdir(pop, k), "progress", f"e{ev_tag(n)}.json")


def morph_csv(pop, k, n):
    return os.path.join(rdir(pop, k), "morphology", f"e{ev_tag(n)}.csv")


def morph_stats(pop, k, n):
    return os.path.join(rdir(pop, k), "morphology", f"e{ev_tag(n)}.stats.json")


def all_runs():
    return [(p, k) for p in POPS for k in REALS]


def logfile(name):
    return os.path.join(RUN_DIR, "logs", name)


def segment_start(wildcards):
    end = int(wildcards.end)
    if wildcards.population not in PLAN:
        raise WorkflowError(f"'{wildcards.population}' is not a variant of run '{RUN}' (variants: {', '.join(POPS)})")
    plan = PLAN[wildcards.population]
    if end not in plan["prev"]:
        raise WorkflowError(
            f"{snapshot(wildcards.population, wildcards.k, end)}: event {end} is not a segment boundary "
            f"of variant {wildcards.population} of run '{RUN}' "
            f"(boundaries: {plan['bounds'][:5]} ... {plan['bounds'][-1]})"
        )
    return plan["prev"][end]


def segment_runtime(wildcards):
    n = int(wildcards.end) - segment_start(wildcards)
    return int(5 + n * RES["segment_minutes_per_event"])


# ------------------------------------------------------------------ inputs of figures, summary, report
def _histories(w=None):
    return [os.path.join(rdir(p, k), "history.csv") for p, k in all_runs()]


def _morph_at(key):
    """The morphology tables of every chain at its variant's event `key` of PLAN (final: 'events')."""
    return [morph_csv(p, k, PLAN[p][key]) for p, k in all_runs()]


def _fractal_morph():
    return [morph_csv(p, k, n) for p, k in all_runs() for n in PLAN[p]["fractal"]]


def _finals():
    return [snapshot(p, k, PLAN[p]["events"]) for p, k in all_runs()]


def figure_inputs(w):
    f = w.fig
    if f in ("fig1_mean_size", "fig2_monomer_dimer_fractions", "fig3_sauter_diameter"):
        return {"histories": _histories()}
    if f == "fig4_aggregate_pictures":
        return {"morph": _morph_at("events"), "snapshots": _finals()}
    if f in ("fig5_coordination", "fig6_trimer_angle"):
        return {"morph": _morph_at("events")}
    if f == "fig7_aspect_ratio":
        return {"morph": _morph_at("ar")}
    if f == "fig8_mass_size":
        return {
            "morph": _fractal_morph(),
            "fits": [os.path.join(RUN_DIR, p, "fractal_fit.json") for p in POPS],
        }
    raise WorkflowError(f"unknown figure '{f}' (known: {', '.join(FIGURES)})")


def _flag(w, input, name):
    files = figure_inputs(w).get(name, [])
    return f"--{name} " + " ".join(f"'{x}'" for x in files) if files else ""


import snakemake as _snakemake_module


def _progress_all(w=None):
    return [progress_file(p, k, b) for p, k in all_runs() for b in PLAN[p]["bounds"][1:]]


# ------------------------------------------------------------------ orphaned temporaries
# A figure (or summary, report, movie) script killed mid-write leaves its temporary next to
# its output (wfutil.atomic_path: .<stem>.XXXXXXXX.tmp<ext>). The rule that rewrites the
# output removes its own (atomic_path does); in addition a local run removes every one of
# these folders' temporaries when it starts: it holds Snakemake's lock, so no job of
# another run writes there. (Not with a cluster executor: jobs of a killed run may still
# be running on the cluster.)
def _orphan_folders():
    return [RUN_DIR, os.path.join(RUN_DIR, "figures"), os.path.join(RUN_DIR, "movies")]


onstart:
    if workflow.run_local:
        import sys as _sys

        _sys.path.insert(0, SCRIPTS)
        from wfutil import remove_stale_temporaries

        for _folder in _orphan_folders():
            for _p in remove_stale_temporaries(_folder):
                logger.info(f"shearagg: removed {_p}, an orphaned temporary of an interrupted job")


# ------------------------------------------------------------------ committed runs
# A run committed to git (results/reference) continues from a fresh clone (docs/workflow.md,
# "Committed runs"): the clone gives its files arbitrary modification times, and Snakemake
# 7.21 reruns a job whose input is newer than its output (with no .snakemake metadata its
# other rerun triggers do not fire). Before the DAG is built, every chain's finished
# segments are verified by content (the sha256 of config, start snapshot and end snapshot in
# each progress record, workflow/scripts/chain_state.py) and files older than the files they
# were made from get those files' times. A chain's config.json that differs from this
# workflow's configuration stops the run when Snakemake has no record of the file (a clone:
# it could not see the change and would continue the chain with the other configuration).
def _snakemake_has_record(path):
    """Whether .snakemake/metadata records `path` (persistence._record_path of Snakemake 7.21)."""
    from base64 import urlsafe_b64encode

    b64 = urlsafe_b64encode(str(path).encode()).decode()
    parts = [b64[i : i + 254] for i in range(0, len(b64), 254)]
    parts = [*(f"@{s}" for s in parts[:-1]), parts[-1]]
    return os.path.exists(os.path.join(".snakemake", "metadata", *parts))


def _first_difference(a, b, prefix=""):
    if isinstance(a, dict) and isinstance(b, dict):
        for key in sorted(set(a) | set(b)):
            if a.get(key) != b.get(key):
                return _first_difference(a.get(key), b.get(key), f"{prefix}{key}.")
    return (prefix[:-1] or "(top level)", a, b)


def _remove_stale_chain_ends(v, rd):
    """Remove the passed-through segments (run_segment.py: copies of the snapshot where the
    chain ended) that the present end condition would not pass through, because it was
    changed or removed; the chain then goes on from where it ended (copies hold no
    computation)."""
    import glob as _glob

    end_rule = _chain_end_rule(v)
    for rec_path in sorted(_glob.glob(os.path.join(_glob.escape(rd), "progress", "e*.json"))):
        try:
            with open(rec_path, encoding="utf-8") as f:
                ended = json.load(f).get("chain_ended")
        except (OSError, ValueError, AttributeError):
            continue
        if not isinstance(ended, dict):
            continue
        still = end_rule is not None and ended.get("at_event", -1) >= end_rule[1]
        if still and ended.get("gammadot_t", -1) >= end_rule[0]:
            continue
        snap = os.path.join(rd, "snapshots", os.path.basename(rec_path)[:-5] + ".h5")
        for path in (rec_path, snap):
            if os.path.exists(path):
                os.remove(path)
        logger.info(
            f"shearagg: {rec_path}: removed this passed-through segment and its snapshot (the chain ended at event "
            f"{ended.get('at_event')} by end_gammadot_t {ended.get('end_gammadot_t')}, which the configuration no "
            "longer gives); the chain continues from there"
        )


def _restore_committed_chains():
    import sys as _sys

    _sys.path.insert(0, SCRIPTS)
    from chain_state import Chain

    for p, k in all_runs():
        # The chain's full plan as well: with stop_at_event its later committed segments verify too.
        bounds = set(PLAN[p]["bounds"]) | set(_plan(VARIANTS[p]["events"], p)["bounds"])
        rd = rdir(p, k)
        cfg_path = os.path.join(rd, "config.json")
        try:
            with open(cfg_path, encoding="utf-8") as f:
                doc = json.load(f)
        except (OSError, ValueError):
            continue  # not started (or unreadable: run_config rewrites it)
        want = run_config_doc(p, k)
        if doc != want:
            if not _snakemake_has_record(cfg_path):
                key, have, new = _first_difference(doc, want)
                raise WorkflowError(
                    f"{cfg_path}: key '{key}' is {json.dumps(have)} there but {json.dumps(new)} in the "
                    f"workflow configuration ({CONFIG_SOURCE}), and Snakemake has no record of the file "
                    f"(a clone or a copy), so it would continue the chain with another configuration: "
                    f"restore the configuration, or delete {rd}/ to start that realization again"
                )
            continue  # Snakemake's params trigger reruns run_config, then the whole chain
        _remove_stale_chain_ends(p, rd)
        changed = Chain(rd, bounds).repair_mtimes()
        if changed:
            logger.info(
                f"shearagg: {rd}: restored the modification-time order of {len(changed)} committed "
                "file(s) (verified by the sha256 in the progress records)"
            )


from snakemake.common import Mode as _Mode

if workflow.mode == _Mode.default:
    _restore_committed_chains()
