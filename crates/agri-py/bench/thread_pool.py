"""Thread-pool benchmark: planning many fields scales with the cores, because the GIL is released.

Plans the same batch of fields with a ThreadPoolExecutor of 1, 2, ... threads and prints, for
each thread count: the wall time, plans per second, the speed-up over one thread, the process's
CPU time over the wall time (how many cores were busy), and the mean number of plans in flight
(sum of the calls' durations over the wall time). With the GIL held, CPU/wall and in-flight would
stay at 1.0 whatever the number of threads; the speed-up reaches the number of cores only on an
otherwise idle machine.

Usage: python crates/agri-py/bench/thread_pool.py [--threads 1,2,4] [--repeat 2] [--fields GLOB]
"""

from __future__ import annotations

import argparse
import glob
import json
import os
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
from typing import Dict, List

import agriplan

REPO = Path(__file__).resolve().parents[3]
#: Fields of the sample set that plan in well under a second each (the largest are left out so
#: that one long field does not leave the other threads idle at the end of the batch).
DEFAULT_GLOB = str(REPO / "fields" / "*.geojson")
MAX_BYTES = 40_000


def batch(pattern: str, repeat: int) -> List[str]:
    files = sorted(f for f in glob.glob(pattern) if os.path.getsize(f) <= MAX_BYTES)
    return files * repeat


def timed_plan(f: str) -> float:
    t0 = time.perf_counter()
    agriplan.plan(f, width=5.0)
    return time.perf_counter() - t0


def run(files: List[str], threads: int) -> Dict[str, float]:
    c0, t0 = time.process_time(), time.perf_counter()
    with ThreadPoolExecutor(max_workers=threads) as ex:
        durations = list(ex.map(timed_plan, files))
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    return {"threads": threads, "seconds": wall, "fields_per_s": len(files) / wall, "cpu_per_wall": cpu / wall,
            "in_flight": sum(durations) / wall}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--threads", default=f"1,2,{2 * (os.cpu_count() or 1)}", help="thread counts, comma separated")
    ap.add_argument("--repeat", type=int, default=2, help="times each field is in the batch")
    ap.add_argument("--fields", default=DEFAULT_GLOB, help="glob of field files")
    ap.add_argument("--json", action="store_true", help="print the results as JSON")
    a = ap.parse_args()
    files = batch(a.fields, a.repeat)
    if not files:
        raise SystemExit(f"no fields match {a.fields}")
    run(files[: min(4, len(files))], 1)  # warm up: page in the library, fonts, caches
    rows: List[Dict[str, float]] = []
    for n in (int(x) for x in a.threads.split(",")):
        r = run(files, n)
        r["speedup"] = rows[0]["seconds"] / r["seconds"] if rows else 1.0
        rows.append(r)
    if a.json:
        print(json.dumps({"cpu_count": os.cpu_count(), "fields": len(files), "rows": rows}))
        return
    print(f"{len(files)} plans ({len(files) // a.repeat} fields x {a.repeat}), width 5 m, {os.cpu_count()} cores")
    print(f"{'threads':>7} {'wall s':>8} {'plans/s':>8} {'speed-up':>8} {'CPU/wall':>8} {'in flight':>9}")
    for r in rows:
        print(
            f"{r['threads']:>7.0f} {r['seconds']:>8.2f} {r['fields_per_s']:>8.1f} {r['speedup']:>8.2f}"
            f" {r['cpu_per_wall']:>8.2f} {r['in_flight']:>9.2f}"
        )


if __name__ == "__main__":
    main()
