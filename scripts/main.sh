#!/usr/bin/env bash
# Builds vds and reproduces the paper's whole study on the built-in defaults (paper-4x4 on nsl):
# data, figures, report.md and report.html in out/report.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh build
./build/vds report --out out/report
