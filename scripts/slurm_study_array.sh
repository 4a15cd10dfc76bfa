#!/usr/bin/env bash
# A study as a Slurm job array: task K of N evaluates the samples i with i % N == K into its own
# shard table; a dependent job merges them. Each task is resumable: requeue or rerun it with the
# same command and it skips the rows its shard table already holds.
#
#   sbatch --array=0-15 scripts/slurm_study_array.sh studies/segment_ratios.json results/study/seg
#   # after all tasks finished (or as a dependent job: sbatch --dependency=afterok:<jobid> ...):
#   SOFTDRONE_STUDY_MERGE=1 bash scripts/slurm_study_array.sh studies/segment_ratios.json results/study/seg
#
#SBATCH --job-name=softdrone-study
#SBATCH --cpus-per-task=4
#SBATCH --time=02:00:00
#SBATCH --output=slurm-study-%A_%a.out
set -euo pipefail
study=${1:?usage: slurm_study_array.sh STUDY.json OUT_PREFIX}
prefix=${2:?usage: slurm_study_array.sh STUDY.json OUT_PREFIX}
cli=${SOFTDRONE_CLI:-build/bin/softdrone}
mkdir -p "$(dirname "$prefix")"
if [[ "${SOFTDRONE_STUDY_MERGE:-0}" == 1 ]]; then
  "$cli" study merge "$prefix".shard*.h5 --out "$prefix.h5"
  "$cli" study summary "$prefix.h5" --out "$prefix"_summary
  exit 0
fi
k=${SLURM_ARRAY_TASK_ID:?run under sbatch --array=0-(N-1)}
n=${SLURM_ARRAY_TASK_COUNT:?run under sbatch --array=0-(N-1)}
"$cli" study run "$study" --out "$prefix.shard$k.h5" --shard "$k/$n" --threads "${SLURM_CPUS_PER_TASK:-1}"
