#!/usr/bin/env bash
# The Octave/MATLAB interface (matlab/, docs/octave.md) from a clean clone in one command:
# installs the missing Debian packages (scripts/deps.sh bindings: octave, liboctave-dev),
# builds vds (the program the tests compare with), builds the MEX functions with
# matlab/build_octave.sh (the C library with the repository's CMake, then vds_build.m under
# Octave's mex), and runs matlab/tests/vds_test.m, which ends with "N passed, M failed" and
# runs the example matlab/examples/vds_example.m.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/deps.sh bindings
bash scripts/build.sh build
echo "== octave: build the MEX functions (matlab/build_octave.sh)"
bash matlab/build_octave.sh
echo "== octave: matlab/tests/vds_test.m"
# --no-history: Octave 7.3 otherwise reports a failed history write at exit on some machines
VDS_CLI="$PWD/build/vds" octave-cli --no-gui --norc --no-history \
  --eval "addpath('matlab/tests'); exit(vds_test() > 0)"
