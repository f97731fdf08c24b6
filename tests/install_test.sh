#!/usr/bin/env bash
# Installs the build into a temporary prefix and builds examples/eval_paper.c against it with
# pkg-config, statically (the archives by hand, and what pkg-config --static lists) and
# dynamically; each must print the base driveline's eta_vmp. examples/vehicle_computer.c is
# built against vds-core alone, and both examples by a CMake project with find_package(vds)
# and the targets vds::core and vds::vds. The man
# page vds(1) must be installed and render without a warning; the documentation (README.md,
# LICENSE, every docs/*.md, the examples) must be installed under share/doc/vds.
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
# pkg-config --static gives everything a static link needs (OpenMP, GSL, cJSON in Libs.private)
cc -std=c11 $(pkg-config --cflags vds) "$src/examples/eval_paper.c" -o "$prefix/ex_pc_static" \
  -Wl,-Bstatic $(pkg-config --libs-only-L vds) -lvds -lvds-core -Wl,-Bdynamic \
  $(pkg-config --static --libs-only-other vds) \
  $(pkg-config --static --libs vds | tr ' ' '\n' | grep -v -e '^-lvds$' -e '^-lvds-core$' | tr '\n' ' ')
[ "$("$prefix/ex_pc_static")" = "eta_vmp = 0.91714" ]
# the vehicle computer's loop against the real-time core alone (vds-core: libm)
cc -std=c11 $(pkg-config --cflags vds-core) "$src/examples/vehicle_computer.c" -o "$prefix/vc" \
  $(pkg-config --variable=libdir vds-core)/libvds-core.a -lm
"$prefix/vc" 2 | grep -q "control steps: 200, held: 0"
# a CMake project: find_package(vds) and the exported targets vds::core and vds::vds
mkdir -p "$prefix/consumer"
cat > "$prefix/consumer/CMakeLists.txt" <<'CMAKE'
cmake_minimum_required(VERSION 3.16)
project(consumer C)
find_package(vds REQUIRED)
add_executable(vc vehicle_computer.c)
target_link_libraries(vc PRIVATE vds::core)
add_executable(ev eval_paper.c)
target_link_libraries(ev PRIVATE vds::vds)
CMAKE
cp "$src/examples/vehicle_computer.c" "$src/examples/eval_paper.c" "$prefix/consumer/"
cmake -S "$prefix/consumer" -B "$prefix/consumer/build" -DCMAKE_PREFIX_PATH="$prefix" >/dev/null
cmake --build "$prefix/consumer/build" >/dev/null
LD_LIBRARY_PATH="$(pkg-config --variable=libdir vds)" "$prefix/consumer/build/vc" 1 | grep -q "control steps: 100, held: 0"
[ "$(LD_LIBRARY_PATH="$(pkg-config --variable=libdir vds)" "$prefix/consumer/build/ev")" = "eta_vmp = 0.91714" ]
"$prefix/bin/vds" eval --vehicle "$prefix/share/vds/paper-4x4.json" --ratios 4.3,4.3,4.3,4.3 | grep -q "eta_vmp           0.917143"

# the man page and the documentation
page=$prefix/share/man/man1/vds.1
doc=$prefix/share/doc/vds
test -f "$page"
cmp "$page" "$src/man/vds.1"
test -f "$doc/README.md" && test -f "$doc/LICENSE"
grep -q "^MIT License" "$doc/LICENSE"
for f in "$src"/docs/*.md; do cmp "$f" "$doc/docs/$(basename "$f")"; done
test -x "$doc/examples/slurm/vds_array.sbatch" && test -x "$doc/examples/slurm/merge.sh"
test -f "$doc/examples/slurm/README.md"
# groff (Debian's groff-base, which man uses) with every warning on: none may be printed
warnings=$(groff -man -Tutf8 -ww -z "$page" 2>&1)
[ -z "$warnings" ] || { echo "groff warnings in vds.1:"; echo "$warnings"; exit 1; }
text=$(groff -man -Tutf8 -rLL=100n -P-cbou "$page" 2>&1)
for want in "VDS(1)" "SYNOPSIS" "EXIT STATUS" "vds simulate [--vehicle FILE" "--terrain-preset NAME" \
    "PREFIX/share/doc/vds/docs/" "MIT. Copyright (c) 2026 the vds authors."; do
  grep -qF -- "$want" <<<"$text" || { echo "the rendered vds.1 lacks '$want'"; exit 1; }
done
if command -v man >/dev/null; then
  # man finds the installed page by the prefix's MANPATH
  shown=$(MANPATH=$prefix/share/man MANWIDTH=80 man vds 2>&1)
  grep -qF "vds - Virtual Driveline System" <<<"$shown" || { echo "man vds: $shown"; exit 1; }
fi
echo "install test passed"
