#!/usr/bin/env bash
# A Monte Carlo study of `vds simulate` as a Slurm array job: array task K runs the seeds
#   S0 + K N  ..  S0 + (K+1) N - 1
# and writes their rows to part-K.csv. A run depends only on its seed, so the parts, merged in
# task order by merge.sh, are byte-identical to one `vds simulate --runs TASKS*N --seed S0`.
#
#   VDS_RUNS_PER_TASK=100 VDS_SEED0=1 sbatch --array=0-9 vds_array.sbatch --distance 1000 --norm power
#
# Arguments: options passed to `vds simulate` unchanged (never through a shell); --runs, --seed
# and --csv are set here and are refused. Environment (read at submission: sbatch exports it):
#   VDS_RUNS_PER_TASK  N, runs per task, 2 to 100000 (default 100)
#   VDS_SEED0          S0, the first seed of task 0 (default 1)
#   VDS_OUT_DIR        folder of the part files, created if needed (default: the job's working
#                      folder, i.e. where sbatch was called)
#   VDS_BIN            the vds program (default: vds on PATH)
# Threads: OMP_NUM_THREADS if set, else the task's --cpus-per-task (results do not depend on it).
# See README.md in this folder.
#SBATCH --job-name=vds-mc
#SBATCH --cpus-per-task=1
#SBATCH --output=vds-mc-%A_%a.log
set -euo pipefail

fail() { echo "vds_array: $*" >&2; exit 1; }

# Every number is checked against a plain decimal pattern before any arithmetic: bash would
# otherwise evaluate an expression (and commands in array subscripts) given in a variable.
decimal() { [[ $2 =~ ^(0|[1-9][0-9]{0,9})$ ]] || fail "$1 must be a decimal integer, got '$2'"; }

task=${SLURM_ARRAY_TASK_ID:-}
[ -n "$task" ] || fail "SLURM_ARRAY_TASK_ID is not set: submit with sbatch --array=0-(TASKS-1)"
decimal SLURM_ARRAY_TASK_ID "$task"
runs=${VDS_RUNS_PER_TASK:-100}
decimal VDS_RUNS_PER_TASK "$runs"
(( runs >= 2 && runs <= 100000 )) ||
  fail "VDS_RUNS_PER_TASK must be 2 to 100000 (one run writes a series, not a row), got $runs"
seed0=${VDS_SEED0:-1}
decimal VDS_SEED0 "$seed0"
seed=$(( seed0 + task * runs ))
last=$(( seed + runs - 1 ))
(( last <= 4294967295 )) || fail "task $task would need seeds up to $last (the largest is 4294967295)"

for arg in "$@"; do
  case $arg in
    --runs|--runs=*|--seed|--seed=*|--csv|--csv=*)
      fail "option '$arg' is set by this script (VDS_RUNS_PER_TASK, VDS_SEED0, VDS_OUT_DIR)" ;;
  esac
done

out_dir=${VDS_OUT_DIR:-.}
vds=${VDS_BIN:-vds}
mkdir -p -- "$out_dir"
part="$out_dir/part-$task.csv"
partial="$part.partial"
export OMP_NUM_THREADS="${OMP_NUM_THREADS:-${SLURM_CPUS_PER_TASK:-1}}"

echo "vds_array: task $task: seeds $seed..$last -> $part"
rm -f -- "$part"
# The part appears under its final name only when vds succeeded, so a failed or killed task
# leaves no part that merge.sh could take for a complete one.
"$vds" simulate "$@" --runs "$runs" --seed "$seed" --csv "$partial"
mv -f -- "$partial" "$part"
