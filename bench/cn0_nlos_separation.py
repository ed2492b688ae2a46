#!/usr/bin/env python3
"""How well a C/N0 deficit tells NLOS from LOS in simulated data (a diagnostic, not a method).

For each tracked rover signal in gnss/sky.csv (the first band of each satellite: sky.csv's C/N0)
it computes the deficit below a LOS C/N0 template that is learned online, as the estimator
learns its own (gnss/cn0_template.h: zenith-normalised C/N0 cn0 + k (1 - sin el)^2, histogram of
0.25 dB bins, its `quantile`, unknown before 20 samples), and reports the share of LOS and of
NLOS signals beyond 2, 3, 4 and 6 dB. Three templates:

  system  one histogram per system (the estimator's);
  pooled  one histogram for all systems (right where the systems' first signals share a zenith
          C/N0, as in the simulator; a real receiver's systems differ by a few dB);
  base    the deficit from the base station's C/N0 of the same satellite and epoch (base.obs,
          RINEX S1C/S2I...), minus the `quantile` of rover - base learned over all signals.

    bench/cn0_nlos_separation.py DATASET [DATASET ...] [--until S] [--quantile Q]

docs/rtk_ins.md ("Session 12") has the figures it gave.
"""
import argparse
import collections
import math
import os

BIN_DB = 0.25
BINS = 400
MIN_SAMPLES = 20
ROLLOFF_DB = 15.0
THRESHOLDS_DB = (2, 3, 4, 6)


class Histogram:
    """The estimator's zenith histogram: the quantile's bin centre, NaN before MIN_SAMPLES."""

    def __init__(self, quantile):
        self.q = quantile
        self.count = [0] * BINS
        self.total = 0
        self.cached = None

    def add(self, value):
        self.count[min(max(int(value / BIN_DB), 0), BINS - 1)] += 1
        self.total += 1
        self.cached = None

    def level(self):
        if self.total < MIN_SAMPLES:
            return math.nan
        if self.cached is None:
            target, seen = max(math.ceil(self.q * self.total), 1), 0
            for b, c in enumerate(self.count):
                seen += c
                if seen >= target:
                    break
            self.cached = (b + 0.5) * BIN_DB
        return self.cached


def rolloff(el_rad):
    x = 1.0 - math.sin(min(max(el_rad, 0.0), math.pi / 2))
    return ROLLOFF_DB * x * x


def base_cn0(path):
    """(GPS seconds of day x 10, satellite) -> C/N0 of the first S observable of its system."""
    s_index, out, tick = {}, {}, None
    with open(path) as f:
        header = True
        for line in f:
            if header:
                if line[60:79] == "SYS / # / OBS TYPES" and line[0] != " ":
                    types = line[7:60].split()
                    s_index[line[0]] = next((i for i, t in enumerate(types) if t[0] == "S"), None)
                header = "END OF HEADER" not in line
                continue
            if line.startswith(">"):
                f_ = line[1:].split()
                tick = round((int(f_[3]) * 3600 + int(f_[4]) * 60 + float(f_[5])) * 10)
                continue
            i = s_index.get(line[:1])
            if tick is None or i is None:
                continue
            field = line[3 + 16 * i: 3 + 16 * i + 14].strip()
            if field:
                out[(tick, line[:3])] = float(field)
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("datasets", nargs="+", help="canyon simulate output folders")
    ap.add_argument("--until", type=float, default=math.inf, help="s from the start (e.g. 12: the standstill)")
    ap.add_argument("--quantile", type=float, default=0.75, help="template quantile (the estimator's default)")
    args = ap.parse_args()

    beyond = collections.defaultdict(lambda: [0] * (len(THRESHOLDS_DB) + 1))  # (template, state)
    for d in args.datasets:
        base = base_cn0(os.path.join(d, "gnss", "base.obs"))
        per_system = collections.defaultdict(lambda: Histogram(args.quantile))
        pooled, rover_minus_base = Histogram(args.quantile), Histogram(args.quantile)
        t0 = None
        with open(os.path.join(d, "gnss", "sky.csv")) as f:
            for line in f:
                if line.startswith("#"):
                    continue
                c = line.rstrip("\n").split(",")
                ns, sat, el, state, tracked, cn0 = int(c[0]), c[1], math.radians(float(c[2])), c[4], c[5], float(c[6])
                t0 = ns if t0 is None else t0
                if (ns - t0) * 1e-9 > args.until:
                    break
                if tracked != "1" or state == "blocked":
                    continue
                z = cn0 + rolloff(el)
                per_system[sat[0]].add(z)
                pooled.add(z)
                deficits = {"system": per_system[sat[0]].level() - z, "pooled": pooled.level() - z}
                # sky.csv stamps GPS time in ns since 1980-01-06; RINEX epochs are GPS time of day.
                b = base.get((round((ns * 1e-9 % 86400) * 10), sat))
                if b is not None:
                    rover_minus_base.add(cn0 - b + 50.0)  # offset keeps the histogram's range positive
                    deficits["base"] = rover_minus_base.level() - 50.0 - (cn0 - b)
                for name, dv in deficits.items():
                    if math.isnan(dv):
                        continue
                    row = beyond[(name, state)]
                    row[0] += 1
                    for k, th in enumerate(THRESHOLDS_DB):
                        row[k + 1] += dv > th
    print("template  state  signals  " + "  ".join(f">{t} dB" for t in THRESHOLDS_DB))
    for name in ("system", "pooled", "base"):
        for state in ("LOS", "NLOS"):
            row = beyond[(name, state)]
            if row[0]:
                print(f"{name:8}  {state:5}  {row[0]:7d}  " + "  ".join(f"{100 * n / row[0]:5.1f}%" for n in row[1:]))


if __name__ == "__main__":
    main()
