#!/usr/bin/env bash
# The Python package (python/, docs/python.md) from a clean clone in one command: installs the
# missing Debian packages (scripts/deps.sh bindings), builds vds (the program the tests compare
# with), installs the package offline into a new virtual environment exactly as the README says
# (its setup builds the C library with the repository's CMake and links it in), and runs the
# pytest suite (python/tests; test_setup.py builds wheels with the environment's pip against
# build/'s archives) and the Fig. 5 example from outside the source tree.
# PYTHON selects the interpreter (default /usr/bin/python3: Debian's, which sees python3-numpy).
set -euo pipefail
cd "$(dirname "$0")/.."
repo=$PWD
bash scripts/deps.sh bindings
bash scripts/build.sh build
py=${PYTHON:-/usr/bin/python3}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
echo "== python: venv and offline install ($("$py" --version))"
"$py" -m venv --system-site-packages "$tmp/env"
"$tmp/env/bin/pip" install --quiet --no-build-isolation --no-index ./python
echo "== python: pytest"
cd "$tmp"
VDS_CLI="$repo/build/vds" "$tmp/env/bin/python" -m pytest -q -p no:cacheprovider "$repo/python/tests"
echo "== python: examples/figure5.py"
"$tmp/env/bin/python" "$repo/python/examples/figure5.py" --out "$tmp/figure5.png"
