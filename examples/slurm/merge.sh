#!/usr/bin/env bash
# Merges the parts written by vds_array.sbatch: part-0.csv .. part-(TASKS-1).csv in task order,
# one header, into OUTPUT. Fails (exit 1, naming the file) if a part is missing, empty, has
# another header, does not hold exactly VDS_RUNS_PER_TASK rows, is cut short (no final
# newline), if a part beyond the last task exists, or if the seed column is not S0, S0+1, ...
#
#   VDS_RUNS_PER_TASK=100 VDS_SEED0=1 bash merge.sh PARTS_DIR TASKS OUTPUT
#
# or as a Slurm job that runs after every array task succeeded:
#   sbatch --dependency=afterok:JOBID merge.sh PARTS_DIR TASKS OUTPUT
# VDS_RUNS_PER_TASK and VDS_SEED0 have the same meaning and defaults (100, 1) as for
# vds_array.sbatch. See README.md in this folder.
#SBATCH --job-name=vds-mc-merge
#SBATCH --cpus-per-task=1
#SBATCH --output=vds-mc-merge-%j.log
set -euo pipefail

fail() { echo "merge: $*" >&2; exit 1; }
decimal() { [[ $2 =~ ^(0|[1-9][0-9]{0,9})$ ]] || fail "$1 must be a decimal integer, got '$2'"; }

[ $# -eq 3 ] || fail "usage: merge.sh PARTS_DIR TASKS OUTPUT (got $# arguments)"
dir=$1 tasks=$2 output=$3
decimal TASKS "$tasks"
(( tasks >= 1 )) || fail "TASKS must be at least 1, got $tasks"
runs=${VDS_RUNS_PER_TASK:-100}
decimal VDS_RUNS_PER_TASK "$runs"
seed0=${VDS_SEED0:-1}
decimal VDS_SEED0 "$seed0"
[ -d "$dir" ] || fail "PARTS_DIR '$dir' is not a folder"

header=
for (( k = 0; k < tasks; k++ )); do
  part="$dir/part-$k.csv"
  [ -f "$part" ] || fail "missing '$part': array task $k did not finish (see its log)"
  [ -s "$part" ] || fail "'$part' is empty"
  [ "$(tail -c 1 -- "$part" | od -An -tx1 | tr -d ' ')" = 0a ] ||
    fail "'$part' does not end with a newline (cut short?)"
  h=$(head -n 1 -- "$part")
  if (( k == 0 )); then
    header=$h
  elif [ "$h" != "$header" ]; then
    fail "'$part' has the header '$h', part-0.csv has '$header'"
  fi
  rows=$(( $(wc -l < "$part") - 1 ))
  (( rows == runs )) || fail "'$part' has $rows rows, expected VDS_RUNS_PER_TASK = $runs"
done
[ ! -e "$dir/part-$tasks.csv" ] ||
  fail "'$dir/part-$tasks.csv' exists beyond the $tasks expected tasks: is TASKS right?"

partial="$output.partial"
{
  printf '%s\n' "$header"
  for (( k = 0; k < tasks; k++ )); do tail -n +2 -- "$dir/part-$k.csv"; done
} > "$partial"

# The seed column (if the CSV has one) must count up from S0 without a gap or a repeat.
if ! awk -F, -v seed0="$seed0" '
  NR == 1 { for (i = 1; i <= NF; i++) if ($i == "seed") c = i; if (!c) exit 0; next }
  $c != seed0 + NR - 2 { printf "merge: row %d has seed %s, expected %.0f\n", NR - 1, $c, seed0 + NR - 2 > "/dev/stderr"; exit 1 }
' < "$partial"; then
  rm -f -- "$partial"
  fail "the seeds are not VDS_SEED0 = $seed0, $seed0 + 1, ... in task order"
fi
mv -f -- "$partial" "$output"
echo "merge: $tasks parts x $runs rows -> $output ($(( tasks * runs )) rows)"
