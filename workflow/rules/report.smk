# summary.json, the resolved workflow config and the self-contained HTML report.

rule workflow_config:
    output:
        os.path.join(RUN_DIR, "workflow_config.yaml"),
    params:
        text=yaml.safe_dump(json.loads(json.dumps(config)), sort_keys=False),
    log:
        logfile("workflow_config.log"),
    message:
        "Recording the resolved workflow configuration of run {RUN}"
    threads: 1
    resources:
        mem_mb=200,
        runtime=5,
    conda:
        "../envs/shearagg.yaml"
    shell:
        "\"$SHEARAGG_PYTHON\" \"$SHEARAGG_SCRIPTS/write_text.py\" {output:q} {params.text:q} > {log:q} 2>&1"


rule summary:
    input:
        histories=_histories(),
        snapshots=_finals(),
        final_morph=_morph_at("events"),
        ar_morph=_morph_at("ar"),
        fractal_morph=_fractal_morph(),
        fits=[os.path.join(RUN_DIR, p, "fractal_fit.json") for p in POPS],
        progress=_progress_all(),
    output:
        os.path.join(RUN_DIR, "summary.json"),
    params:
        opts=(
            f"--run {RUN} --final-event {_per_variant_arg('events')} --ar-event {_per_variant_arg('ar')} "
            f"--ar-min-size {AN['ar_min_size']} --ar-bin-width {AN['ar_bin_width']} "
            f"--ar-threshold {AN['ar_threshold']} --fractal-min-size {AN['fractal_min_size']} "
            f"--min-samples {AN['min_samples']} --min-realizations {AN['min_realizations']}"
        ),
    log:
        logfile("summary.log"),
    message:
        "Headline numbers of run {RUN} -> {output}"
    threads: 1
    resources:
        mem_mb=RES["analysis_mem_mb"],
        runtime=RES["analysis_runtime_min"],
    conda:
        "../envs/shearagg.yaml"
    shell:
        "\"$SHEARAGG_PYTHON\" \"$SHEARAGG_SCRIPTS/summary.py\" --out {output:q} {params.opts} "
        "--histories {input.histories:q} --snapshots {input.snapshots:q} "
        "--final-morph {input.final_morph:q} --ar-morph {input.ar_morph:q} "
        "--fractal-morph {input.fractal_morph:q} "
        "--fits {input.fits:q} --progress {input.progress:q} > {log:q} 2>&1"


rule report:
    input:
        summary=os.path.join(RUN_DIR, "summary.json"),
        config=os.path.join(RUN_DIR, "workflow_config.yaml"),
        run_configs=[os.path.join(rdir(p, k), "config.json") for p, k in all_runs()],
        progress=_progress_all(),
        figures=[os.path.join(RUN_DIR, "figures", f"{f}.png") for f in FIGURES],
        movies=[movie_files(v)["manifest"] for v in MOVIE_VARIANTS],
        movie_files=[movie_files(v)[x] for v in MOVIE_VARIANTS for x in ("movie", "still")],
    output:
        os.path.join(RUN_DIR, "report.html"),
    params:
        run=RUN,
        movies=lambda w, input: ("--movies " + " ".join(f"'{m}'" for m in input.movies)) if input.movies else "",
        no_movies=(
            ""
            if MOVIE_VARIANTS
            else "--no-movies-reason '"
            + ("movies.enabled is false" if not MOV["enabled"] else "no variant uses the Stokesian DEM")
            + "'"
        ),
        smk=_snakemake_module.__version__,
    log:
        logfile("report.log"),
    message:
        "Self-contained HTML report of run {RUN} -> {output}"
    threads: 1
    resources:
        mem_mb=RES["analysis_mem_mb"],
        runtime=RES["analysis_runtime_min"],
    conda:
        "../envs/shearagg.yaml"
    shell:
        "\"$SHEARAGG_PYTHON\" \"$SHEARAGG_SCRIPTS/report.py\" --out {output:q} --run {params.run} --summary {input.summary:q} "
        "--workflow-config {input.config:q} --run-configs {input.run_configs:q} "
        "--progress {input.progress:q} --figures {input.figures:q} {params.movies} {params.no_movies} "
        "--snakemake-version {params.smk} > {log:q} 2>&1"
