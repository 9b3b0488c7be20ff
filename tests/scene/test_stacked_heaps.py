"""A random block may ask for flexible flats and for a heap stacked to a number of layers."""

from __future__ import annotations

from pathlib import Path

import pytest

from heapseg.errors import SceneError
from heapseg.scene import load_scene

STACKED = """format: heapseg-scene/1
name: stacked
random:
  count: 9
  mix: {parcel: 0.3, flat: 0.6, tube: 0.1}
  flexible: true
  layers: 4
"""


def write(tmp_path: Path, text: str) -> Path:
    p = tmp_path / "scene.yaml"
    p.write_text(text)
    return p


def test_flexible_and_layers_load(tmp_path: Path) -> None:
    s = load_scene(write(tmp_path, STACKED))
    assert s.random is not None and s.random.flexible and s.random.layers == 4


def test_a_poured_heap_is_the_default(tmp_path: Path) -> None:
    s = load_scene(write(tmp_path, "format: heapseg-scene/1\nrandom: {count: 4}\n"))
    assert s.random is not None and not s.random.flexible and s.random.layers is None


BAD = {
    "more-layers-than-objects": (
        STACKED.replace("count: 9", "count: 3"),
        ["line 7", "random.layers", "count 3"],
    ),
    "zero-layers": (STACKED.replace("layers: 4", "layers: 0"), ["random.layers", ">= 1"]),
    "too-many-layers": (STACKED.replace("layers: 4", "layers: 13"), ["random.layers", "<= 12"]),
    "fractional-layers": (STACKED.replace("layers: 4", "layers: 4.5"), ["random.layers", "integer"]),
    "flexible-not-a-flag": (
        STACKED.replace("flexible: true", "flexible: 0.5"),
        ["random.flexible", "true or false"],
    ),
}


@pytest.mark.parametrize(("text", "needles"), BAD.values(), ids=BAD.keys())
def test_bad_random_block_names_file_place_and_field(tmp_path: Path, text: str, needles: list[str]) -> None:
    path = write(tmp_path, text)
    with pytest.raises(SceneError) as info:
        load_scene(path)
    message = str(info.value)
    assert message.startswith(str(path))
    for needle in needles:
        assert needle in message, message
