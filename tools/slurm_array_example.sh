#!/usr/bin/env bash
# Example Slurm array job for a bubblesim parameter sweep (docs/batch.md). Each array task runs
# one variant of the sweep into out/sweep/variant_<SLURM_ARRAY_TASK_ID>/ with as many threads as
# the task has CPUs (SLURM_CPUS_PER_TASK). Submit with an --array range of 0 to count-1:
#
#   bubblesim sweep configs/examples/foam_2d.json "${VARY[@]}"    # lists the 6 variants
#   sbatch --array=0-5 tools/slurm_array_example.sh
#
# Exit codes (docs/batch.md): 0 done; 75 stopped by SIGTERM/SIGUSR1 after a complete frame
# (requeue it); 64/65/66 bad options, scene or input (do not retry); 70, 73, 74 internal, output
# folder or file errors.
#
#SBATCH --job-name=bubblesim-sweep
#SBATCH --cpus-per-task=8
#SBATCH --mem=8G
#SBATCH --time=02:00:00
#SBATCH --signal=B:USR1@120
#SBATCH --output=out/sweep/slurm-%A_%a.log
set -euo pipefail

SCENE=${SCENE:-configs/examples/foam_2d.json}
OUT=${OUT:-out/sweep}
VARY=(
  --vary /surface_tension=0.02,0.05,0.07
  --vary "/domain/resolution=[64,64],[128,128]"
)

# The memory cap matches --mem: a variant that would not fit is refused before it allocates.
# exec: Slurm's signals reach bubblesim itself, which finishes the frame and exits 75.
exec bubblesim run "$SCENE" "${VARY[@]}" --out "$OUT" --max-memory "${SLURM_MEM_PER_NODE:-8192}M"
