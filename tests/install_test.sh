#!/usr/bin/env bash
# Installs the build into a temporary prefix and builds examples/eval_paper.c against it with
# pkg-config, statically and dynamically; both must print the base driveline's eta_vmp.
set -euo pipefail
build=$1 src=$2
prefix=$(mktemp -d)
trap 'rm -rf "$prefix"' EXIT
cmake --install "$build" --prefix "$prefix" >/dev/null
test -x "$prefix/bin/vds"
test -f "$prefix/include/vds/model.h"
test -f "$prefix/share/vds/paper-4x4.json"
libdir=$(dirname "$(find "$prefix" -name vds.pc | head -1)")
export PKG_CONFIG_PATH="$libdir"
cc -std=c11 $(pkg-config --cflags vds) "$src/examples/eval_paper.c" -o "$prefix/ex_static" \
  $(pkg-config --variable=libdir vds)/libvds.a $(pkg-config --variable=libdir vds-core)/libvds-core.a $(pkg-config --libs libcjson gsl) -lm
cc -std=c11 $(pkg-config --cflags vds) "$src/examples/eval_paper.c" -o "$prefix/ex_shared" \
  $(pkg-config --libs vds)
out1=$("$prefix/ex_static")
out2=$(LD_LIBRARY_PATH="$(pkg-config --variable=libdir vds)" "$prefix/ex_shared")
echo "$out1 / $out2"
[ "$out1" = "eta_vmp = 0.91714" ] && [ "$out2" = "eta_vmp = 0.91714" ]
"$prefix/bin/vds" eval --vehicle "$prefix/share/vds/paper-4x4.json" --ratios 4.3,4.3,4.3,4.3 | grep -q "eta_vmp           0.917143"
echo "install test passed"
