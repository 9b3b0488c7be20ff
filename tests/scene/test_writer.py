"""Save heap: a heap written from a cell loads again as the same objects in the same poses, every kind."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pytest
import yaml

from heapseg.cell.cell import Cell
from heapseg.cell.config import CellConfig, SensorConfig
from heapseg.scene import ObjectSpec, SceneSpec, load_scene
from heapseg.scene.writer import scene_document

TROUGH = Path(__file__).resolve().parents[2] / "scenes" / "meshes" / "trough.obj"
CONFIG = CellConfig(sensor=SensorConfig(backend="raycast"))

EVERY_KIND = f"""format: heapseg-scene/1
name: every-kind
objects:
  - {{kind: parcel, size: [0.10, 0.08, 0.05], position: [-0.15, -0.10], yaw: 20, mass: 0.3, cavity: true,
     name: box}}
  - {{kind: flat, size: [0.20, 0.14, 0.004], position: [0.12, 0.09], yaw: -15, porous: true, flexible: true,
     name: plate}}
  - {{kind: flat, size: [0.14, 0.10, 0.003], position: [0.14, -0.12], hole: true}}
  - {{kind: tube, size: [0.22, 0.05], position: [-0.14, 0.12], yaw: 70, mass: 0.1, name: roll}}
  - {{kind: mesh, file: {TROUGH}, scale: [1.2, 1.0, 0.8], class: parcel, mass: 0.3,
     position: [0.0, 0.0, 0.03], name: trough}}
"""


@pytest.fixture(scope="module")
def heap(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Cell]:
    path = tmp_path_factory.mktemp("scene") / "every-kind.yaml"
    path.write_text(EVERY_KIND)
    with Cell(load_scene(path), CONFIG, seed=0) as cell:
        yield cell


def test_a_saved_heap_loads_as_the_same_objects(heap: Cell, tmp_path: Path) -> None:
    saved = tmp_path / "saved.yaml"
    saved.write_text(scene_document(heap, "saved", folder=tmp_path))
    scene = load_scene(saved)
    assert scene.name == "saved" and not scene.settle and scene.tray_size == heap.config.tray_size
    assert [o.kind for o in scene.objects] == ["parcel", "flat", "flat", "tube", "mesh"]
    for entry, loaded in zip(heap.objects, scene.objects, strict=True):
        spec = entry.spec
        assert loaded.name == (
            spec.name or f"{spec.kind}-{entry.id}"
        )  # a name the loader takes, not the body's
        assert loaded.kind == spec.kind and loaded.mass == spec.mass and loaded.mesh == spec.mesh
        assert loaded.size == pytest.approx(spec.size, abs=1e-5)
        flags = ("porous", "hole", "cavity", "flexible")
        assert [getattr(loaded, f) for f in flags] == [getattr(spec, f) for f in flags]
        assert len(loaded.position) == 3


def test_a_saved_heap_rebuilds_the_same_poses(heap: Cell, tmp_path: Path) -> None:
    saved = tmp_path / "saved.yaml"
    saved.write_text(scene_document(heap, "saved", folder=tmp_path))
    with Cell(load_scene(saved), CONFIG, seed=0) as again:
        for before, after in zip(heap.object_states(), again.object_states(), strict=True):
            assert after.position == pytest.approx(before.position, abs=2e-5), before.name
            assert abs(float(np.dot(after.quat, before.quat))) == pytest.approx(1.0, abs=1e-8), before.name


def test_a_mesh_is_written_as_its_file_scale_and_class(heap: Cell, tmp_path: Path) -> None:
    relative = yaml.safe_load(scene_document(heap, "saved", folder=tmp_path))["objects"][-1]
    absolute = yaml.safe_load(scene_document(heap, "saved"))["objects"][-1]
    assert "size" not in relative and relative["scale"] == [1.2, 1.0, 0.8] and relative["class"] == "parcel"
    assert (tmp_path / relative["file"]).resolve() == TROUGH.resolve()
    assert absolute["file"] == str(TROUGH.resolve())


def test_an_unnamed_object_never_takes_an_explicit_objects_name(tmp_path: Path) -> None:
    """The cell calls an unnamed flat at index 2 "flat-2"; an explicit "flat-2" keeps its name, the unnamed
    one is written as "flat-2-2", and the file loads (names unique)."""
    scene = SceneSpec(
        "s",
        objects=(
            ObjectSpec("flat", (0.2, 0.1, 0.004), (0.1, 0.0), name="flat-2"),
            ObjectSpec("flat", (0.2, 0.1, 0.004), (-0.1, 0.0)),
        ),
    )
    with Cell(scene, CONFIG, seed=0) as cell:
        saved = tmp_path / "saved.yaml"
        saved.write_text(scene_document(cell, "saved", folder=tmp_path))
    assert [o.name for o in load_scene(saved).objects] == ["flat-2", "flat-2-2"]
