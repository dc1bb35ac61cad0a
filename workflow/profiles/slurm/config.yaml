# Snakemake 7.21 profile for a SLURM cluster (native executor, `--slurm`).
#   snakemake --snakefile workflow/Snakefile --profile workflow/profiles/slurm \
#     --configfile config/reference.yaml --config bin_dir=$PWD/build/tools \
#     --default-resources slurm_account=MYACCOUNT slurm_partition=MYPARTITION
# Each rule declares threads, mem_mb and runtime (minutes); the executor turns them into
# sbatch --cpus-per-task, --mem and -t. Segments ask for 5 + events * segment_minutes_per_event
# minutes (workflow config key resources.segment_minutes_per_event). run_config, workflow_config
# and all run on the submitting node (localrules). docs/workflow.md, "Cluster".
slurm: true
jobs: 64                 # jobs queued at once; 2 populations x 3 realizations use at most 6 chains
latency-wait: 120        # shared file systems can be slow to show new files
rerun-incomplete: true   # a job killed by the scheduler is redone, its partial outputs discarded
keep-going: true         # one failed realization does not stop the others
restart-times: 3         # a segment killed at its time limit is submitted again and continues from its
                         # work/ folder and the checkpoint of its encounter (docs/workflow.md, "Cluster")
printshellcmds: false
max-jobs-per-second: 5
max-status-checks-per-second: 1
default-resources:
  - mem_mb=2000
  - runtime=60
