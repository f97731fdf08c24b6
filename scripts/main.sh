#!/usr/bin/env bash
# Builds vds and runs the paper's study on the built-in defaults (preset paper-4x4).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh build
mkdir -p out
for c in I II III; do
  echo "== vds sweep --case $c"
  ./build/vds sweep --case "$c" --csv "out/sweep-case-$c.csv"
  echo
done
echo "== vds eval with every ratio at u_fd (the base driveline)"
./build/vds eval --ratios 4.3,4.3,4.3,4.3
