#!/usr/bin/env bash
# Installs the Debian packages vds needs, only those that are missing.
# Usage: deps.sh [ci | slurm | bindings]
set -euo pipefail
# groff-base renders the man page (the install test checks it renders without warnings)
packages=(build-essential cmake pkg-config libcjson-dev libgsl-dev libcmocka-dev libnlopt-dev gnuplot-nox
  groff-base)
case "${1:-}" in
  # `deps.sh ci`: also what the hardening jobs need (fuzzing with clang's libFuzzer, valgrind)
  ci) packages+=(clang libclang-rt-14-dev valgrind) ;;
  # `deps.sh slurm`: a single-node Slurm cluster for scripts/slurm_test.sh
  slurm) packages+=(slurm-wlm munge) ;;
  # `deps.sh bindings`: the Python package (python/) and the Octave MEX interface (matlab/):
  # the CPython headers, venv with pip and wheel, NumPy, pytest, matplotlib (the example), and
  # Octave with mkoctfile (scripts/python_test.sh, scripts/octave_test.sh)
  bindings) packages+=(python3-dev python3-venv python3-pip python3-wheel python3-setuptools
    python3-numpy python3-pytest python3-matplotlib octave liboctave-dev) ;;
  "") ;;
  *) echo "deps.sh: unknown group '$1' (allowed: ci, slurm, bindings)" >&2; exit 1 ;;
esac
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "vds: installing missing Debian packages: ${missing[*]}"
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
