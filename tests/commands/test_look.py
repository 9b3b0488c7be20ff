"""`heapseg look`: the JSON contract, the expected state of every shipped scene, clean errors."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import cv2
import pytest

from heapseg.cli import main

ROOT = Path(__file__).resolve().parents[2]
EXPECTED = {  # scene -> (vision state, true state)
    "empty": ("EMPTY", "EMPTY"),
    "dispersed": ("DISPERSED", "DISPERSED"),
    "overlapped": ("OVERLAPPED", "OVERLAPPED"),
    "ambiguous": ("AMBIGUOUS", "AMBIGUOUS"),
    "unstable": ("UNSTABLE", "UNSTABLE"),
    "flat-over-box": ("DISPERSED", "OVERLAPPED"),  # vision alone is wrong: the box is hidden
    "porous": ("OVERLAPPED", "OVERLAPPED"),
    "mesh-trough": ("OVERLAPPED", "OVERLAPPED"),
}


def look_json(capsys: pytest.CaptureFixture[str], *args: str) -> dict:  # type: ignore[type-arg]
    assert main(["look", *args, "--json"]) == 0
    return json.loads(capsys.readouterr().out)


def test_every_shipped_scene_is_expected_or_random() -> None:
    for path in (ROOT / "scenes").glob("*.yaml"):
        assert path.stem in EXPECTED or "random:" in path.read_text(), f"{path.name}: add its expected state"


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_shipped_scene_state(name: str, capsys: pytest.CaptureFixture[str]) -> None:
    out = look_json(capsys, str(ROOT / "scenes" / f"{name}.yaml"), "--seed", "0")
    assert (out["state"], out["truth"]["state"]) == EXPECTED[name]
    assert out["vision_matches_truth"] is (EXPECTED[name][0] == EXPECTED[name][1])
    if name == "flat-over-box":
        assert "hidden-box" in out["note"]


def test_json_shape(capsys: pytest.CaptureFixture[str]) -> None:
    out = look_json(capsys, str(ROOT / "scenes" / "overlapped.yaml"))
    assert {"scene", "state", "regions", "edges", "truth", "timing_ms"} <= out.keys()
    for r in out["regions"]:
        assert {"id", "shape", "centroid", "normal", "size", "curvature", "pixels"} <= r.keys()
        assert r["shape"] in {"flat", "box", "tube"} and len(r["centroid"]) == 3 and len(r["size"]) == 3
    ids = {r["id"] for r in out["regions"]}
    assert all(u in ids and v in ids for u, v in out["edges"])
    assert {"state", "objects", "edges"} <= out["truth"].keys()
    assert {"sense", "perceive"} <= out["timing_ms"].keys()


def test_save_image_writes_16_bit_range_and_picture(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    target = tmp_path / "look.png"
    assert main(["look", str(ROOT / "scenes" / "dispersed.yaml"), "--save-image", str(target)]) == 0
    depth = cv2.imread(str(target), cv2.IMREAD_UNCHANGED)
    assert depth.dtype.name == "uint16" and depth.shape == (240, 320)
    assert 11000 < int(depth[120, 160]) < 12100  # 0.1 mm units, ~1.2 m
    picture = cv2.imread(str(tmp_path / "look-regions.png"))
    assert picture is not None and picture.shape[2] == 3
    assert "state DISPERSED" in capsys.readouterr().out


def test_bad_scene_exits_2_with_the_field_and_no_traceback(tmp_path: Path) -> None:
    bad = tmp_path / "bad.yaml"
    bad.write_text(
        "format: heapseg-scene/1\nobjects:\n  - {kind: parcel, size: [0.1, 0.1, 0.05], "
        "position: [0, 0], colour: red}\n"
    )
    p = subprocess.run(
        [sys.executable, "-m", "heapseg.cli", "look", str(bad)], capture_output=True, text=True
    )
    assert p.returncode == 2
    assert "colour" in p.stderr and str(bad) in p.stderr and "Traceback" not in p.stderr + p.stdout
