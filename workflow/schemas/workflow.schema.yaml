$schema: "http://json-schema.org/draft-07/schema#"
title: shearagg workflow configuration
description: >
  Configuration of the Snakemake workflow (config/quick.yaml, config/reference.yaml).
  The `model` section is a run-configuration document (workflow/schemas/config.schema.json,
  the schema the C++ tools embed) without `population` and `seed`: the workflow fills those
  in per (population, realization) and writes results/<run>/<pop>/r<k>/config.json.
  Units are SI. docs/workflow.md explains every key.
type: object
additionalProperties: false
required: [run, model]
properties:
  run:
    type: string
    pattern: "^[A-Za-z0-9][A-Za-z0-9_.-]*$"
    description: Name of the run; every output goes under <results_dir>/<run>/.
  results_dir:
    type: string
    default: results
    description: Folder (relative to the working directory) that holds the runs.
  bin_dir:
    type: [string, "null"]
    default: null
    description: >
      Folder with the shearagg executables (mc-schedule, dem-encounter, population-update,
      analyze-morphology, fit-fractal). null = take them from PATH.
  python:
    type: string
    default: /usr/bin/python3
    description: Python interpreter with numpy, h5py, matplotlib, scipy, yaml (Debian's).
  populations:
    type: array
    items: {type: string, enum: [A, B]}
    minItems: 1
    uniqueItems: true
    default: [A, B]
    description: >
      Populations to simulate (A = central forces, B = with bond springs): shorthand for one
      variant per population, named after it, without model overrides. Not together with
      `variants`.
  variants:
    type: object
    minProperties: 1
    propertyNames:
      pattern: "^[A-Za-z][A-Za-z0-9_-]*$"
      not: {enum: [figures, logs]}
    additionalProperties:
      type: object
      additionalProperties: false
      required: [population]
      properties:
        population: {type: string, enum: [A, B]}
        events:
          type: integer
          minimum: 1
          maximum: 10000000
          description: >
            Encounter events of this variant's realizations (default: the run's `events`);
            for variants that reach the time range of the study after different numbers of
            events. Its segment boundaries, samples and fits follow from it.
        end_gammadot_t:
          type: [number, "null"]
          exclusiveMinimum: 0
          description: >
            This variant's `end_gammadot_t` (default: the run's; null here = no such end
            for this variant).
        end_min_events:
          type: integer
          minimum: 0
          description: This variant's `end_min_events` (default the run's).
        model:
          type: object
          description: >
            Overrides of the run configuration (`model`) for this variant, merged key by
            key over it (e.g. {system: {shear_rate: 5}}); validated as part of the merged
            document against workflow/schemas/config.schema.json.
    description: >
      Named variants of the study, each a population model plus model overrides (e.g. B
      at three shear rates); outputs go to <run>/<variant>/, every figure shows every
      variant, summary.json and the report are keyed by variant. Realization k of a
      variant of population p has the seed seed_base + 1000 p + k: variants of one
      population share their seeds (the same random streams). Default: `populations`.
  realizations:
    type: integer
    minimum: 1
    maximum: 100
    default: 3
    description: Independent realizations per population.
  seed_base:
    type: integer
    minimum: 0
    maximum: 9000000000000000
    default: 20240
    description: >
      Seeds are seed_base + 1000 * p + k, p = 0 for population A and 1 for B, k = 0, 1, ...
      the realization index (deterministic; see docs/workflow.md).
  events:
    type: integer
    minimum: 1
    maximum: 10000000
    description: Encounter events simulated per realization (a variant may set its own).
  end_gammadot_t:
    type: [number, "null"]
    exclusiveMinimum: 0
    default: null
    description: >
      Ends each chain once its gammadot t has reached this value: at the first segment
      boundary at or after `end_min_events` where it has (checked on the snapshot the
      segment starts from), `events` being the most it runs. The segments after that end
      copy the chain's last snapshot and record where and why it ended (docs/workflow.md
      "Chain ends"). null = every chain runs its `events`.
  end_min_events:
    type: integer
    minimum: 0
    default: 0
    description: >
      With `end_gammadot_t`: no chain ends before this many events (e.g. the event of the
      aspect-ratio sample, analysis.ar_event).
  segment_events:
    type: integer
    minimum: 1
    default: 50
    description: >
      Events per segment job (one job runs this many mc-schedule -> dem-encounter ->
      population-update cycles and leaves a snapshot). Segment boundaries are the multiples
      of segment_events plus every sampling event and the last event.
  keep_encounters:
    type: boolean
    default: false
    description: >
      Keep the per-event files (event JSON, encounter HDF5, intermediate snapshots, DEM log)
      of every segment under <pop>/r<k>/encounters/ (for debugging). false = delete them once
      the segment's snapshot is written.
  stop_at_event:
    type: [integer, "null"]
    minimum: 1
    default: null
    description: >
      Ends every variant at this event at the latest (its own length if shorter): the
      outputs of a long run at an earlier common event, an interim analysis from the
      same chains (e.g. --config stop_at_event=600). null = each variant's full length.
  max_segments:
    type: integer
    minimum: 1
    maximum: 400
    default: 200
    description: >
      Upper limit on segments per realization: a chain of dependent jobs longer than about
      480 overflows Snakemake 7.21's recursion, so the workflow refuses configs beyond this.
  analysis:
    type: object
    additionalProperties: false
    default: {}
    properties:
      sample_every:
        type: integer
        minimum: 1
        default: 100
        description: Per-aggregate morphology tables are made every this many events (and at the end).
      ar_event:
        type: [integer, "null"]
        minimum: 1
        default: 600
        description: Event count at which the AR distribution is sampled (figure 7); null or beyond `events` = the last event.
      ar_min_size:
        type: integer
        minimum: 1
        default: 5
        description: AR distribution over aggregates with P >= this.
      ar_bin_width:
        type: number
        exclusiveMinimum: 0
        default: 0.25
        description: Bin width of the AR histogram (figure 7, summary mode).
      ar_threshold:
        type: number
        minimum: 1
        default: 2.5
        description: The summary reports the fraction of aggregates with AR above this.
      fractal_min_size:
        type: integer
        minimum: 2
        default: 8
        description: E28 is fitted on aggregates with P >= this.
      fractal_every:
        type: integer
        minimum: 1
        default: 100
        description: E28 is fitted on the snapshots every this many events (must be a multiple of sample_every).
      fractal_bootstrap:
        type: integer
        minimum: 10
        default: 2000
        description: Bootstrap replicates of the E28 confidence intervals.
      plot_every:
        type: integer
        minimum: 1
        default: 10
        description: Figures 1-3 show a point every this many events.
      render_sizes:
        type: integer
        minimum: 1
        maximum: 6
        default: 3
        description: Number of size classes pictured in figure 4 (one aggregate per population each).
      min_samples:
        type: integer
        minimum: 1
        default: 30
        description: >
          summary.json and the report flag a shape statistic (d_f and k_f of E28, the size-bin
          means of <n_c> and <theta>, the AR mode and fraction) computed from fewer distinct
          aggregates than this (docs/workflow.md, "Sample sizes").
      min_realizations:
        type: integer
        minimum: 1
        default: 3
        description: >
          summary.json and the report flag the final numbers over realizations (<P>, d32,
          monomer + dimer fraction, gammadot t: mean and sd) from fewer realizations than this.
  movies:
    type: object
    additionalProperties: false
    default: {}
    description: >
      Movies of one chosen encounter per variant (docs/workflow.md "Movies"): re-run with
      dem-encounter --trajectory from a stored snapshot and rendered by tools/render-movie.py;
      only for variants whose resolver is the Stokesian DEM (the others have no trajectory).
    properties:
      enabled:
        type: boolean
        default: true
        description: Make the movies (results/<run>/movies/) and show them in the report.
      max_particles:
        type: integer
        minimum: 2
        default: 40
        description: >
          Only encounters with P_i + P_j <= this are chosen: the re-run costs one encounter of
          that size (docs/performance.md: 2-3 s for 10 particles, ~100 s for 50).
      stride:
        type: integer
        minimum: 1
        default: 50
        description: DEM steps between trajectory frames (dem-encounter --stride).
      max_frames:
        type: integer
        minimum: 2
        default: 150
        description: At most this many frames in the movie, evenly spread (render-movie --max-frames).
      fps:
        type: number
        exclusiveMinimum: 0
        default: 15
        description: Frames per second of the movie.
      format:
        type: string
        enum: [mp4, gif]
        default: mp4
        description: mp4 (H.264 through ffmpeg; an animated GIF when ffmpeg is not on PATH) or gif.
  resources:
    type: object
    additionalProperties: false
    default: {}
    description: Declared resources (cluster scheduling; the local run only uses threads).
    properties:
      segment_minutes_per_event:
        type: number
        exclusiveMinimum: 0
        default: 1.0
        description: Runtime requested per event of a segment (minutes); a segment asks for events * this + 5.
      segment_mem_mb:
        type: integer
        minimum: 100
        default: 2000
      analysis_mem_mb:
        type: integer
        minimum: 100
        default: 2000
      analysis_runtime_min:
        type: integer
        minimum: 1
        default: 30
  model:
    description: >
      A run configuration without population and seed, validated against
      workflow/schemas/config.schema.json (the tools' own schema; its defaults are filled in).
      The Snakefile rejects `population` and `seed` here before validating (they are set per run).
    $ref: "config.schema.json"
