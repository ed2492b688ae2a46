#!/usr/bin/env python3
"""Oracle NLOS exclusion or correction for a simulated data set (a diagnostic, not a method).

Writes a copy of a `canyon simulate` folder whose rover RINEX keeps, at each epoch, only the
satellites that gnss/sky.csv labels LOS. Everything else is symlinked. With --after S the rover
keeps every satellite for the first S seconds (e.g. the standstill at the start).

With --correct code|phase|both every satellite is kept and sky.csv's NLOS excess path is
subtracted from the rover's code (m), carrier phase (excess / wavelength, cycles) or both: which
of the two observables' NLOS error costs what. The Doppler keeps its NLOS error.

    bench/los_only_dataset.py SRC DST [--after S] [--correct code|phase|both]
    canyon solve --mode rtk --dataset DST --out rtk.pos

Write solutions outside DST (or delete DST first): its other files are links into SRC.
docs/rtk_ins.md ("What NLOS costs", "Session 8") has the figures it gave.
"""
import argparse
import collections
import csv
import datetime
import os


# Carrier frequencies by system and RINEX band digit, Hz (GLONASS FDMA is not simulated here).
FREQ = {
    "G": {"1": 1575.42e6, "2": 1227.60e6, "5": 1176.45e6},
    "E": {"1": 1575.42e6, "5": 1176.45e6, "7": 1207.14e6, "8": 1191.795e6, "6": 1278.75e6},
    "C": {"1": 1575.42e6, "2": 1561.098e6, "5": 1176.45e6, "6": 1268.52e6, "7": 1207.14e6},
    "J": {"1": 1575.42e6, "2": 1227.60e6, "5": 1176.45e6, "6": 1278.75e6},
}
C_LIGHT = 299792458.0


def corrected(line, excess_m, types, what):
    """The RINEX 3 observation line with excess_m taken off its code and/or phase fields."""
    if excess_m == 0.0:
        return line
    sys_ = line[0]
    if sys_ not in FREQ:
        raise SystemExit("--correct: no carrier frequencies for system %s" % sys_)
    f = list(line.ljust(3 + 16 * len(types[sys_])))
    for j, ty in enumerate(types[sys_]):
        lo, hi = 3 + 16 * j, 3 + 16 * j + 14
        field = "".join(f[lo:hi])
        if not field.strip():
            continue
        if ty[0] == "C" and what in ("code", "both"):
            v = float(field) - excess_m
        elif ty[0] == "L" and what in ("phase", "both"):
            v = float(field) - excess_m * FREQ[sys_][ty[1]] / C_LIGHT
        else:
            continue
        f[lo:hi] = list("%14.3f" % v)
    return "".join(f).rstrip()


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("src")
    ap.add_argument("dst")
    ap.add_argument("--after", type=float, default=0.0, help="s from the start before NLOS is removed")
    ap.add_argument("--correct", choices=["code", "phase", "both"],
                    help="keep NLOS satellites, subtract their excess path from these observables")
    a = ap.parse_args()
    src, dst = os.path.abspath(a.src), os.path.abspath(a.dst)
    os.makedirs(os.path.join(dst, "gnss"), exist_ok=True)
    for f in os.listdir(src):
        p = os.path.join(dst, f)
        if f != "gnss" and not os.path.lexists(p):
            os.symlink(os.path.join(src, f), p)
    for f in os.listdir(os.path.join(src, "gnss")):
        p = os.path.join(dst, "gnss", f)
        if f != "rover.obs" and not os.path.lexists(p):
            os.symlink(os.path.join(src, "gnss", f), p)
    los = collections.defaultdict(set)
    excess = {}  # (stamp, sat) -> NLOS excess path, m
    with open(os.path.join(src, "gnss", "sky.csv")) as fh:
        for r in csv.reader(fh):
            if not r or r[0].startswith("#"):
                continue
            los[int(r[0])]  # every stamp, LOS or not
            if r[4] == "LOS":
                los[int(r[0])].add(r[1])
            elif r[4] == "NLOS" and float(r[8]) != 0.0:
                excess[(int(r[0]), r[1])] = float(r[8])
    if not any(los.values()):
        raise SystemExit("no LOS rows in sky.csv")
    stamps = sorted(los)
    t0_sky = stamps[0]
    step = min(b - a for a, b in zip(stamps, stamps[1:])) if len(stamps) > 1 else 1
    with open(os.path.join(src, "gnss", "rover.obs")) as fh:
        lines = fh.read().split("\n")
    out = open(os.path.join(dst, "gnss", "rover.obs"), "w")
    i = 0
    types = {}
    while i < len(lines) and not lines[i].startswith("> "):
        if "SYS / # / OBS TYPES" in lines[i]:
            types[lines[i][0]] = lines[i][7:58].split()
        out.write(lines[i] + "\n")
        i += 1
    t0 = None
    while i < len(lines) and lines[i].startswith("> "):
        h = lines[i]
        n = int(h[32:35])
        sats = lines[i + 1:i + 1 + n]
        y, mo, d, hh, mi = map(int, h[2:18].split())
        t = (datetime.datetime(y, mo, d, hh, mi) - datetime.datetime(2000, 1, 1)).total_seconds() + float(h[18:29])
        t0 = t if t0 is None else t0
        # sky.csv has its own time base (ns); both start at the first epoch, on the same grid
        key = t0_sky + int(round((t - t0) * 1e9 / step)) * step
        if a.correct:
            keep = sats if t - t0 < a.after else [corrected(s, excess.get((key, s[:3]), 0.0), types, a.correct) for s in sats]
        else:
            keep = sats if t - t0 < a.after else [s for s in sats if s[:3] in los.get(key, set())]
        out.write(h[:32] + "%3d" % len(keep) + h[35:] + "\n")
        for s in keep:
            out.write(s + "\n")
        i += 1 + n
    out.close()


if __name__ == "__main__":
    main()
