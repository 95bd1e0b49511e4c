#!/usr/bin/env bash
# The analysis of a folder the paper.sbatch array filled (docs/mpi.md, "Slurm"), once every
# task has finished:
#   sbatch --dependency=afterok:ARRAY_JOB_ID scripts/slurm/analyze.sbatch out/paper-50000
# which runs scripts/analyze-paper --csv DIR/results.csv --out DIR (DIR/REPORT.md); extra
# arguments go to analyze-paper (e.g. --csv OTHER/results.csv for the budget trend).
# AUTOMODE_HOME as for paper.sbatch.
#SBATCH --job-name=automode-analyze
#SBATCH --ntasks=1
#SBATCH --time=00:30:00
set -euo pipefail
[[ $# -ge 1 ]] || { echo "usage: sbatch analyze.sbatch DIR [analyze-paper options]" >&2; exit 1; }
dir=$1
shift
home=${AUTOMODE_HOME:-${SLURM_SUBMIT_DIR:-$PWD}}
if [[ ! -x "$home/scripts/analyze-paper" ]] && command -v automode > /dev/null; then
  home=$(cd "$(dirname "$(command -v automode)")/../share/automode" 2> /dev/null && pwd || true)
fi
exec "$home/scripts/analyze-paper" --csv "$dir/results.csv" "$@" --out "$dir"
