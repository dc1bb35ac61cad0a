# Movies of one chosen encounter per variant (docs/workflow.md "Movies"; issue: pictures of
# the motion): drawn again from a stored snapshot, re-run with dem-encounter --trajectory
# (deterministic), rendered by tools/render-movie.py.


rule movie:
    input:
        snapshots=lambda w: [snapshot(w.variant, k, b) for k in REALS for b in PLAN[w.variant]["bounds"][:-1]],
        finals=lambda w: [snapshot(w.variant, k, PLAN[w.variant]["events"]) for k in REALS],
        configs=lambda w: [os.path.join(rdir(w.variant, k), "config.json") for k in REALS],
    output:
        trajectory=os.path.join(RUN_DIR, "movies", "{variant}.xdmf"),
        trajectory_h5=os.path.join(RUN_DIR, "movies", "{variant}.h5"),
        movie=os.path.join(RUN_DIR, "movies", f"{{variant}}.{MOVIE_EXT}"),
        still=os.path.join(RUN_DIR, "movies", "{variant}.png"),
        manifest=os.path.join(RUN_DIR, "movies", "{variant}.json"),
    wildcard_constraints:
        variant="|".join(MOVIE_VARIANTS) if MOVIE_VARIANTS else "(?!)",
    params:
        opts=(
            f"--max-particles {MOV['max_particles']} --stride {MOV['stride']} "
            f"--max-frames {MOV['max_frames']} --fps {MOV['fps']}"
        ),
    log:
        logfile("movie/{variant}.log"),
    message:
        "Movie of the chosen encounter of variant {wildcards.variant} -> {output.movie}"
    threads: 1
    resources:
        mem_mb=RES["analysis_mem_mb"],
        runtime=RES["analysis_runtime_min"],
    conda:
        "../envs/shearagg.yaml"
    shell:
        "\"$SHEARAGG_PYTHON\" \"$SHEARAGG_SCRIPTS/movie.py\" --variant {wildcards.variant} "
        "--snapshots {input.snapshots:q} --finals {input.finals:q} --configs {input.configs:q} {params.opts} "
        "--trajectory {output.trajectory:q} --movie {output.movie:q} --still {output.still:q} "
        "--manifest {output.manifest:q} --python \"$SHEARAGG_PYTHON\" > {log:q} 2>&1"
