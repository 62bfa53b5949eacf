#!/usr/bin/env python3
"""Compares two plan GeoJSONs: the same structure, words and path, every number equal within a
relative tolerance (default 1e-8). Plans made on two architectures differ in the last bits of a
few summary figures (the system's libm), never in the path. Exit 0 when they agree, 1 otherwise,
listing the differences.

Usage: scripts/same-plan.py A.geojson B.geojson [--rel 1e-8]
"""

import json
import math
import sys


def differences(a, b, path="", rel=1e-8):
    if isinstance(a, dict) and isinstance(b, dict):
        if a.keys() != b.keys():
            yield path, sorted(a.keys() ^ b.keys()), "keys differ"
            return
        for k in a:
            yield from differences(a[k], b[k], f"{path}.{k}", rel)
    elif isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            yield path, len(a), len(b)
            return
        for i, (x, y) in enumerate(zip(a, b)):
            yield from differences(x, y, f"{path}[{i}]", rel)
    elif isinstance(a, (int, float)) and isinstance(b, (int, float)) and not isinstance(a, bool):
        if not math.isclose(a, b, rel_tol=rel, abs_tol=0.0):
            yield path, a, b
    elif a != b:
        yield path, a, b


def main() -> int:
    args = sys.argv[1:]
    rel = 1e-8
    if "--rel" in args:
        i = args.index("--rel")
        rel = float(args[i + 1])
        del args[i : i + 2]
    if len(args) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    with open(args[0]) as fa, open(args[1]) as fb:
        a, b = json.load(fa), json.load(fb)
    found = list(differences(a, b, rel=rel))
    for d in found[:20]:
        print("differs:", *d, file=sys.stderr)
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main())
