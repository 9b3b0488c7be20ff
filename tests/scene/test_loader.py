"""The scene file contract: valid files load; each kind of invalid one is refused with a precise message."""

from __future__ import annotations

from pathlib import Path

import pytest

from heapseg.errors import SceneError
from heapseg.scene import load_scene

SCENES = Path(__file__).resolve().parents[2] / "scenes"

GOOD = """format: heapseg-scene/1
name: good
tray: {size: [0.60, 0.45]}
objects:
  - {kind: parcel, size: [0.10, 0.08, 0.05], position: [0.0, 0.0, 0.025], rpy: [0, 0, 15], mass: 0.3,
     name: box-1}
  - {kind: flat, size: [0.2, 0.1, 0.004], position: [0.1, 0.1], yaw: 30, porous: true}
  - {kind: tube, size: [0.25, 0.05], position: [-0.1, 0.1]}
random: {count: 3, mix: {parcel: 1, flat: 0}, porous: 0.5, seed: 4}
"""


def write(tmp_path: Path, text: str) -> Path:
    p = tmp_path / "scene.yaml"
    p.write_text(text)
    return p


def test_good_file_loads_every_field(tmp_path: Path) -> None:
    s = load_scene(write(tmp_path, GOOD))
    assert s.name == "good" and s.tray_size == (0.60, 0.45) and s.settle
    box, flat, tube = s.objects
    assert box.position == (0.0, 0.0, 0.025) and box.rpy_deg == (0, 0, 15) and box.mass == 0.3
    assert flat.dropped and flat.rpy_deg == (0, 0, 30) and flat.porous
    assert tube.half_extents == (0.125, 0.025, 0.025)
    assert s.random is not None and s.random.count == 3 and s.random.seed == 4
    assert s.with_seed(9).random is not None and s.with_seed(9).random.seed == 9  # type: ignore[union-attr]


SHIPPED = sorted(SCENES.rglob("*.yaml"))


def test_the_shipped_scenes_include_the_families() -> None:
    assert {p.parent.name for p in SHIPPED} == {"scenes", "families"} and len(SHIPPED) >= 20


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: str(p.relative_to(SCENES)))
def test_every_shipped_scene_loads(path: Path) -> None:
    s = load_scene(path)
    assert s.name == path.stem and s.source == str(path)
    assert s.objects or s.random is not None or s.name == "empty"


OBJ = (
    "format: heapseg-scene/1\nname: bad\nobjects:\n"
    "  - {kind: parcel, size: [0.1, 0.1, 0.05], position: [0, 0]}\n"
)


BAD: dict[str, tuple[str, list[str]]] = {
    "yaml": ("format: heapseg-scene/1\nobjects: [unclosed\n", ["line", "YAML syntax"]),
    "format": ("format: heapseg-scene/2\n", ["format", "heapseg-scene/1"]),
    "format-first": ("initial: START\nformat: heapseg-strategy/1\n", ["line 2, field 'format'"]),
    "no-format": ("name: x\n", ["field 'format'", "missing"]),
    "not-a-mapping": ("- a\n- b\n", ["line 1", "expected a mapping, got a list"]),
    "top-field": ("format: heapseg-scene/1\ncolour: red\n", ["line 2, field 'colour'", "unknown field"]),
    "duplicate-key": (
        "format: heapseg-scene/1\nname: a\nname: b\n",
        ["line 3, field 'name'", "duplicate key"],
    ),
    "kind": (OBJ.replace("parcel", "crate"), ["objects[0]", "field 'kind'", "crate", "one of parcel"]),
    "no-kind": (OBJ.replace("kind: parcel, ", ""), ["objects[0], field 'kind'", "missing"]),
    "object-field": (
        OBJ.replace("position: [0, 0]", "position: [0, 0], colour: red"),
        ["objects[0]", "'colour'", "line 4"],
    ),
    "misspelt": (OBJ.replace("position:", "positon:"), ["field 'positon'", "did you mean 'position'"]),
    "type": (OBJ.replace("[0.1, 0.1, 0.05]", "[0.1, '0.1', 0.05]"), ["field 'size.1'", "number"]),
    "nan": (OBJ.replace("[0.1, 0.1, 0.05]", "[0.1, .nan, 0.05]"), ["field 'size.1'", "number"]),
    "size": (OBJ.replace("[0.1, 0.1, 0.05]", "[0.1, 0.0, 0.05]"), ["field 'size'", ">= 0.002", "2 mm"]),
    "size-items": (OBJ.replace("[0.1, 0.1, 0.05]", "[0.1, 0.1]"), ["field 'size'", "3 items, got 2"]),
    "tube-size": (OBJ.replace("parcel", "tube"), ["field 'size'", "2 items, got 3", "diameter"]),
    "larger-than-tray": (OBJ.replace("[0.1, 0.1, 0.05]", "[0.7, 0.1, 0.05]"), ["field 'size'", "tray"]),
    "mass": (OBJ.replace("position: [0, 0]", "position: [0, 0], mass: 0.5"), ["field 'mass'", "0.45"]),
    "outside": (
        OBJ.replace("position: [0, 0]", "position: [0.5, 0]"),
        ["field 'position'", "outside the tray"],
    ),
    "below": (OBJ.replace("position: [0, 0]", "position: [0, 0, -0.1]"), ["field 'position'", ">= 0"]),
    "flat-thickness": (OBJ.replace("parcel", "flat"), ["field 'size'", "thick"]),
    "flexible": (
        OBJ.replace("position: [0, 0]", "position: [0, 0], flexible: true"),
        ["flexible", "only flats"],
    ),
    "rpy-and-yaw": (
        OBJ.replace("position: [0, 0]", "position: [0, 0], rpy: [0, 0, 5], yaw: 5"),
        ["field 'yaw'", "either rpy or yaw"],
    ),
    "mesh-field": (OBJ.replace("position: [0, 0]", "position: [0, 0], scale: 2"), ["field 'scale'", "mesh"]),
    "duplicate": (
        OBJ.replace("position: [0, 0]", "position: [0, 0], name: a")
        + "  - {kind: tube, size: [0.2, 0.05], position: [0.1, 0], name: a}\n",
        ["line 5", "objects[1] (a)", "duplicate name"],
    ),
    "seed": ("format: heapseg-scene/1\nrandom: {count: 5, seed: x}\n", ["random.seed", "integer"]),
    "negative-seed": ("format: heapseg-scene/1\nrandom: {count: 5, seed: -1}\n", ["random.seed", ">= 0"]),
    "count": ("format: heapseg-scene/1\nrandom: {count: 41}\n", ["random.count", "<= 40"]),
    "count-float": ("format: heapseg-scene/1\nrandom: {count: 5.0}\n", ["random.count", "integer"]),
    "mix": (
        "format: heapseg-scene/1\nrandom: {count: 5, mix: {box: 1}}\n",
        ["random.mix.box", "unknown field"],
    ),
    "mix-zero": (
        "format: heapseg-scene/1\nrandom: {count: 5, mix: {parcel: 0}}\n",
        ["random.mix", "not all zero"],
    ),
    "spread": ("format: heapseg-scene/1\nrandom: {count: 5, spread: 0.05}\n", ["random.spread", ">= 0.1"]),
    "tray": ("format: heapseg-scene/1\ntray: {size: [0.05, 0.4]}\n", ["tray.size", "> 0.1"]),
}


@pytest.mark.parametrize(("text", "needles"), BAD.values(), ids=BAD.keys())
def test_bad_file_names_file_place_and_field(tmp_path: Path, text: str, needles: list[str]) -> None:
    path = write(tmp_path, text)
    with pytest.raises(SceneError) as info:
        load_scene(path)
    message = str(info.value)
    assert message.startswith(str(path))
    for needle in needles:
        assert needle in message, message


def test_missing_file_is_a_scene_error(tmp_path: Path) -> None:
    with pytest.raises(SceneError, match="no such file"):
        load_scene(tmp_path / "nope.yaml")
