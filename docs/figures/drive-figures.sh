#!/usr/bin/env bash
# Draws the figures of docs/dynamics.md: runs `vds drive` for their data (into a temporary
# folder), then gnuplot. Usage, from the repository root:
#   bash docs/figures/drive-figures.sh [path/to/vds]      (default build/vds)
# Every name in the scripts is written in them; the data are numbers and the program's own
# column and driveline names, passed to gnuplot as a file name it only reads.
set -euo pipefail
vds=${1:-build/vds}
here=$(cd "$(dirname "$0")" && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
q=(--quiet --no-steady)
"$vds" drive "${q[@]}" --terrain data/mud-patch.json --distance 160 \
  --drivelines open,locked,tcs,ev-slip,vds-oracle --csv "$tmp/mud.csv" --csv-every 0.02 >/dev/null
"$vds" drive "${q[@]}" --course circle:8 --distance 80 --drivelines open,locked,vds-oracle \
  --csv "$tmp/circle.csv" --csv-every 0.02 >/dev/null
"$vds" drive "${q[@]}" --distance 60 --drivelines open,locked,vds-oracle \
  --csv "$tmp/nsl.csv" --csv-every 0.01 >/dev/null
for fig in drive-mud-patch drive-circle drive-nsl; do
  case $fig in drive-mud-patch) data=$tmp/mud.csv ;; drive-circle) data=$tmp/circle.csv ;; *) data=$tmp/nsl.csv ;; esac
  gnuplot -e "data='$data'; out='$here/$fig.png'" "$here/$fig.gp"
done
echo "wrote $here/drive-mud-patch.png, drive-circle.png, drive-nsl.png"
