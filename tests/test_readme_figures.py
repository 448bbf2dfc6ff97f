"""The README's numbers come from the committed outputs under docs/: every generated block agrees
with its source (``docs/readme_figures.py --check``), and a changed source changes the block."""

from __future__ import annotations

import importlib.util
import json
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
spec = importlib.util.spec_from_file_location("readme_figures", REPO / "docs" / "readme_figures.py")
figures = importlib.util.module_from_spec(spec)
sys.modules["readme_figures"] = figures
spec.loader.exec_module(figures)


def test_every_generated_block_agrees_with_docs(capsys):
    assert figures.main(["--check"]) == 0, capsys.readouterr().err
    found = {m.group(2) for m in figures.BLOCK.finditer((REPO / "README.md").read_text())}
    assert found == set(figures.GENERATORS)


def test_a_changed_source_makes_its_block_stale(monkeypatch):
    text = (REPO / "README.md").read_text()
    assert figures.render(text)[1] == []
    real = figures._load_json

    def altered(path: Path) -> dict:
        doc = real(path)
        if path.name == "summary.json":
            doc = {**doc, "interventions": doc["interventions"] + 1}
        return doc

    monkeypatch.setattr(figures, "_load_json", altered)
    assert figures.render(text)[1] == ["default-run"]


def test_the_default_runs_figures_are_those_of_the_current_code():
    """docs/default/summary.json is the golden default run (tests/golden/summaries.json)."""
    docs = json.loads((REPO / "docs" / "default" / "summary.json").read_text())
    golden = json.loads((REPO / "tests" / "golden" / "summaries.json").read_text())["onramp"]["summary"]
    for key, value in docs.items():
        if key in golden:
            assert (
                golden[key] == pytest.approx(value, rel=1e-12)
                if isinstance(value, float)
                else golden[key] == value
            ), key
