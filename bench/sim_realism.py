#!/usr/bin/env python3
"""Realism statistics of a simulated dataset: per-epoch satellite counts (tracked, LOS, NLOS)
from gnss/sky.csv, GDOP from a canyon SPP solution (.csv), moving-object image share from
labels/, and an optional plot. Used by bench/sim_realism.sh; figures go to docs/simulator.md.

  sim_realism.py DATASET SPP_CSV [PLOT.png]
"""
import csv
import glob
import json
import os
import statistics
import sys
from collections import defaultdict


def sky_counts(path):
    tracked, los, nlos = defaultdict(int), defaultdict(int), defaultdict(int)
    states = defaultdict(int)
    mp = []
    with open(path) as f:
        for row in csv.DictReader(f):
            t = int(row["#timestamp [ns]"])
            states[row["state"]] += 1
            tracked.setdefault(t, 0)
            if row["tracked"] == "1":
                tracked[t] += 1
                if row["state"] == "LOS":
                    los[t] += 1
                    mp.append(float(row["multipath_m"]))
                elif row["state"] == "NLOS":
                    nlos[t] += 1
    times = sorted(tracked)
    return times, [tracked[t] for t in times], [los[t] for t in times], [nlos[t] for t in times], states, mp


def gdops(path):
    out = {}
    with open(path) as f:
        for row in csv.DictReader(f):
            out[int(row["gps_time_ns"])] = float(row["gdop"])
    return out


def moving_share(dataset):
    """Mean and max share of image pixels on moving objects, from the label files if they give it."""
    shares = []
    for p in sorted(glob.glob(os.path.join(dataset, "labels", "*.json")))[:2000]:
        try:
            d = json.load(open(p))
        except (OSError, ValueError):
            continue
        if isinstance(d, dict) and "moving_pixel_share" in d:
            shares.append(float(d["moving_pixel_share"]))
    return shares


def main():
    dataset, spp_csv = sys.argv[1], sys.argv[2]
    plot = sys.argv[3] if len(sys.argv) > 3 else None
    times, tr, los, nlos, states, mp = sky_counts(os.path.join(dataset, "gnss", "sky.csv"))
    g = gdops(spp_csv)
    gd = list(g.values())
    n = sum(states.values())
    rms_mp = (sum(v * v for v in mp) / len(mp)) ** 0.5 if mp else float("nan")
    stats = {
        "epochs": len(times),
        "tracked_mean": statistics.mean(tr), "tracked_min": min(tr),
        "los_mean": statistics.mean(los), "los_min": min(los),
        "epochs_tracked_below_5_pct": 100.0 * sum(1 for v in tr if v < 5) / len(tr),
        "epochs_los_below_5_pct": 100.0 * sum(1 for v in los if v < 5) / len(los),
        "share_los_pct": 100.0 * states["LOS"] / n, "share_nlos_pct": 100.0 * states["NLOS"] / n,
        "share_blocked_pct": 100.0 * states["blocked"] / n,
        "nlos_share_of_tracked_pct": 100.0 * sum(nlos) / max(1, sum(tr)),
        "gdop_median": statistics.median(gd) if gd else float("nan"), "gdop_max": max(gd) if gd else float("nan"),
        "epochs_gdop_above_25_pct": 100.0 * sum(1 for v in gd if v > 25) / max(1, len(gd)),
        "los_code_multipath_rms_m": rms_mp,
    }
    print(json.dumps(stats, indent=1))
    if plot:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        t0 = times[0]
        ts = [(t - t0) * 1e-9 for t in times]
        fig, (a1, a2) = plt.subplots(2, 1, figsize=(9, 5.5), sharex=True)
        a1.plot(ts, tr, label="tracked", lw=0.8)
        a1.plot(ts, los, label="LOS", lw=0.8)
        a1.plot(ts, nlos, label="NLOS (reflection only)", lw=0.8)
        a1.axhline(5, color="k", ls=":", lw=0.8)
        a1.set_ylabel("satellites")
        a1.legend(loc="upper right", fontsize=8)
        gt = sorted(g)
        a2.semilogy([(t - t0) * 1e-9 for t in gt], [g[t] for t in gt], lw=0.8)
        a2.axhline(25, color="k", ls=":", lw=0.8)
        a2.set_ylabel("GDOP (SPP)")
        a2.set_xlabel("time since start [s]")
        fig.suptitle(os.path.basename(os.path.normpath(dataset)))
        fig.tight_layout()
        fig.savefig(plot, dpi=90)


if __name__ == "__main__":
    main()
