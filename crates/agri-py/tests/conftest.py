"""Shared fixtures: the repository's sample fields, the CLI binary, small fields, hypothesis profiles."""

from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
from pathlib import Path
from typing import Any, Dict, List, Optional, Sequence

import pytest
from hypothesis import HealthCheck, settings
from hypothesis.database import DirectoryBasedExampleDatabase

REPO = Path(__file__).resolve().parents[3]
FIELDS = REPO / "fields"
#: A small real field with holes (0.9 ha, 18 cells): fast enough for every test.
SMALL_FIELD = FIELDS / "fiboa_de_sh_maxholes_0p9ha.geojson"
#: A few small real fields of different kinds (plain, with a hole, MultiPolygon-free, ISOXML).
SAMPLE_FIELDS = [
    SMALL_FIELD,
    FIELDS / "fiboa_nl_near_0p2ha.geojson",
    FIELDS / "fiboa_at_withhole_4p0ha.geojson",
    FIELDS / "isoxml_js_lauingen_de.geojson",
    FIELDS / "f2c_test_2_cell_field1_us.geojson",
]

# The example database lives under target/, not in the source tree.
_DB = DirectoryBasedExampleDatabase(os.environ.get("HYPOTHESIS_DB", str(REPO / "target" / "python" / "hypothesis")))
_SLOW = [HealthCheck.too_slow]
settings.register_profile("default", max_examples=40, deadline=None, suppress_health_check=_SLOW, database=_DB)
settings.register_profile("ci", max_examples=25, deadline=None, suppress_health_check=_SLOW, database=_DB)
settings.load_profile("ci" if os.environ.get("CI") else "default")


def cli_path() -> Optional[Path]:
    """The agri-cli binary: $AGRI_CLI, else target/debug or target/release, else None."""
    env = os.environ.get("AGRI_CLI")
    if env:
        return Path(env)
    for prof in ("debug", "release"):
        p = REPO / "target" / prof / "agri-cli"
        if p.is_file():
            return p
    found = shutil.which("agri-cli")
    return Path(found) if found else None


@pytest.fixture(scope="session")
def cli() -> Path:
    p = cli_path()
    if p is None:
        pytest.skip("agri-cli is not built (cargo build -p agri-cli, or set AGRI_CLI)")
    return p


def run_cli(cli: Path, args: Sequence[str], cwd: Optional[Path] = None) -> subprocess.CompletedProcess[str]:
    return subprocess.run([str(cli), *args], capture_output=True, text=True, cwd=cwd, timeout=600)


#: A keyword as agriplan's errors name it (`width=`, `local=True`), where the CLI's say `--width`.
_KEYWORD = re.compile(r"(?<![\w.(\[])([a-z][a-z0-9_]*)=(?:True\b)?(?=[\s:,;)]|$)")


def cli_spelling(message: str) -> str:
    """An agriplan error message as the CLI words it: each keyword `some_option=` as
    `--some-option` (`local=True` as `--local`), the one way the two front ends' messages differ
    (crates/agri-py/src/errors.rs turns the core's CLI words into Python's)."""
    message = message.replace("agriplan.plan(autopilot=..., max_items=...)", "agri-cli plan --mission FILE")
    return _KEYWORD.sub(lambda m: "--" + m.group(1).replace("_", "-"), message)


def square(side: float = 100.0, x0: float = 0.0, y0: float = 0.0) -> List[List[float]]:
    return [[x0, y0], [x0 + side, y0], [x0 + side, y0 + side], [x0, y0 + side], [x0, y0]]


def local_field(rings: List[List[List[float]]], **props: Any) -> Dict[str, Any]:
    """A Feature in local metres."""
    return {"type": "Feature", "properties": {"crs": "local", **props}, "geometry": {"type": "Polygon", "coordinates": rings}}


@pytest.fixture
def rect_local() -> Dict[str, Any]:
    """A 120 m x 80 m rectangle in local metres."""
    return local_field([[[0, 0], [120, 0], [120, 80], [0, 80], [0, 0]]])


def load(path: Path) -> Any:
    return json.loads(path.read_text())
