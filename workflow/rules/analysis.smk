# Analysis of the populations: history tables, per-aggregate morphology, E28 fit.


rule history:
    input:
        lambda w: snapshot(w.population, w.k, PLAN[w.population]["events"]),
    output:
        os.path.join(RUN_DIR, "{population}", "r{k}", "history.csv"),
    params:
    log:
        logfile("history/{population}_r{k}.log"),
    message:
        "History table (one row per event) of population {wildcards.population}, realization {wildcards.k}"
    threads: 1
    resources:
        mem_mb=RES["analysis_mem_mb"],
        runtime=10,
    conda:
        "../envs/shearagg.yaml"
    shell:
        "population-update --export-history --snapshot {input:q} -o {output:q} > {log:q} 2>&1"


rule morphology:
    input:
        os.path.join(RUN_DIR, "{population}", "r{k}", "snapshots", "e{n}.h5"),
    output:
        csv=os.path.join(RUN_DIR, "{population}", "r{k}", "morphology", "e{n}.csv"),
        stats=os.path.join(RUN_DIR, "{population}", "r{k}", "morphology", "e{n}.stats.json"),
    wildcard_constraints:
        n="[0-9]{7}",
    params:
        ar_min=AN["ar_min_size"],
        ar_bin=AN["ar_bin_width"],
    log:
        logfile("morphology/{population}_r{k}_e{n}.log"),
    message:
        "Morphology of every aggregate (E1, E21-E26) of population {wildcards.population}, "
        "realization {wildcards.k}, after {wildcards.n} events"
    threads: 1
    resources:
        mem_mb=RES["analysis_mem_mb"],
        runtime=RES["analysis_runtime_min"],
    conda:
        "../envs/shearagg.yaml"
    shell:
        "analyze-morphology {input:q} --csv {output.csv:q} --stats {output.stats:q} "
        "--ar-min-size {params.ar_min} --ar-bin-width {params.ar_bin} > {log:q} 2>&1"


rule fractal_fit:
    input:
        lambda w: [morph_csv(w.population, k, n) for k in REALS for n in PLAN[w.population]["fractal"]],
    output:
        os.path.join(RUN_DIR, "{population}", "fractal_fit.json"),
    params:
        min_size=AN["fractal_min_size"],
        every=lambda w: PLAN[w.population]["fractal_every"],
        boot=AN["fractal_bootstrap"],
    log:
        logfile("fractal_fit/{population}.log"),
    message:
        "Fitting the mass-size law P = k_f (Rg/a)^d_f (E28) of population {wildcards.population}"
    threads: 1
    resources:
        mem_mb=RES["analysis_mem_mb"],
        runtime=RES["analysis_runtime_min"],
    conda:
        "../envs/shearagg.yaml"
    shell:
        "\"$SHEARAGG_PYTHON\" \"$SHEARAGG_SCRIPTS/fit_fractal.py\" --tool fit-fractal --out {output:q} "
        "--min-size {params.min_size} --every {params.every} --bootstrap {params.boot} "
        "{input:q} > {log:q} 2>&1"
