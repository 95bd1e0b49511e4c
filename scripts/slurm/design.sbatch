#!/usr/bin/env bash
# One automode design on a Slurm allocation, its runs spread over the allocation's MPI tasks
# (docs/mpi.md, "Slurm"). Nodes, tasks and time are sbatch's own options:
#   sbatch --nodes 2 --ntasks-per-node 32 --time 04:00:00 scripts/slurm/design.sbatch \
#       race DIR --scenario irace_scenarios/vanilla-aggregation/scenario.txt --seed 1
#   sbatch --ntasks 64 --time 12:00:00 scripts/slurm/design.sbatch \
#       evostick DIR --mission irace_scenarios/missions/aggregation.toml --budget 50000 --seed 1
# DIR holds the run. race: DIR/journal.jsonl, DIR/summary.json and the race's stdout in
# DIR/race.txt; evostick: DIR/genome.txt (and its checkpoint while it runs), DIR/log.jsonl.
# Five minutes before the time limit Slurm signals this script (--signal=B:USR1@300): it stops
# automode with SIGTERM (the journal or the checkpoint stays whole) and requeues the job
# (scontrol requeue), which starts again with --resume, until the design finishes.
# Environment: AUTOMODE_BIN (default: automode on PATH), AUTOMODE_LAUNCHER (default srun;
# e.g. "mpirun"), AUTOMODE_EVALUATOR (race only: mpi, the default, or mpi-process).
#SBATCH --job-name=automode-design
#SBATCH --ntasks=4
#SBATCH --time=01:00:00
#SBATCH --requeue
#SBATCH --open-mode=append
#SBATCH --signal=B:USR1@300
set -uo pipefail

die() { echo "design.sbatch: $*" >&2; exit 1; }
[[ $# -ge 2 ]] || die "usage: sbatch [sbatch options] design.sbatch race|evostick DIR [automode options]"
kind=$1 dir=$2
shift 2
mkdir -p "$dir" || die "cannot create $dir"
bin=${AUTOMODE_BIN:-automode}
command -v "$bin" > /dev/null || die "automode not found: put it on PATH or set AUTOMODE_BIN"
# srun ends the whole step when one task fails, so a lost rank cannot leave the others waiting.
read -r -a launcher <<< "${AUTOMODE_LAUNCHER:-srun --kill-on-bad-exit=1}"
case "$kind" in
  race)
    if [[ -f "$dir/journal.jsonl" ]]; then journal=(--resume "$dir/journal.jsonl"); else journal=(--journal "$dir/journal.jsonl"); fi
    run=("$bin" race --evaluator "${AUTOMODE_EVALUATOR:-mpi}" "${journal[@]}" --summary "$dir/summary.json" "$@")
    out=$dir/race.txt
    ;;
  evostick)
    resume=()
    [[ -f "$dir/genome.txt.checkpoint.json" ]] && resume=(--resume)
    run=("$bin" evostick design --evaluator mpi --out "$dir/genome.txt" --log "$dir/log.jsonl" "${resume[@]}" "$@")
    out=/dev/null
    ;;
  *) die "the first argument is race or evostick, not '$kind'" ;;
esac

# The signal may come before automode starts (a limit under five minutes) or after it ended.
limit=0 pid=""
trap '[[ -n "$pid" ]] && kill -TERM "$pid" 2> /dev/null && limit=1' USR1
echo "design.sbatch: job ${SLURM_JOB_ID:-?}: ${launcher[*]} ${run[*]}" >&2
# The race's stdout is rewritten by each job: a resumed race prints the whole race again.
"${launcher[@]}" "${run[@]}" > "$out" &
pid=$!
# A trapped signal ends `wait` early: wait until the launcher itself has ended, then take its
# own exit status (bash keeps it).
wait "$pid"
while kill -0 "$pid" 2> /dev/null; do wait "$pid"; done
wait "$pid"
status=$?
if [[ $limit -eq 1 && $status -ne 0 ]]; then
  echo "design.sbatch: the time limit is near: automode stopped (status $status); requeueing job ${SLURM_JOB_ID:-?} to resume" >&2
  scontrol requeue "${SLURM_JOB_ID:?}" || die "scontrol requeue failed: resubmit this job to resume"
  exit 0
fi
exit "$status"
