#!/usr/bin/env python3
"""Mission items, fences and coverage from the mission files, on every public field.

  scripts/mission-table.py [--cli target/release/agri-cli] [--write]

For each field in fields/ and each mode (default options; sorties with a 20 L tank, 20 L/ha and
12 min; three aircraft) it plans with `agri-cli plan --mission` twice: "before" with every
waypoint and no item budget (`--path-tolerance 0 --autopilot generic`, the files as they were
written before the autopilot profile), "after" with the defaults (ArduPilot's budget). It reads
the files back with `agri-cli check FIELD --mission FILES --json` (the files alone), and prints
a table: items per file (median, worst, files over ArduPilot's 717), fence vertices (largest
polygon, whole fence), and the coverage rebuilt from the files against the plan's. "Before"
fences are the field's own rings, which the old writer used as they were. A sortie plan whose
refill point is out of reach (exit 3) is planned again with `--refill edge`. With --write the
table goes into docs/results.md between <!-- BEGIN missions --> and <!-- END missions -->.
Standard library only.
"""
import argparse
import json
import pathlib
import statistics
import subprocess
import sys
import tempfile

REPO = pathlib.Path(__file__).resolve().parent.parent
MODES = {
    "default": [],
    "sorties 20 L, 12 min": ["--tank-l", "20", "--rate-l-ha", "20", "--endurance-min", "12"],
    "3 aircraft": ["--vehicles", "3"],
}
BEFORE = ["--path-tolerance", "0", "--autopilot", "generic"]
ARDUPILOT_ITEMS = 717


def plan(cli, field, opts, d):
    """Plans `field` into folder `d`; returns (summary, mission files) or None when refused."""
    d.mkdir(parents=True, exist_ok=True)
    cmd = [cli, "plan", "--width", "5", str(field), "-o", str(d / "p.geojson"), "--mission", str(d / "m.plan"), "--json"]
    r = subprocess.run(cmd + opts, capture_output=True, text=True)
    if r.returncode == 3 and "--tank-l" in opts:
        r = subprocess.run(cmd + opts + ["--refill", "edge"], capture_output=True, text=True)
    if r.returncode != 0:
        return None
    summary = json.loads(r.stdout)
    return summary, sorted(d.glob("m*.plan"))


def mission_check(cli, field, files):
    r = subprocess.run([cli, "check", str(field), "--mission", *map(str, files), "--width", "5", "--json"],
                       capture_output=True, text=True)
    return json.loads(r.stdout)


def ring_vertices(field):
    """Vertices of each ring of the field file (the old fence), without the closing vertex."""
    doc = json.loads(field.read_text())
    feats = doc.get("features", [doc])
    out = []
    for f in feats:
        g = f.get("geometry") or {}
        polys = [g["coordinates"]] if g.get("type") == "Polygon" else g.get("coordinates", []) if g.get("type") == "MultiPolygon" else []
        for p in polys:
            out.extend(len(r) - 1 for r in p)
    return out


def med_max(v):
    return (statistics.median(v), max(v)) if v else (0, 0)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--cli", default=str(REPO / "target/release/agri-cli"))
    ap.add_argument("--write", action="store_true")
    a = ap.parse_args()
    fields = sorted((REPO / "fields").glob("*.geojson"))
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        tmp = pathlib.Path(tmp)
        for m, (mode, opts) in enumerate(MODES.items()):
            items_b, items_a, poly_b, all_b, poly_a, all_a, cov_m, dcov = [], [], [], [], [], [], [], []
            refused = []
            for f in fields:
                rings = ring_vertices(f)
                before = plan(a.cli, f, opts + BEFORE, tmp / str(m) / "b" / f.stem)
                after = plan(a.cli, f, opts, tmp / str(m) / "a" / f.stem)
                if before is None or after is None:
                    refused.append(f.stem)
                    continue
                rb = mission_check(a.cli, f, before[1])
                ra = mission_check(a.cli, f, after[1])
                items_b += [x["items"] for x in rb["files"]]
                items_a += [x["items"] for x in ra["files"]]
                poly_b.append(max(rings))
                all_b.append(sum(rings))
                poly_a.append(max(max(x["fence_polygon_vertices"] or [0]) for x in ra["files"]))
                all_a.append(max(x["fence_vertices"] for x in ra["files"]))
                cov_m.append(ra["coverage_pct"])
                dcov.append(abs(ra["coverage_pct"] - after[0]["coverage_pct"]))
            over_b = sum(n > ARDUPILOT_ITEMS for n in items_b)
            over_a = sum(n > ARDUPILOT_ITEMS for n in items_a)
            rows.append((mode, len(items_b), med_max(items_b), over_b, len(items_a), med_max(items_a), over_a,
                         med_max(poly_b), med_max(all_b), med_max(poly_a), med_max(all_a),
                         statistics.median(cov_m), min(cov_m), max(dcov), refused))
            print(f"{mode}: done", file=sys.stderr)
    out = ["| mode | files before | items median / worst before | over 717 before | files after | items median / worst after | over 717 after | fence largest polygon before → after (median / worst) | whole fence before → after (median / worst) | coverage from the files median / least % | most Δ against the plan, points |",
           "|---|---|---|---|---|---|---|---|---|---|---|"]
    for (mode, nb, ib, ob, na, ia, oa, pb, ab, pa, aa, cm, cl, dc, refused) in rows:
        out.append(f"| {mode} | {nb} | {ib[0]:g} / {ib[1]} | {ob} | {na} | {ia[0]:g} / {ia[1]} | {oa} | {pb[0]:g} / {pb[1]} → {pa[0]:g} / {pa[1]} | {ab[0]:g} / {ab[1]} → {aa[0]:g} / {aa[1]} | {cm:.3f} / {cl:.3f} | {dc:.4f} |")
        if refused:
            out.append(f"| | refused in this mode: {', '.join(refused)} | | | | | | | | | |")
    table = "\n".join(out)
    print(table)
    if a.write:
        doc = REPO / "docs/results.md"
        text = doc.read_text()
        block = f"<!-- BEGIN missions -->\n`scripts/mission-table.py`\n\n{table}\n<!-- END missions -->"
        if "<!-- BEGIN missions -->" in text:
            head, rest = text.split("<!-- BEGIN missions -->", 1)
            tail = rest.split("<!-- END missions -->", 1)[1]
            text = head + block + tail
        else:
            text += "\n## Mission files\n\nItems per mission file, fences and the coverage rebuilt from the files alone, on every\npublic field (width 5 m).\n\n" + block + "\n"
        doc.write_text(text)


if __name__ == "__main__":
    main()
