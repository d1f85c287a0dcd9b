#!/bin/bash
# One Slurm array task per log: task N filters line N of PLAN, a file of
# "LOG<TAB>OUTPUT_FOLDER" lines as `tsp-filter LOG... -o OUT --plan` prints
# them, so every log gets the folder a local batch would give it and the
# same bytes (a run depends on its log and settings only).
#
#   build/apps/tsp-filter/tsp-filter data/ -o out/cluster --plan > plan.tsv
#   sbatch --array=1-$(wc -l < plan.tsv) scripts/slurm/tsp-filter.sbatch plan.tsv [FLAGS...]
#
# FLAGS go to every run (--config tuned.toml, --sigma 0.3, ...). TSP_FILTER
# names the binary (default: tsp-filter on PATH, as `cmake --install` puts
# it). The paths in PLAN must be the same on every node (a shared file
# system), or absolute paths that are.
#SBATCH --job-name=tsp-filter
#SBATCH --cpus-per-task=1
#SBATCH --output=slurm-%A_%a.out
set -euo pipefail
plan=${1:?usage: sbatch --array=1-N tsp-filter.sbatch PLAN [FLAGS...]}
shift
task=${SLURM_ARRAY_TASK_ID:?not an array task: submit with --array=1-N}
line=$(sed -n "${task}p" "$plan")
[ -n "$line" ] || { echo "tsp-filter.sbatch: $plan has no line $task" >&2; exit 1; }
log=${line%%$'\t'*}
out=${line#*$'\t'}
exec "${TSP_FILTER:-tsp-filter}" "$log" -o "$out" -q "$@"
