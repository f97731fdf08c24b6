#!/usr/bin/env bash
# Draws the figures of docs/estimation.md: runs `vds drive` for their data (into a temporary
# folder), then gnuplot. Usage, from the repository root:
#   bash docs/figures/estimation-figures.sh [path/to/vds]      (default build/vds)
# The data are the program's numbers (its text table, read by awk) and its own column names.
set -euo pipefail
vds=${1:-build/vds}
here=$(cd "$(dirname "$0")" && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
q=(--quiet --no-steady --mode speed --speed 3.5 --drivelines locked,tcs,vds-oracle,vds
   --latency-ms 0,10,25,50,100,150)
# the latency sweep's rows ("vds L ms yes V eta Wh/km slip stuck") and the baselines' rows
sweep() { # TERRAIN_ARGS... > "latency tcs-or-vds Wh/km slip"
  "$vds" drive "${q[@]}" "$@" | awk '
    /^(vds|tcs) +[0-9]+ ms/ { print $2, ($1 == "tcs"), $7, $8 }
    /^locked / { locked = $5 } /^vds-oracle / { oracle = $5 }
    END { print "# locked", locked, "oracle", oracle }'
}
sweep --distance 1000 > "$tmp/nsl.dat"
sweep --terrain data/mud-patch.json --distance 400 > "$tmp/mud.dat"
gnuplot -e "nsl='$tmp/nsl.dat'; mud='$tmp/mud.dat'; out='$here/estimation-latency.png'" \
  "$here/estimation-latency.gp"
"$vds" drive --quiet --no-steady --terrain data/mud-patch.json --distance 160 \
  --drivelines locked,tcs,vds-oracle,vds --csv "$tmp/mud.csv" --csv-every 0.02 >/dev/null
gnuplot -e "data='$tmp/mud.csv'; out='$here/estimation-mud-patch.png'" "$here/estimation-mud-patch.gp"
echo "wrote $here/estimation-latency.png, estimation-mud-patch.png"
