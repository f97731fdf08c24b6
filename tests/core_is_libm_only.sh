#!/usr/bin/env bash
# The real-time core (libvds-core.a) calls nothing but libm and the C library's memory copies
# (every other undefined symbol must be defined by the archive itself), and has no mutable
# global state (no .data or .bss symbols).
set -euo pipefail
lib=$1
allowed=' acos asin asinh atan atan2 cos cosh exp exp2 expm1 fabs floor fmax fmin hypot log log10 log1p log2 lround pow sin sinh sqrt tan tanh memcpy memmove memset '
defined=" $(nm --defined-only "$lib" 2>/dev/null | awk 'NF == 3 {print $3}' | sort -u | tr '\n' ' ') "
bad=0
for sym in $(nm -u "$lib" | awk '{print $2}' | sort -u); do
  case "$defined" in *" $sym "*) continue ;; esac
  case "$allowed" in *" $sym "*) ;; *) echo "core calls $sym"; bad=1 ;; esac
done
if nm "$lib" | grep -E ' [BbDd] ' ; then
  echo "core has mutable global state (above)"
  bad=1
fi
[ $bad -eq 0 ] && echo "libvds-core: libm and memory copies only, no mutable globals"
exit $bad
