#!/usr/bin/env python3
"""Oracle NLOS exclusion for a simulated data set (a diagnostic, not a method).

Writes a copy of a `canyon simulate` folder whose rover RINEX keeps, at each epoch, only the
satellites that gnss/sky.csv labels LOS. Everything else is symlinked. With --after S the rover
keeps every satellite for the first S seconds (e.g. the standstill at the start).

    bench/los_only_dataset.py SRC DST [--after S]
    canyon solve --mode rtk --dataset DST --out DST/rtk.pos

docs/rtk_ins.md ("What NLOS costs") has the figures it gave.
"""
import argparse
import collections
import csv
import datetime
import os


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("src")
    ap.add_argument("dst")
    ap.add_argument("--after", type=float, default=0.0, help="s from the start before NLOS is removed")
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
    with open(os.path.join(src, "gnss", "sky.csv")) as fh:
        for r in csv.reader(fh):
            if r and not r[0].startswith("#") and r[4] == "LOS":
                los[int(r[0])].add(r[1])
    if not los:
        raise SystemExit("no LOS rows in sky.csv")
    stamps = sorted(los)
    t0_sky = stamps[0]
    step = min(b - a for a, b in zip(stamps, stamps[1:])) if len(stamps) > 1 else 1
    with open(os.path.join(src, "gnss", "rover.obs")) as fh:
        lines = fh.read().split("\n")
    out = open(os.path.join(dst, "gnss", "rover.obs"), "w")
    i = 0
    while i < len(lines) and not lines[i].startswith("> "):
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
        keep = sats if t - t0 < a.after else [s for s in sats if s[:3] in los.get(key, set())]
        out.write(h[:32] + "%3d" % len(keep) + h[35:] + "\n")
        for s in keep:
            out.write(s + "\n")
        i += 1 + n
    out.close()


if __name__ == "__main__":
    main()
