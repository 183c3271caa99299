#!/usr/bin/env python3
"""Compares two calibration.json files constant by constant: the difference against the
combined sigma (sqrt(s1^2 + s2^2)) of the two fits. Exit 1 if any differs by more than K sigma.
  scripts/compare-calibrations.py BEFORE/calibration.json AFTER/calibration.json [K]   (K default 3)"""
import json
import math
import sys


def flat(c):
    out = {}
    for group in ("C", "B", "A"):
        for axis, v in zip("xyz", c[group]):
            out[group + axis] = v
    for k in ("yx", "zy", "zx"):
        out["O" + k] = c["O"][k]
    return out


def main():
    if len(sys.argv) < 3:
        print(__doc__)
        return 2
    a, b = (json.load(open(p)) for p in sys.argv[1:3])
    k = float(sys.argv[3]) if len(sys.argv) > 3 else 3.0
    ca, cb, sa, sb = flat(a["constants"]), flat(b["constants"]), flat(a["sigma"]), flat(b["sigma"])
    worst = 0.0
    for name in ca:
        s = math.hypot(sa[name], sb[name])
        z = (cb[name] - ca[name]) / s if s > 0 else 0.0
        worst = max(worst, abs(z))
        print(f"{name:4s} {ca[name]: .6f} +- {sa[name]:.6f}   {cb[name]: .6f} +- {sb[name]:.6f}   {z:+.2f} sigma")
    print(f"largest difference {worst:.2f} combined sigma (limit {k:g})")
    return 0 if worst <= k else 1


if __name__ == "__main__":
    sys.exit(main())
