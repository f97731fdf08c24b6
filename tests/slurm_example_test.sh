#!/usr/bin/env bash
# examples/slurm without a cluster: runs vds_array.sbatch as Slurm would run each array task
# (SLURM_ARRAY_TASK_ID set), merges with merge.sh and compares with one process over all seeds;
# then checks that each broken input is refused with a message and exit code 1, that a failed
# task leaves no part and that no name is evaluated by a shell. (scripts/slurm_test.sh runs the
# same scripts on a real Slurm cluster.)
# Usage: slurm_example_test.sh VDS_BINARY SOURCE_DIR
set -euo pipefail
vds=$1 src=$2
array=$src/examples/slurm/vds_array.sbatch merge=$src/examples/slurm/merge.sh
tmp=$(mktemp -d)
trap 'rm -rf -- "$tmp"' EXIT
cd "$tmp"
odd='a dir, "quoted", $(touch PWNED) `touch PWNED` ;touch PWNED'
mkdir -p "$odd"
cp "$src/data/paper-4x4.json" "$odd/vehicle.json"
export VDS_BIN=$vds VDS_RUNS_PER_TASK=2 VDS_SEED0=7 VDS_OUT_DIR="$odd/parts"
failures=0

task() { SLURM_ARRAY_TASK_ID=$1 bash "$array" "${@:2}"; }
# expect_fail WHAT PATTERN COMMAND...: COMMAND must exit with 1 and print PATTERN on stderr
expect_fail() {
  local what=$1 pattern=$2 rc=0; shift 2
  "$@" >/dev/null 2>"$tmp/err" || rc=$?
  if [ "$rc" -ne 1 ] || ! grep -q -- "$pattern" "$tmp/err"; then
    echo "FAIL: $what: exit $rc, stderr: $(cat "$tmp/err")"
    failures=$((failures + 1))
  else
    echo "ok: $what: $(head -n 1 "$tmp/err")"
  fi
}

# three tasks, merged, equal one process over seeds 7..12
for k in 0 1 2; do task "$k" --distance 4 --vehicle "$odd/vehicle.json" > "$tmp/log-$k"; done
grep -q "task 1: seeds 9..10" "$tmp/log-1" || { echo "FAIL: task 1 log: $(cat "$tmp/log-1")"; exit 1; }
bash "$merge" "$odd/parts" 3 "$odd/merged.csv"
"$vds" simulate --distance 4 --vehicle "$odd/vehicle.json" --runs 6 --seed 7 --csv "$tmp/one.csv" >/dev/null
cmp "$odd/merged.csv" "$tmp/one.csv"
echo "ok: 3 tasks x 2 runs merged == one process over seeds 7..12"

# the batch script refuses what would break the split, and bad numbers, before running vds
expect_fail "--seed given" "set by this script" task 0 --seed 3
expect_fail "--runs=N given" "set by this script" task 0 --runs=4
expect_fail "--csv given" "set by this script" task 0 --csv x.csv
expect_fail "no task id" "SLURM_ARRAY_TASK_ID is not set" env -u SLURM_ARRAY_TASK_ID bash "$array"
expect_fail "one run per task" "must be 2 to 100000" env VDS_RUNS_PER_TASK=1 SLURM_ARRAY_TASK_ID=0 bash "$array"
expect_fail "octal-looking runs" "decimal integer" env VDS_RUNS_PER_TASK=010 SLURM_ARRAY_TASK_ID=0 bash "$array"
expect_fail "expression as seed" "decimal integer" env 'VDS_SEED0=a[$(touch PWNED)]' SLURM_ARRAY_TASK_ID=0 bash "$array"
expect_fail "seeds past 2^32-1" "largest is 4294967295" env VDS_SEED0=4294967295 SLURM_ARRAY_TASK_ID=0 bash "$array"
# a task whose vds fails leaves no part (and no partial one under the part's name)
expect_fail "vds fails" "distance" task 3 --distance -1
[ ! -e "$odd/parts/part-3.csv" ] || { echo "FAIL: a failed task left part-3.csv"; failures=$((failures + 1)); }

# merge refuses incomplete or inconsistent parts, naming the file
cp -r "$odd/parts" good
expect_fail "wrong TASKS (more)" "missing '.*part-3.csv'" bash "$merge" "$odd/parts" 4 out.csv
expect_fail "wrong TASKS (fewer)" "beyond the 2 expected tasks" bash "$merge" "$odd/parts" 2 out.csv
expect_fail "wrong runs per task" "has 2 rows, expected VDS_RUNS_PER_TASK = 3" \
  env VDS_RUNS_PER_TASK=3 bash "$merge" "$odd/parts" 3 out.csv
expect_fail "wrong first seed" "seeds are not VDS_SEED0 = 1" env VDS_SEED0=1 bash "$merge" "$odd/parts" 3 out.csv
head -n 2 good/part-1.csv > "$odd/parts/part-1.csv"
expect_fail "a part cut by a row" "part-1.csv' has 1 rows" bash "$merge" "$odd/parts" 3 out.csv
head -c -1 good/part-1.csv > "$odd/parts/part-1.csv"
expect_fail "a part cut mid-line" "does not end with a newline" bash "$merge" "$odd/parts" 3 out.csv
{ echo "seed,other"; tail -n +2 good/part-1.csv; } > "$odd/parts/part-1.csv"
expect_fail "another header" "has the header 'seed,other'" bash "$merge" "$odd/parts" 3 out.csv
: > "$odd/parts/part-1.csv"
expect_fail "an empty part" "is empty" bash "$merge" "$odd/parts" 3 out.csv
cp good/part-0.csv "$odd/parts/part-1.csv"
expect_fail "a part twice" "row 3 has seed 7, expected 9" bash "$merge" "$odd/parts" 3 out.csv
expect_fail "TASKS not a number" "TASKS must be a decimal integer" bash "$merge" "$odd/parts" '1+1' out.csv
expect_fail "no such folder" "is not a folder" bash "$merge" "$tmp/nowhere" 3 out.csv
[ ! -e out.csv ] && [ ! -e out.csv.partial ] || { echo "FAIL: a refused merge left output"; failures=$((failures + 1)); }

[ -z "$(find "$tmp" -name PWNED)" ] || { echo "FAIL: a name was evaluated by a shell"; failures=$((failures + 1)); }
[ "$failures" -eq 0 ] || { echo "$failures checks failed"; exit 1; }
echo "slurm example test passed"
