# Snakemake's own SLURM executor (Snakemake >= 7.19): every hand becomes one sbatch job.
#   handsplatter study STUDY --out OUT --profile workflow/profiles/slurm
# Set your partition and account below (or on the command line: -- --default-resources
# slurm_partition=... slurm_account=...). Resources per hand come from the measure rule
# (mem_mb, runtime in minutes); threads per hand from set-threads.
# Build handsplatter with the default portable target (not -DHS_NATIVE=ON): the login node that
# builds it may have instructions the compute nodes lack, and the jobs would die of SIGILL.
slurm: true
jobs: 50
# Under a cluster, cores is the most one job may ask for (and what a dry run shows).
cores: 64
latency-wait: 60
rerun-incomplete: true
keep-going: true
set-threads:
  - measure=4
default-resources:
  - slurm_partition=main
  - slurm_account=handsplatter
  - mem_mb=1000
  - runtime=10
