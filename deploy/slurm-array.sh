#!/bin/bash
# A 262144 x 262144 marble texture rendered into one Zarr v3 store by a Slurm array job of
# 64 tasks: task I renders the chunks k of the 4096 x 4096 chunk grid with k mod 64 = I.
# The store must be on a file system every node mounts (Lustre, GPFS, NFS).
#
#   sbatch deploy/slurm-array.sh
#   # when all tasks are done:
#   proctex zarr-verify /shared/marble.zarr      # lists any chunk still missing
#
# A failed task is re-run alone: sbatch --array=17 deploy/slurm-array.sh
#SBATCH --job-name=proctex-marble
#SBATCH --array=0-63
#SBATCH --cpus-per-task=8
#SBATCH --mem=2G
#SBATCH --time=02:00:00
#SBATCH --output=proctex-%A_%a.log
set -euo pipefail
STORE=${STORE:-/shared/marble.zarr}
proctex render marble -o "$STORE" \
    --size 262144x262144 --chunk 4096 \
    --shard "${SLURM_ARRAY_TASK_ID}/${SLURM_ARRAY_TASK_COUNT:-64}" \
    --threads "${SLURM_CPUS_PER_TASK:-8}" --quiet
