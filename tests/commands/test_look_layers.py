"""`heapseg look` reports how many object layers deep the heap is (the truth's longest support chain)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from heapseg.cli import main

ROOT = Path(__file__).resolve().parents[2]


@pytest.mark.parametrize(("scene", "layers"), [("flat-over-box", 2), ("ambiguous", 1), ("families/paper", 5)])
def test_look_reports_the_layers(scene: str, layers: int, capsys: pytest.CaptureFixture[str]) -> None:
    path = str(ROOT / "scenes" / f"{scene}.yaml")
    assert main(["look", path, "--seed", "0", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["truth"]["layers"] == layers
    assert main(["look", path, "--seed", "0"]) == 0
    assert f"{layers} layers" in capsys.readouterr().out
