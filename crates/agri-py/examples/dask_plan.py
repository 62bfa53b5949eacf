"""Plan a folder of fields on a Dask cluster with agriplan: one task per field.

    python dask_plan.py FIELDS_DIR [-o OUT_DIR] [--scheduler tcp://HOST:8786] [--width 5]

Without ``--scheduler`` a local cluster is started (one worker process per core); with it the
fields go to an existing cluster, whose workers need ``agriplan`` installed. The field files are
read here and sent to the workers as GeoJSON text, and the plans come back as GeoJSON text, so
the workers need no shared file system. A field that cannot be planned gives an error row; the
others go on. Prints one line per field and writes ``OUT_DIR/<name>.plan.geojson`` for each
field planned.

Needs ``pip install agriplan "dask[distributed]"``.
"""

import argparse
import json
import os
import pathlib
import sys


def plan_text(name, text, width=5.0, **options):
    """Plans one field (GeoJSON text) on a worker.

    Returns ``(row, plan_geojson_text)``: the row holds the figures (``ok`` True) or the error's
    type and message (``ok`` False, plan None). Never raises for a bad field.
    """
    import agriplan

    row = {"field": name, "pid": os.getpid()}
    try:
        p = agriplan.plan(text, width=width, **options)
    except Exception as e:  # the documented errors are agriplan.AgriError subclasses
        row.update(ok=False, error_type=type(e).__name__, error=str(e))
        return row, None
    row.update(
        ok=True,
        coverage_pct=p.coverage_pct,
        n_swaths=p.n_swaths,
        path_length_m=p.path_length_m,
        est_time_s=p.est_time_s,
        plan_ms=p.plan_ms,
    )
    doc = p.to_geojson()
    return row, doc if isinstance(doc, str) else json.dumps(doc)


def plan_folder(client, folder, out_dir=None, width=5.0, **options):
    """Plans every ``*.geojson`` field of ``folder`` on the cluster of ``client``.

    Returns the rows in file-name order; with ``out_dir``, writes each plan there as
    ``<name>.plan.geojson`` (through a temporary file, so a file there is always whole). Each plan
    is written as soon as its task finishes and then let go, here and on the cluster: only the
    plans not yet written are held in memory, never the whole folder's.
    """
    from distributed import as_completed

    paths = sorted(p for p in pathlib.Path(folder).glob("*.geojson") if not p.name.endswith(".plan.geojson"))
    texts = [p.read_text(encoding="utf-8", errors="replace") for p in paths]
    futures = client.map(plan_text, [p.name for p in paths], texts, width=width, pure=False, **options)
    del texts
    index = {f.key: i for i, f in enumerate(futures)}
    out = None
    if out_dir is not None:
        out = pathlib.Path(out_dir)
        out.mkdir(parents=True, exist_ok=True)
    rows = [None] * len(paths)
    for future, (row, doc) in as_completed(futures, with_results=True):
        i = index[future.key]
        rows[i] = row
        if out is not None and doc is not None:
            target = out / (paths[i].name[: -len(".geojson")] + ".plan.geojson")
            # A name of this process's own, so that two runs into one folder never collide.
            tmp = target.with_name(f".{target.name}.{os.getpid()}.tmp")
            tmp.write_text(doc, encoding="utf-8")
            os.replace(tmp, target)
        future.release()
    return rows


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("folder")
    ap.add_argument("-o", "--out", help="folder for the plans")
    ap.add_argument("--scheduler", help="address of an existing Dask scheduler")
    ap.add_argument("--width", type=float, default=5.0, help="spray width, m")
    a = ap.parse_args(argv)
    from distributed import Client, LocalCluster

    cluster = None if a.scheduler else LocalCluster(threads_per_worker=1, dashboard_address=None)
    try:
        with Client(a.scheduler or cluster) as client:
            rows = plan_folder(client, a.folder, a.out, width=a.width)
    finally:
        if cluster is not None:
            cluster.close()
    for r in rows:
        if r["ok"]:
            print(f"ok {r['field']}: coverage {r['coverage_pct']:.2f} %, path {r['path_length_m'] / 1e3:.2f} km")
        else:
            print(f"error {r['field']}: {r['error_type']}: {r['error']}")
    failed = sum(not r["ok"] for r in rows)
    print(f"summary: {len(rows)} fields, {len(rows) - failed} ok, {failed} failed")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
