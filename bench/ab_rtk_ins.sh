#!/usr/bin/env bash
# Real-time factor of two builds of bench_rtk_ins, run in turn on the same data and core, so that
# a slow or shared host shows in both (absolute figures on the 2-core machines vary by up to 2x
# from run to run; the interleaved minima and medians do not).
#
#   bench/ab_rtk_ins.sh BASE_BUILD NEW_BUILD [RUNS] [DIR]   (defaults: 5 runs each; DIR: simulated
#                                                           60 s urban canyon, seed 1, kept in /tmp)
# Build the base once, e.g.  git worktree add /tmp/base REV && cmake -S /tmp/base -B /tmp/base/build
#   -G Ninja -DCMAKE_BUILD_TYPE=Release && ninja -C /tmp/base/build bench/bench_rtk_ins
set -euo pipefail
base=$1/bench/bench_rtk_ins
new=$2/bench/bench_rtk_ins
runs=${3:-5}
dir=${4:-/tmp/bench_rtk_ins_uc}
for b in "$base" "$new"; do [ -x "$b" ] || { echo "not built: $b" >&2; exit 2; }; done
[ -d "$dir" ] || "$new" --keep >/dev/null   # simulates into /tmp/bench_rtk_ins_uc
out=$(mktemp)
trap 'rm -f "$out"' EXIT
for ((i = 0; i < runs; ++i)); do
  for tag in base new; do
    bin=$base; [ $tag = new ] && bin=$new
    taskset -c 0 "$bin" "$dir" | awk -v t=$tag '{for (i = 1; i < NF; ++i) if ($i == "factor") print t, $1, $(i + 1)}' >> "$out"
  done
done
# one line per build and mode: runs, min, median, max of the real-time factor
sort -k1,1 -k2,2 "$out" | awk '
  function flush() { if (n) { m = (n % 2) ? v[(n + 1) / 2] : (v[n / 2] + v[n / 2 + 1]) / 2;
                              printf "%-4s %-8s runs %d  min %.1fx  median %.1fx  max %.1fx\n", k1, k2, n, v[1], m, v[n] } }
  { x = $3 + 0; if ($1 != k1 || $2 != k2) { flush(); k1 = $1; k2 = $2; n = 0 } v[++n] = x;
    for (j = n; j > 1 && v[j - 1] > v[j]; --j) { t = v[j]; v[j] = v[j - 1]; v[j - 1] = t } }
  END { flush() }'
