"""The READMEs' Python examples (this crate's, and the main README's), run as they are written."""

from __future__ import annotations

import json
import re
from pathlib import Path
from typing import List, Tuple

import pytest

from conftest import FIELDS, REPO

README = REPO / "crates" / "agri-py" / "README.md"
READMES = [README] + [p for p in [REPO / "README.md"] if p.is_file()]


def python_blocks(text: str) -> List[str]:
    return re.findall(r"```python\n(.*?)```", text, flags=re.S)


def examples() -> List[Tuple[str, int, str]]:
    return [(p.relative_to(REPO).as_posix(), i, code) for p in READMES for i, code in enumerate(python_blocks(p.read_text()))]


def test_readme_has_examples() -> None:
    blocks = python_blocks(README.read_text())
    assert len(blocks) >= 2
    assert len(blocks[0].strip().splitlines()) <= 5, "the first example is the five-line one"


@pytest.mark.parametrize("where,i,code", examples(), ids=lambda v: str(v) if not isinstance(v, str) or "\n" not in v else "")
def test_readme_example_runs(where: str, i: int, code: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    (tmp_path / "fields").symlink_to(FIELDS)
    monkeypatch.chdir(tmp_path)
    exec(compile(code, f"{where} example {i}", "exec"), {"__name__": "__readme__"})
    if "mission.plan" in code:
        assert (tmp_path / "mission.plan").read_text().startswith("{")
    if "gpd.read_file" in code:
        # The GeoPandas session ends in mission files, one per sortie, and the plan for QGIS.
        missions = sorted(tmp_path.glob("parcel*_s*.plan"))
        assert len(missions) >= 2 and all(json.loads(m.read_text())["fileType"] == "Plan" for m in missions)
        assert json.loads((tmp_path / "parcel0_plan.geojson").read_text())["type"] == "FeatureCollection"
