# The Monte Carlo chain of one (population, realization): run config, initial population,
# then segments of mc-schedule -> dem-encounter -> population-update cycles.


rule run_config:
    output:
        os.path.join(RUN_DIR, "{population}", "r{k}", "config.json"),
    params:
        schema=RUN_SCHEMA,
        doc=lambda w: json.dumps(run_config_doc(w.population, w.k), sort_keys=True),
    log:
        logfile("run_config/{population}_r{k}.log"),
    message:
        "Writing the run configuration of population {wildcards.population}, realization {wildcards.k}"
    threads: 1
    resources:
        mem_mb=200,
        runtime=5,
    conda:
        "../envs/shearagg.yaml"
    shell:
        "\"$SHEARAGG_PYTHON\" \"$SHEARAGG_SCRIPTS/write_run_config.py\" --out {output:q} --doc {params.doc:q} "
        "--schema {params.schema:q} > {log:q} 2>&1"


rule init_population:
    input:
        config=os.path.join(RUN_DIR, "{population}", "r{k}", "config.json"),
    output:
        os.path.join(RUN_DIR, "{population}", "r{k}", "snapshots", "e0000000.h5"),
    log:
        logfile("init/{population}_r{k}.log"),
    message:
        "Initial population (N0 monomers) of population {wildcards.population}, realization {wildcards.k}"
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    conda:
        "../envs/shearagg.yaml"
    shell:
        "population-update --init --config {input.config:q} --out {output:q} > {log:q} 2>&1"


rule segment:
    input:
        config=os.path.join(RUN_DIR, "{population}", "r{k}", "config.json"),
        snapshot=lambda w: snapshot(w.population, w.k, segment_start(w)),
    output:
        snapshot=os.path.join(RUN_DIR, "{population}", "r{k}", "snapshots", "e{end}.h5"),
        progress=os.path.join(RUN_DIR, "{population}", "r{k}", "progress", "e{end}.json"),
    wildcard_constraints:
        end="(?!0000000)[0-9]{7}",
    params:
        start=segment_start,
        end=lambda w: int(w.end),
    log:
        logfile("segment/{population}_r{k}_e{end}.log"),
    message:
        "Segment of population {wildcards.population}, realization {wildcards.k}: "
        "events {params.start} -> {params.end}"
    threads: 1
    resources:
        mem_mb=RES["segment_mem_mb"],
        runtime=segment_runtime,
    conda:
        "../envs/shearagg.yaml"
    shell:
        # bin dir (PATH), keep_encounters and the run length come from the environment
        # (common.smk): they do not change the result, so they must not be params.
        "\"$SHEARAGG_PYTHON\" \"$SHEARAGG_SCRIPTS/run_segment.py\" --config {input.config:q} "
        "--snapshot {input.snapshot:q} --start {params.start} --end {params.end} "
        "--out {output.snapshot:q} --progress {output.progress:q} --log {log:q}"
