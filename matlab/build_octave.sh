#!/usr/bin/env bash
# Builds the vds MEX functions for Octave in matlab/ (docs/octave.md): the C library's static
# archives with the repository's CMake (in matlab/build; or those of VDS_BUILD_DIR, a folder
# built by scripts/build.sh), then vds_build.m under octave-cli, which runs Octave's
# mex (mkoctfile --mex) on the same sources MATLAB's mex builds.
# Needs: bash scripts/deps.sh bindings (octave, liboctave-dev for mkoctfile, cmake, the libraries).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(dirname "$here")
if [ -n "${VDS_BUILD_DIR:-}" ]; then
  libdir=$(cd "$VDS_BUILD_DIR" && pwd)
else
  libdir=$here/build
  cmake -S "$root" -B "$libdir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DVDS_BUILD_TESTS=OFF \
    -DVDS_BUILD_BENCH=OFF >/dev/null
  cmake --build "$libdir" --target vds_static vds_core_static -j"$(nproc)" >/dev/null
fi
for a in libvds.a libvds-core.a; do
  [ -f "$libdir/$a" ] || { echo "build_octave.sh: $libdir/$a is missing" >&2; exit 1; }
done
command -v octave-cli >/dev/null || { echo "build_octave.sh: octave-cli is missing: bash scripts/deps.sh bindings" >&2; exit 1; }
# the folder goes in as a string argument of vds_build, quoted for Octave ('' inside '...')
octave-cli --no-gui --norc --no-history --eval \
  "addpath('${here//\'/\'\'}'); vds_build('${libdir//\'/\'\'}');"
