#!/usr/bin/env bash
# The real-time core (libvds-core.a) calls nothing but libm and the C library's memory copies,
# and has no mutable global state (no .data or .bss symbols).
set -euo pipefail
lib=$1
allowed=' acos asin asinh atan atan2 cos cosh exp exp2 expm1 fabs floor fmax fmin hypot log log10 log1p log2 pow sin sinh sqrt tan tanh memcpy memmove memset '
bad=0
for sym in $(nm -u "$lib" | awk '{print $2}' | sort -u); do
  case "$sym" in vds_*) continue ;; esac
  case "$allowed" in *" $sym "*) ;; *) echo "core calls $sym"; bad=1 ;; esac
done
if nm "$lib" | grep -E ' [BbDd] ' ; then
  echo "core has mutable global state (above)"
  bad=1
fi
[ $bad -eq 0 ] && echo "libvds-core: libm and memory copies only, no mutable globals"
exit $bad
