#!/usr/bin/env bash
# valgrind memcheck over the main commands (the build in build/): zero errors, zero leaks
# (definite, indirect, possible) or it fails.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/deps.sh ci
[ -x build/vds ] || bash scripts/build.sh build
vg=(valgrind --quiet --error-exitcode=99 --leak-check=full --suppressions=scripts/valgrind.supp
    --show-leak-kinds=definite,indirect,possible --errors-for-leak-kinds=definite,indirect,possible)
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
fail=0
check() { # expected-exit-code command...
  local want=$1
  shift
  local got=0
  "${vg[@]}" ./build/vds "$@" >"$out/stdout" 2>"$out/stderr" || got=$?
  if [ "$got" != "$want" ]; then
    echo "FAIL (exit $got, expected $want): vds $*"
    grep -v "^vds" "$out/stderr" | head -30
    fail=1
  else
    echo "ok: vds $*"
  fi
}
check 0 eval --ratios 4.3,4.3,4.3,4.3 --json
check 0 eval --vehicle data/paper-2x-axle.json --ratios 4.77,4.26
check 0 sweep --case III --json --csv "$out/s.csv"
check 0 optimize --norm power --json
check 0 optimize --norm mean-speed --allow-skid
check 0 optimize --norm none --u-min 3
check 0 simulate --distance 30 --json --csv "$out/sim.csv"
check 0 simulate --distance 10 --runs 3 --threads 2 --json
check 0 simulate --terrain data/mud-patch.json --distance 20
check 0 report --out "$out/report" --distance 10 --runs 2 --no-figures --quiet --drive-distance 3
check 2 eval --vehicle tests/data/bad-mu.json --ratios 1,1
check 3 eval --vehicle tests/data/stuck.json --ratios 4,4 --json
check 1 optimize --norm rubber
check 4 simulate --terrain /nonexistent.json
exit $fail
