#!/usr/bin/env bash
# Builds the libFuzzer harnesses with clang (ASan + UBSan) in build-fuzz/ and runs each for
# SECONDS (default 60) on a copy of its seed corpus in fuzz/corpus/. Fails on any crash.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
bash scripts/deps.sh ci
CC=clang cmake -S . -B build-fuzz -DVDS_FUZZ=ON -DVDS_BUILD_TESTS=OFF -DVDS_BUILD_BENCH=OFF \
  -DVDS_WERROR=OFF -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build build-fuzz -j"$(nproc)" --target fuzz_vehicle fuzz_terrain fuzz_cli
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
status=0
for h in vehicle terrain cli; do
  mkdir -p "$work/$h"
  echo "== fuzz_$h for ${seconds} s"
  mask=0
  [ "$h" = cli ] && mask=3 # the commands' own output is noise; libFuzzer still reports
  if ! ./build-fuzz/fuzz/fuzz_$h -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
       -close_fd_mask=$mask \
       -artifact_prefix="$work/crash-$h-" "$work/$h" "fuzz/corpus/$h" 2>"$work/$h.log"; then
    tail -40 "$work/$h.log"
    mkdir -p fuzz-artifacts && cp "$work"/crash-* fuzz-artifacts/ 2>/dev/null || true
    status=1
  else
    grep -E "^#[0-9]+ +DONE" "$work/$h.log" | tail -1 || tail -2 "$work/$h.log"
  fi
done
exit $status
