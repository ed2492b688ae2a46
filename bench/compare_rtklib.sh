#!/usr/bin/env bash
# Side-by-side canyon vs RTKLIB rnx2rtkp on the shared real data, in one run: accuracy against
# truth (canyon eval for both) and whole-process time (best of N runs each, same machine, same
# moment). Prints a Markdown table; docs/results.md holds its output.
#
#   bench/compare_rtklib.sh [BUILD_DIR] [RUNS]      (defaults: build, 5)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/.." && pwd)
build=${1:-$root/build}
runs=${2:-5}
canyon=$build/apps/canyon/canyon
data=${CANYON_DATA:-$root/../shared/data}
[ -x "$canyon" ] || { echo "build canyon first ($canyon)" >&2; exit 2; }
command -v rnx2rtkp >/dev/null || { echo "rnx2rtkp not found (Debian package rtklib)" >&2; exit 2; }
[ -d "$data/gnss" ] || { echo "skipped: data not found ($data)" >&2; exit 0; }
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT

# Best wall and best CPU (user + system) time of $runs runs of a command, seconds: "WALL CPU".
# On a shared machine the wall time carries other processes' load; both engines are
# single-threaded, so CPU time is the fairer comparison and the ratios below use both.
best_time() {
  local bw=1e9 bc=1e9
  for _ in $(seq "$runs"); do
    /usr/bin/time -f "%e %U %S" -o "$out/time.txt" "$@" >/dev/null 2>&1
    read -r w u s < <(tail -1 "$out/time.txt")
    bw=$(python3 -c "print(min($bw, $w))")
    bc=$(python3 -c "print(round(min($bc, $u + $s), 2))")
  done
  echo "$bw $bc"
}
# "WALL CPU" -> "WALL (cpu CPU)" for the table.
show_time() { read -r w c <<< "$1"; echo "$w (cpu $c)"; }
# ratio NAME "WALL CPU" "WALL CPU" -> one line on stderr.
ratio() {
  read -r cw cc <<< "$2"; read -r rw rc <<< "$3"
  echo "$1 time ratio canyon/rnx2rtkp: wall $(python3 -c "print(round($cw/$rw, 2))"), cpu $(python3 -c "print(round($cc/max($rc,1e-3), 2))")" >&2
}

# metric NAME FILE TRUTH_ARGS... -> prints "epochs fix% hRMS h95 3DRMS 3D95"
metric() {
  local sol=$1; shift
  "$canyon" eval "$@" --solution "$sol" --json "$out/m.json" >/dev/null
  python3 - "$out/m.json" <<'PY'
import json, sys
m = json.load(open(sys.argv[1]))["all"]
f = lambda v: "-" if v is None else f"{v:.3f}"
print(m["epochs"], f"{100*m['fix_rate']:.1f}", f(m["rms_h_m"]), f(m["p95_h_m"]), f(m["rms_3d_m"]), f(m["p95_3d_m"]))
PY
}

llh2xyz() { python3 -c "
import math,sys
lat,lon,h=map(float,sys.argv[1:4]);a=6378137;f=1/298.257223563;e2=f*(2-f)
la,lo=math.radians(lat),math.radians(lon);N=a/math.sqrt(1-e2*math.sin(la)**2)
print((N+h)*math.cos(la)*math.cos(lo),(N+h)*math.cos(la)*math.sin(lo),(N*(1-e2)+h)*math.sin(la))" $1 $2 $3; }

hk=$data/gnss/urbannav_hk_tst_20190428_rover_only
st=$data/gnss/matrtklib_static_septentrio_2024
gn=$data/gnss/rtklib_geonet_0759_3040_2005
rover_pt=$(tr -s ' \t' ',' < "$st/rover_position.txt" | sed 's/,$//')
base_xyz=$(llh2xyz $(cat "$st/base_position.txt"))
gn_base=$(awk '/APPROX POSITION XYZ/{print $1, $2, $3}' "$gn/30400920.05o")

echo "| data set | mode | engine | epochs with truth | fix % | hRMS m | h95 m | 3D RMS m | 3D95 m | time s |"
echo "|---|---|---|---|---|---|---|---|---|---|"
row() { echo "| $1 | $2 | $3 | $(echo "$4" | tr ' ' '|' | sed 's/|/ | /g') | $5 |"; }

# 1. Hong Kong urban canyon, SPP, GPS+BeiDou (the nav data has only those), 10 deg.
c_args=(solve --mode spp --rover "$hk/COM3_190428_124409.obs" --nav "$hk/hksc1180.19n" --nav "$hk/hksc1180.19b")
"$canyon" "${c_args[@]}" --out "$out/hk_c.pos" 2>/dev/null
t_c=$(best_time "$canyon" "${c_args[@]}" --out "$out/hk_c2.pos")
r_args=(-k "$here/rtklib/spp.conf" -o "$out/hk_r.pos" "$hk/COM3_190428_124409.obs" "$hk/hksc1180.19n" "$hk/hksc1180.19b")
rnx2rtkp "${r_args[@]}" 2>/dev/null
t_r=$(best_time rnx2rtkp "${r_args[@]}")
row "Hong Kong TST urban (u-blox, 1760 s)" spp canyon "$(metric "$out/hk_c.pos" --truth "$hk/groundTruth_TST.csv")" "$(show_time "$t_c")"
# The same without the Doppler-aided position filter: per-epoch fixes, as rnx2rtkp makes them.
"$canyon" "${c_args[@]}" --set spp.doppler_filter=false --out "$out/hk_c1.pos" 2>/dev/null
row "" spp "canyon, per epoch (spp.doppler_filter=false)" "$(metric "$out/hk_c1.pos" --truth "$hk/groundTruth_TST.csv")" "-"
row "" spp rnx2rtkp "$(metric "$out/hk_r.pos" --truth "$hk/groundTruth_TST.csv")" "$(show_time "$t_r")"

# 2. Septentrio static 1 m baseline: SPP against the known rover point.
c_args=(solve --mode spp --rover "$st/rover.obs" --nav "$st/base.nav")
"$canyon" "${c_args[@]}" --out "$out/st_c.pos" 2>/dev/null
t_c=$(best_time "$canyon" "${c_args[@]}" --out "$out/st_c2.pos")
r_args=(-k "$here/rtklib/spp.conf" -o "$out/st_r.pos" "$st/rover.obs" "$st/base.nav")
rnx2rtkp "${r_args[@]}" 2>/dev/null
t_r=$(best_time rnx2rtkp "${r_args[@]}")
row "Septentrio static (301 s, all GNSS)" spp canyon "$(metric "$out/st_c.pos" --truth-point "$rover_pt")" "$(show_time "$t_c")"
row "" spp rnx2rtkp "$(metric "$out/st_r.pos" --truth-point "$rover_pt")" "$(show_time "$t_r")"
ratio "spp (Septentrio)" "$t_c" "$t_r"

# 3. Septentrio RTK, processed kinematic.
c_args=(solve --mode rtk --rover "$st/rover.obs" --base "$st/base.obs" --nav "$st/base.nav" --base-pos "$(echo $base_xyz | tr ' ' ',')")
"$canyon" "${c_args[@]}" --out "$out/str_c.pos" 2>/dev/null
t_c=$(best_time "$canyon" "${c_args[@]}" --out "$out/str_c2.pos")
r_args=(-k "$here/rtklib/rtk.conf" -f 3 -r $base_xyz -o "$out/str_r.pos" "$st/rover.obs" "$st/base.obs" "$st/base.nav")
rnx2rtkp "${r_args[@]}" 2>/dev/null
t_r=$(best_time rnx2rtkp "${r_args[@]}")
row "Septentrio static, 1 m baseline" rtk canyon "$(metric "$out/str_c.pos" --truth-point "$rover_pt")" "$(show_time "$t_c")"
row "" rtk rnx2rtkp "$(metric "$out/str_r.pos" --truth-point "$rover_pt")" "$(show_time "$t_r")"
ratio "rtk (Septentrio)" "$t_c" "$t_r"

# 4. GEONET 0759/3040: SPP and RTK; no published truth, so SPP is scored against the RTK-fixed
#    mean position of rnx2rtkp, and canyon's RTK against rnx2rtkp's fixed epochs.
rnx2rtkp -k "$here/rtklib/rtk.conf" -f 2 -r $gn_base -o "$out/gn_rr.pos" "$gn/07590920.05o" "$gn/30400920.05o" "$gn/30400920.05n" 2>/dev/null
gn_pt=$(awk '!/^%/ && $6==1 {la+=$3; lo+=$4; h+=$5; n++} END {printf "%.9f,%.9f,%.4f", la/n, lo/n, h/n}' "$out/gn_rr.pos")
c_args=(solve --mode spp --rover "$gn/07590920.05o" --nav "$gn/07590920.05n")
"$canyon" "${c_args[@]}" --out "$out/gn_c.pos" 2>/dev/null
t_c=$(best_time "$canyon" "${c_args[@]}" --out "$out/gn_c2.pos")
r_args=(-k "$here/rtklib/spp.conf" -o "$out/gn_r.pos" "$gn/07590920.05o" "$gn/07590920.05n")
rnx2rtkp "${r_args[@]}" 2>/dev/null
t_r=$(best_time rnx2rtkp "${r_args[@]}")
row "GEONET 0759 (30 s, GPS L1/L2)" spp canyon "$(metric "$out/gn_c.pos" --truth-point "$gn_pt")" "$(show_time "$t_c")"
row "" spp rnx2rtkp "$(metric "$out/gn_r.pos" --truth-point "$gn_pt")" "$(show_time "$t_r")"
c_args=(solve --mode rtk --rover "$gn/07590920.05o" --base "$gn/30400920.05o" --nav "$gn/30400920.05n")
"$canyon" "${c_args[@]}" --out "$out/gnr_c.pos" 2>/dev/null
t_c=$(best_time "$canyon" "${c_args[@]}" --out "$out/gnr_c2.pos")
t_r=$(best_time rnx2rtkp -k "$here/rtklib/rtk.conf" -f 2 -r $gn_base -o "$out/gn_rr2.pos" "$gn/07590920.05o" "$gn/30400920.05o" "$gn/30400920.05n")
awk '/^%/ || $6==1' "$out/gn_rr.pos" > "$out/gn_rr_fixed.pos"
row "GEONET 0759-3040, 3.3 km" rtk "canyon vs rnx2rtkp fixed" "$(metric "$out/gnr_c.pos" --truth "$out/gn_rr_fixed.pos")" "$(show_time "$t_c")"
row "" rtk "rnx2rtkp vs its mean" "$(metric "$out/gn_rr.pos" --truth-point "$gn_pt")" "$(show_time "$t_r")"
