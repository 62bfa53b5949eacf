#!/usr/bin/env python3
"""Writes the measured tables of the docs from the tests and examples that print them.

Each section below is one command (a release test with --nocapture, an example, a benchmark).
Its printed tables replace what stands between the section's marker comments in its document:

    <!-- BEGIN public_fields -->
    ... written by this script ...
    <!-- END public_fields -->

The prose around the markers is left as it is. A section whose command fails is not written
(its old table stays) and the script exits 1. The raw output of every command is kept in
$CARGO_TARGET_DIR/results/NAME.log (target/results/ by default).

The script also checks that every relative link in README.md and docs/*.md resolves (files and
#anchors) and that README.md is under 200 lines.

Usage:
    scripts/write-results.py                  # every section but the benchmarks, then the checks
    scripts/write-results.py public_fields    # only the named sections
    scripts/write-results.py --bench          # the benchmark sections too (slow, needs a quiet machine)
    scripts/write-results.py --reuse          # write from the kept logs, run nothing
    scripts/write-results.py --check          # only the link and length checks
    scripts/write-results.py --list           # the sections and their commands

Python 3.8 or later, standard library only.
"""

from __future__ import annotations

import argparse
import datetime
import os
import re
import subprocess
import sys
import time
from pathlib import Path
from typing import Dict, List, NamedTuple, Optional

REPO = Path(__file__).resolve().parent.parent
README_MAX_LINES = 200


class Section(NamedTuple):
    name: str
    doc: str  # document (relative to the repository) holding the markers
    cmd: List[str]
    bench: bool = False  # run only with --bench


def package_of(kind: str, target: str, holding: str = "") -> List[str]:
    """`-p NAME` for the package whose `tests/`, `examples/` or `benches/` holds the target (and
    in it the text `holding`, a test's name: two crates have a `tests/fleet.rs`), so the commands
    keep working when the tests move into a member crate of a virtual workspace; nothing when the
    root package holds it."""
    # The workspace-level tests, benches and examples (tests/, benches/, examples/ at the root)
    # are targets of the package in tests/Cargo.toml.
    top = REPO / kind / f"{target}.rs"
    suite = REPO / "tests" / "Cargo.toml"
    if top.is_file() and holding in top.read_text() and suite.is_file():
        m = re.search(r'^\[package\][^\[]*?^name\s*=\s*"([^"]+)"', suite.read_text(), re.M | re.S)
        if m:
            return ["-p", m.group(1)]
    for manifest in [REPO / "Cargo.toml"] + sorted(REPO.glob("crates/*/Cargo.toml")):
        src = next((f for f in [manifest.parent / kind / f"{target}.rs", manifest.parent / kind / target / "main.rs"]
                    if f.is_file()), None)
        if src and holding in src.read_text():
            m = re.search(r'^\[package\][^\[]*?^name\s*=\s*"([^"]+)"', manifest.read_text(), re.M | re.S)
            if manifest.parent == REPO and m:
                return []
            return ["-p", m.group(1)] if m else []
    return []


def test(target: str, *filters_and_args: str) -> List[str]:
    """A release test run printing its output; the last argument is the test's name."""
    pkg = package_of("tests", target, f"fn {filters_and_args[-1]}(")
    return ["cargo", "test", "--release", *pkg, "--test", target, "--", "--nocapture", *filters_and_args]


SECTIONS = [
    Section("public_fields", "docs/results.md",
            test("public_fields", "--exact", "every_public_field_is_covered_and_safe")),
    Section("compare", "docs/results.md",
            ["cargo", "run", "--release", *package_of("examples", "compare"), "--example", "compare"]),
    Section("sorties_refill_point", "docs/results.md",
            test("sorties", "--exact", "every_public_field_in_sorties")),
    Section("sorties_edge", "docs/results.md",
            test("sorties", "--exact", "every_public_field_in_sorties_refilled_along_the_edge")),
    Section("fleet_no_home", "docs/results.md",
            test("fleet", "--test-threads", "1", "--exact", "every_public_field_shared_by_two_to_four_aircraft")),
    Section("fleet_home", "docs/results.md",
            test("fleet", "--test-threads", "1", "--exact", "every_public_field_shared_from_one_home")),
    Section("fleet_sorties", "docs/results.md",
            test("fleet_sorties", "--exact", "fleets_in_sorties_finish_in_about_a_kth_of_one_aircrafts_time")),
    Section("route_order", "docs/results.md",
            test("route_order", "--exact", "every_public_field_at_each_route_effort")),
    Section("wind_fields", "docs/wind.md",
            test("wind_fields", "--exact", "every_public_field_in_four_winds")),
    Section("prescription_fields", "docs/prescriptions.md",
            test("prescription", "--exact", "every_public_field_with_a_generated_prescription")),
    Section("bench_fields", "docs/benchmarks.md",
            ["cargo", "bench", *package_of("benches", "fields"), "--bench", "fields"], bench=True),
    Section("bench_batch", "docs/benchmarks.md",
            ["cargo", "bench", "-p", "agri-cli", "--bench", "batch"], bench=True),
]

# What libtest and cargo print around a test's own output.
LIBTEST_PREFIX = re.compile(r"test \S+ \.\.\. ")
LIBTEST_LINE = re.compile(
    r"^(running \d+ tests?|test result: .*|test \S+ has been running for over \d+ seconds|successes:|failures:|"
    r"ok|FAILED|ignored|"
    r"Running .*|Finished .*|Compiling .*|Benchmarking .*|Gnuplot not found.*)$"
)


def log_dir() -> Path:
    target = Path(os.environ.get("CARGO_TARGET_DIR", REPO / "target"))
    if not target.is_absolute():
        target = REPO / target
    return target / "results"


def clean(stdout: str) -> str:
    """The command's own output: libtest's framing dropped, headings one level down (the
    document's section is the level above), runs of blank lines made one, a paragraph a line."""
    out: List[str] = []
    for raw in stdout.splitlines():
        line = LIBTEST_PREFIX.sub("", raw).rstrip()
        if LIBTEST_LINE.match(line.strip()):
            continue
        if line.startswith("#"):
            line = "#" + line
        is_table = line.startswith("|")
        # A line of prose is a paragraph of its own; a table keeps its rows together.
        if line and out and out[-1] and not (is_table and out[-1].startswith("|")):
            out.append("")
        if line or (out and out[-1]):
            out.append(line)
    while out and not out[-1]:
        out.pop()
    return "\n".join(out)


def git_state() -> str:
    def git(*args: str) -> str:
        r = subprocess.run(["git", *args], cwd=REPO, capture_output=True, text=True)
        return r.stdout.strip() if r.returncode == 0 else ""

    commit = git("rev-parse", "--short", "HEAD") or "unknown commit"
    # Only the sources count: the documents this script writes are changed while it runs.
    dirty = git("status", "--porcelain", "--", "crates", "tests", "examples", "benches", "src", "Cargo.toml")
    return commit + (" with uncommitted changes" if dirty else "")


def run(section: Section) -> Optional[str]:
    """Runs the section's command; returns its stdout, or None when it failed."""
    log = log_dir() / f"{section.name}.log"
    log.parent.mkdir(parents=True, exist_ok=True)
    print(f"== {section.name}: {' '.join(section.cmd)}", flush=True)
    started = time.monotonic()
    r = subprocess.run(section.cmd, cwd=REPO, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    elapsed = time.monotonic() - started
    log.write_text(r.stdout)
    (log.parent / f"{section.name}.stderr").write_text(r.stderr)
    (log.parent / f"{section.name}.meta").write_text(f"{git_state()}\n{datetime.date.today().isoformat()}\n")
    if r.returncode != 0:
        print(f"   failed (exit {r.returncode}) after {elapsed:.0f} s: not written; see {log} and its .stderr",
              file=sys.stderr)
        print("\n".join(r.stderr.splitlines()[-15:]), file=sys.stderr)
        return None
    print(f"   {elapsed:.0f} s", flush=True)
    return r.stdout


def block(section: Section, stdout: str, meta: str) -> str:
    commit, _, day = meta.partition("\n")
    head = f"Written by `scripts/write-results.py` from `{' '.join(section.cmd)}` (commit {commit}, {day.strip()})."
    return f"{head}\n\n{clean(stdout)}\n"


def write(section: Section, text: str) -> bool:
    doc = REPO / section.doc
    body = doc.read_text()
    begin, end = f"<!-- BEGIN {section.name} -->", f"<!-- END {section.name} -->"
    pat = re.compile(re.escape(begin) + r"\n.*?" + re.escape(end), re.S)
    if not pat.search(body):
        print(f"{section.doc}: no {begin} … {end} markers", file=sys.stderr)
        return False
    doc.write_text(pat.sub(lambda _: f"{begin}\n{text}{end}", body, count=1))
    print(f"   written into {section.doc}")
    return True


# ----- checks -----

LINK = re.compile(r"(?<!!)\[[^\]]*\]\(([^)\s]+)\)|!\[[^\]]*\]\(([^)\s]+)\)")


def anchors(text: str) -> set:
    """GitHub's heading anchors: lower case, punctuation dropped, spaces to hyphens, repeats numbered."""
    seen: Dict[str, int] = {}
    out = set()
    in_code = False
    for line in text.splitlines():
        if line.startswith("```"):
            in_code = not in_code
        m = None if in_code else re.match(r"^#{1,6}\s+(.*?)\s*#*\s*$", line)
        if not m:
            continue
        slug = re.sub(r"[^\w\- ]", "", m.group(1).strip().lower().replace("`", "")).replace(" ", "-")
        n = seen.get(slug, 0)
        seen[slug] = n + 1
        out.add(slug if n == 0 else f"{slug}-{n}")
    return out


def check_links() -> List[str]:
    problems = []
    docs = [REPO / "README.md"] + sorted((REPO / "docs").glob("*.md"))
    for doc in docs:
        text = doc.read_text()
        # Links inside code blocks are not links.
        prose = re.sub(r"```.*?```", "", text, flags=re.S)
        for m in LINK.finditer(prose):
            target = m.group(1) or m.group(2)
            if re.match(r"^[a-z][a-z0-9+.-]*:", target):  # http:, https:, mailto:
                continue
            path, _, frag = target.partition("#")
            dest = (doc.parent / path).resolve() if path else doc
            where = f"{doc.relative_to(REPO)}: ({target})"
            if not dest.exists():
                problems.append(f"{where}: no such file")
            elif frag and dest.suffix == ".md" and frag not in anchors(dest.read_text()):
                problems.append(f"{where}: no heading #{frag} in {dest.relative_to(REPO)}")
    n = len((REPO / "README.md").read_text().splitlines())
    if n >= README_MAX_LINES:
        problems.append(f"README.md: {n} lines, must stay under {README_MAX_LINES}")
    return problems


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("sections", nargs="*", help="sections to write (default: all but the benchmarks)")
    ap.add_argument("--bench", action="store_true", help="the benchmark sections too")
    ap.add_argument("--reuse", action="store_true", help="write from the kept logs, run nothing")
    ap.add_argument("--check", action="store_true", help="only check the links and README's length")
    ap.add_argument("--list", action="store_true", help="list the sections")
    a = ap.parse_args()
    if a.list:
        for s in SECTIONS:
            print(f"{s.name:22} {s.doc:20} {' '.join(s.cmd)}{'   (--bench)' if s.bench else ''}")
        return 0
    ok = True
    if not a.check:
        names = {s.name for s in SECTIONS}
        unknown = [n for n in a.sections if n not in names]
        if unknown:
            print(f"unknown sections {unknown}; --list lists them", file=sys.stderr)
            return 2
        chosen = [s for s in SECTIONS if (s.name in a.sections) or (not a.sections and (a.bench or not s.bench))]
        for s in chosen:
            log = log_dir() / f"{s.name}.log"
            if a.reuse:
                if not log.is_file():
                    print(f"{s.name}: no kept log {log}", file=sys.stderr)
                    ok = False
                    continue
                stdout: Optional[str] = log.read_text()
            else:
                stdout = run(s)
            if stdout is None:
                ok = False
                continue
            meta_file = log.parent / f"{s.name}.meta"
            meta = meta_file.read_text() if meta_file.is_file() else "unknown commit\n"
            ok &= write(s, block(s, stdout, meta))
    problems = check_links()
    for p in problems:
        print(p, file=sys.stderr)
    if not problems:
        print("links resolve; README.md under 200 lines")
    return 0 if ok and not problems else 1


if __name__ == "__main__":
    sys.exit(main())
