#!/usr/bin/env bash
# rtk against rtk-ins on several simulated urban canyons (issue 5's comparison), one row per seed:
# fix rate, wrong-fix rate and 3D RMS of each, scored as `canyon demo` scores them (rtk at the
# antenna, rtk-ins at the body origin). One seed decides little in a canyon, where every outlier
# and fix decision amplifies small differences; the mean over seeds is the figure to compare.
# Forty by default: a change of rounding alone moves the rtk-ins mean of ten seeds by 1-2 m
# (docs/rtk_ins.md, "Twenty seeds"), and seeds 21-40 turned a wrong-fix verdict of seeds 1-20
# ("Session 9"). About 10 minutes on the 2-core machine.
#
#   bench/urban_modes.sh [BUILD_DIR] [SECONDS] [SEEDS...]   (defaults: build, 120, seeds 1 to 40)
#   extra solve settings, for both modes and for rtk-ins only:
#     BOTH_SET="gnss.stochastic=cmp" RTK_INS_SET="rtk.innovation_gate_sigma=0" bench/urban_modes.sh
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
build=${1:-$here/../build}
secs=${2:-120}
shift $(( $# > 2 ? 2 : $# )) || true
seeds=${*:-$(seq -s ' ' 1 40)}
canyon=$build/apps/canyon/canyon
[ -x "$canyon" ] || { echo "build canyon first ($canyon)" >&2; exit 2; }
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
printf 'base: urban-canyon\ncamera: {rate_hz: 0.1}\n' > "$out/uc.yaml"   # no images needed
both_args=()
for kv in ${BOTH_SET:-}; do both_args+=(--set "$kv"); done
set_args=("${both_args[@]}")
for kv in ${RTK_INS_SET:-}; do set_args+=(--set "$kv"); done
# fix% wrong% 3D-RMS from canyon eval's text output ("all" column)
score() { "$canyon" eval "$@" | awk '/^fix rate/{f=$(NF-1)} /^wrong-fix/{w=$(NF-1)} /^RMS 3D/{r=$(NF-1)} END{print f, w, r}'; }
echo "| seed | rtk fix % | rtk wrong % | rtk 3D RMS m | rtk-ins fix % | rtk-ins wrong % | rtk-ins 3D RMS m |"
echo "|---|---|---|---|---|---|---|"
for s in $seeds; do
  d=$out/s$s
  "$canyon" simulate --scenario "$out/uc.yaml" --duration "$secs" --seed "$s" --out "$d" >/dev/null 2>&1
  lever=$(awk -F'[][]' '/lever_arm_b/{gsub(/ /, "", $2); print $2}' "$d/calib.yaml")
  "$canyon" solve --mode rtk --dataset "$d" "${both_args[@]}" --out "$d/rtk.pos" 2>/dev/null
  "$canyon" solve --mode rtk-ins --dataset "$d" "${set_args[@]}" --out "$d/ins.pos" 2>/dev/null
  read -r rf rw rr < <(score --truth "$d/truth.csv" --solution "$d/rtk.pos" --lever-arm "$lever")
  read -r if_ iw ir < <(score --truth "$d/truth.csv" --solution "$d/ins.pos")
  echo "| $s | $rf | $rw | $rr | $if_ | $iw | $ir |" | tee -a "$out/rows"
  rm -rf "$d"
done
# The mean of per-seed wrong-fix rates weighs a seed with two fixes like one with two hundred;
# the pooled row counts wrong fixes over all fixed epochs (every seed has the same epoch count).
# A seed without fixes has no wrong-fix rate ("-"): the mean of that column skips it.
awk -F'|' '{for (i = 3; i <= 8; ++i) if ($i !~ /^ *- *$/) { m[i] += $i; c[i]++ }
            rw += $3 * $4; iw += $6 * $7}
  END {printf "| mean |"; for (i = 3; i <= 8; ++i) printf(c[i] ? " %.2f |" : " - |", c[i] ? m[i] / c[i] : 0); print "";
       printf "| pooled | | %.2f | | | %.2f | |\n", (m[3] > 0 ? rw / m[3] : 0), (m[6] > 0 ? iw / m[6] : 0)}' "$out/rows"
# Issue 5 asks for a 3D RMS 40 % lower. How sure is the mean reduction, 1 - mean(rtk-ins) /
# mean(rtk), given that each seed is a draw? Resampling the seeds (pairs of rtk and rtk-ins rows)
# 5000 times gives a 90 % interval and the share of resamples at 40 % or more.
python3 - "$out/rows" <<'PY'
import random, sys
rows = [line.split("|") for line in open(sys.argv[1])]
r = [float(c[4]) for c in rows]
i = [float(c[7]) for c in rows]
n, rng = len(r), random.Random(1)
red = []
for _ in range(5000):
    idx = [rng.randrange(n) for _ in range(n)]
    red.append(1 - sum(i[k] for k in idx) / sum(r[k] for k in idx))
red.sort()
print(f"\n3D RMS of rtk-ins {100 * (1 - sum(i) / sum(r)):.1f} % below rtk over {n} seeds; 90 % interval over "
      f"resampled seeds {100 * red[250]:.1f} to {100 * red[4749]:.1f} %; "
      f"{100 * sum(x >= 0.4 for x in red) / len(red):.0f} % of the resamples reach 40 %")
PY
