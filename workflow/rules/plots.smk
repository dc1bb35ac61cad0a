# The eight figures of docs/model.md section 7, PNG and PDF, under results/<run>/figures/.

rule figure:
    input:
        unpack(figure_inputs),
    output:
        png=os.path.join(RUN_DIR, "figures", "{fig}.png"),
        pdf=os.path.join(RUN_DIR, "figures", "{fig}.pdf"),
    wildcard_constraints:
        fig="fig[1-8]_[a-z_]+",
    params:
        files=lambda w, input: " ".join(
            _flag(w, input, n) for n in ("histories", "morph", "snapshots", "fits")
        ),
        opts=" ".join(
            [
                f"--run {RUN} --nreal {NREAL} --plot-every {AN['plot_every']}",
                f"--final-event {_per_variant_arg('events')} --ar-event {_per_variant_arg('ar')} --ar-min-size {AN['ar_min_size']}",
                f"--ar-bin-width {AN['ar_bin_width']} --fractal-min-size {AN['fractal_min_size']}",
                "--fractal-events " + " ".join(str(n) for n in sorted({n for v in POPS for n in PLAN[v]["fractal"]})),
                f"--render-sizes {AN['render_sizes']}",
            ]
        ),
    log:
        logfile("figures/{fig}.log"),
    message:
        "Plotting {wildcards.fig} (PNG and PDF)"
    threads: 1
    resources:
        mem_mb=RES["analysis_mem_mb"],
        runtime=RES["analysis_runtime_min"],
    conda:
        "../envs/shearagg.yaml"
    shell:
        "\"$SHEARAGG_PYTHON\" \"$SHEARAGG_SCRIPTS/figures.py\" {wildcards.fig} --png {output.png:q} --pdf {output.pdf:q} "
        "{params.files} {params.opts} > {log:q} 2>&1"
