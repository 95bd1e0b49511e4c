#!/usr/bin/env bash
# The paper's protocol as a Slurm job array: each array task runs one shard of
# scripts/reproduce-paper (--shard K/N, K from 1), every task writing into the same DIR, so
# every design of the plan is run by exactly one task (docs/mpi.md, "Slurm"):
#   sbatch --array=0-15 --cpus-per-task 2 --time 24:00:00 scripts/slurm/paper.sbatch \
#       out/paper-50000 --budgets 50000 --assess-runs 10
# and, once every task has finished, the analysis of the whole folder:
#   sbatch --dependency=afterok:ARRAY_JOB_ID scripts/slurm/analyze.sbatch out/paper-50000
# A task stopped by its time limit leaves its finished designs in DIR; submitting the array
# again continues (reproduce-paper skips what is done and resumes an unfinished design from its
# race's journal or its evolution's checkpoint). The array's IDs may start anywhere and
# have a step (--array=1-4, --array=0-30:2): K = (ID - min) / step + 1, N = the task count.
# Environment: AUTOMODE_HOME, the folder holding scripts/reproduce-paper (default: the
# submission folder, else PREFIX/share/automode of automode on PATH); AUTOMODE_BIN (passed as
# --bin when set, else automode on PATH when there is one).
#SBATCH --job-name=automode-paper
#SBATCH --array=0-15
#SBATCH --cpus-per-task=1
#SBATCH --time=24:00:00
set -euo pipefail

die() { echo "paper.sbatch: $*" >&2; exit 1; }
[[ $# -ge 1 ]] || die "usage: sbatch --array=... paper.sbatch DIR [reproduce-paper options]"
dir=$1
shift
[[ -n "${SLURM_ARRAY_TASK_ID:-}" ]] || die "not an array task: submit it with sbatch --array=..."
count=${SLURM_ARRAY_TASK_COUNT:?}
min=${SLURM_ARRAY_TASK_MIN:-0}
step=${SLURM_ARRAY_TASK_STEP:-1}
k=$(( (SLURM_ARRAY_TASK_ID - min) / step + 1 ))
(( k >= 1 && k <= count )) || die "array task $SLURM_ARRAY_TASK_ID is not in $min, $min + $step, ... ($count tasks)"

home=${AUTOMODE_HOME:-}
if [[ -z "$home" ]]; then
  if [[ -x "${SLURM_SUBMIT_DIR:-$PWD}/scripts/reproduce-paper" ]]; then
    home=${SLURM_SUBMIT_DIR:-$PWD}
  elif command -v automode > /dev/null; then
    home=$(cd "$(dirname "$(command -v automode)")/../share/automode" 2> /dev/null && pwd || true)
  fi
fi
[[ -x "$home/scripts/reproduce-paper" ]] || die "scripts/reproduce-paper not found: set AUTOMODE_HOME"
bin=()
if [[ -n "${AUTOMODE_BIN:-}" ]]; then bin=(--bin "$AUTOMODE_BIN")
elif command -v automode > /dev/null; then bin=(--bin "$(command -v automode)"); fi
[[ "$dir" == /* ]] || dir=${SLURM_SUBMIT_DIR:-$PWD}/$dir
echo "paper.sbatch: array task $SLURM_ARRAY_TASK_ID: shard $k/$count of $dir" >&2
exec "$home/scripts/reproduce-paper" --shard "$k/$count" --out "$dir" \
  --jobs "${SLURM_CPUS_PER_TASK:-1}" "${bin[@]}" "$@"
