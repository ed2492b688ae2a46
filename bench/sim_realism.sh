#!/usr/bin/env bash
# Realism of the simulated urban canyon next to open sky (issue 4): satellite counts, NLOS
# share, GDOP, and rnx2rtkp's RTK fix rate on both, plus a plot per scenario.
#
#   bench/sim_realism.sh [BUILD_DIR] [SECONDS] [OUT_DIR]     (defaults: build, 300, out/realism)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
build=${1:-$here/../build}
secs=${2:-300}
out=${3:-out/realism}
canyon=$build/apps/canyon/canyon
py=/usr/bin/python3; [ -x $py ] || py=python3
mkdir -p "$out"
for s in urban-canyon open-sky; do
  # Cameras at 0.1 Hz: these statistics need no images.
  printf 'base: %s\ncamera: {rate_hz: 0.1}\n' "$s" > "$out/$s.yaml"
  "$canyon" simulate --scenario "$out/$s.yaml" --duration "$secs" --out "$out/$s" 2>&1 | tail -1
  "$canyon" solve --mode spp --dataset "$out/$s" --out "$out/$s/spp.csv" 2>/dev/null
  echo "== $s"
  $py "$here/sim_realism.py" "$out/$s" "$out/$s/spp.csv" "$out/$s.png"
  base=$(awk '/APPROX POSITION XYZ/{print $1, $2, $3}' "$out/$s/gnss/base.obs")
  rnx2rtkp -k "$here/rtklib/rtk.conf" -r $base -o "$out/$s/rtklib.pos" \
    "$out/$s/gnss/rover.obs" "$out/$s/gnss/base.obs" "$out/$s/gnss/nav.rnx" 2>/dev/null
  "$canyon" eval --truth "$out/$s/truth.csv" --solution "$out/$s/rtklib.pos" --lever-arm 0,0,0.45 \
    | grep -E "^epochs|fix rate|wrong-fix|RMS 3D" | sed "s/^/rnx2rtkp rtk: /"
done
