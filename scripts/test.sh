#!/usr/bin/env bash
# Builds vds and runs every test. With --sanitize: under AddressSanitizer and
# UndefinedBehaviorSanitizer, in build-asan/. Warnings are errors (-DVDS_WERROR=ON).
set -euo pipefail
cd "$(dirname "$0")/.."
if [ "${1:-}" = "--sanitize" ]; then
  bash scripts/build.sh build-asan -DVDS_SANITIZE=ON -DCMAKE_BUILD_TYPE=Debug -DVDS_WERROR=ON
  export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
  ctest --test-dir build-asan --output-on-failure
else
  bash scripts/build.sh build -DVDS_WERROR=ON
  ctest --test-dir build --output-on-failure
fi
