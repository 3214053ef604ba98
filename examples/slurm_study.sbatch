#!/bin/bash
# A study as a Slurm array job: one array task per point, then collect.
#   ft4dem design examples/paper_full.toml --out out/full   # 35 points: tasks 1-35
#   sbatch --array=1-35 examples/slurm_study.sbatch examples/paper_full.toml out/full
#   # when all tasks are done (or: sbatch --dependency=afterany:JOBID ...):
#   ft4dem collect out/full
# Re-submitting the same array is safe: a task whose point is done returns at once, failed
# or cut-off points run again. The study folder must be on a file system all nodes share.
#SBATCH --job-name=ft4dem-study
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=8
#SBATCH --time=04:00:00
#SBATCH --output=%x-%A_%a.out
set -euo pipefail
STUDY=${1:?usage: sbatch --array=1-N slurm_study.sbatch STUDY.toml OUT_DIR}
OUT=${2:?usage: sbatch --array=1-N slurm_study.sbatch STUDY.toml OUT_DIR}
ft4dem study "$STUDY" --out "$OUT" --point "${SLURM_ARRAY_TASK_ID}" \
  --threads "${SLURM_CPUS_PER_TASK:-1}"

# The alternative, one MPI job whose rank 0 hands points to ranks as they free up
# (one point per rank at a time, each with the rank's share of the node's cores):
#   #SBATCH --ntasks=8 --cpus-per-task=4
#   srun ft4dem study "$STUDY" --out "$OUT" --threads "$SLURM_CPUS_PER_TASK"
#   (or: mpirun ft4dem study ...); results.csv is written as points finish.
