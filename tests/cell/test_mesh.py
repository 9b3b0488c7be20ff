"""Objects from mesh files: a concave mesh is decomposed into convex parts, so its hollow holds things."""

from __future__ import annotations

from pathlib import Path

import pytest

from heapseg.cell.build.convex import convex_parts
from heapseg.cell.cell import Cell
from heapseg.errors import SceneError
from heapseg.scene import load_scene

SCENES = Path(__file__).resolve().parents[2] / "scenes"


def test_trough_is_decomposed_and_cached(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("HEAPSEG_CACHE", str(tmp_path))
    mesh = load_scene(SCENES / "mesh-trough.yaml").objects[0].mesh
    assert mesh is not None
    parts = convex_parts(mesh)
    assert len(parts) >= 3  # two walls and a floor at least
    assert len(list((tmp_path / "convex").glob("*.npz"))) == 1
    again = convex_parts(mesh)
    assert [len(v) for v, _ in again] == [len(v) for v, _ in parts]


def test_hollow_of_a_concave_mesh_holds_a_parcel() -> None:
    scene = load_scene(SCENES / "mesh-trough.yaml")
    with Cell(scene, seed=0) as cell:
        trough, parcel = cell.object_states()[:2]
        # trough floor 12 mm thick; parcel 30 mm tall resting on it: its centre at ~27 mm. As a convex hull
        # the trough would be a solid 60 mm block and the parcel would lie on top of it (centre ~75 mm).
        assert parcel.position[2] == pytest.approx(0.027, abs=0.004)
        assert abs(parcel.position[0] - trough.position[0]) < 0.03


@pytest.mark.parametrize(
    ("fields", "needle"),
    [
        ("file: meshes/none.obj, class: parcel, mass: 0.2", "no such file"),
        ("file: meshes/trough.obj, mass: 0.2", "field 'class'"),
        ("file: meshes/trough.obj, class: crate, mass: 0.2", "unknown class"),
        ("file: meshes/trough.obj, class: parcel", "field 'mass'"),
        ("file: meshes/trough.obj, class: parcel, mass: 0.2, size: [1, 1, 1]", "field 'size'"),
        ("file: meshes/trough.obj, class: parcel, mass: 0.2, scale: -1", "field 'scale'"),
    ],
)
def test_bad_mesh_object_is_refused(tmp_path: Path, fields: str, needle: str) -> None:
    (tmp_path / "meshes").mkdir()
    (tmp_path / "meshes" / "trough.obj").write_text((SCENES / "meshes" / "trough.obj").read_text())
    path = tmp_path / "s.yaml"
    path.write_text(f"format: heapseg-scene/1\nobjects:\n  - {{kind: mesh, {fields}, position: [0, 0]}}\n")
    with pytest.raises(SceneError, match=needle):
        load_scene(path)


def test_a_mesh_coacd_never_finishes_is_a_scene_error_at_its_object(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """A soup of 99 disconnected triangles kept CoACD busy for ever (the scene fuzzer's hang): the
    decomposition runs in a child process under a budget and the scene is refused at the object."""
    from heapseg.cell.build import convex

    monkeypatch.setenv("HEAPSEG_CACHE", str(tmp_path / "cache"))
    monkeypatch.setattr(convex, "DECOMPOSE_SECONDS", 3.0)
    points = "".join(
        f"v {i * 37 % 101 / 1000} {i * 53 % 97 / 1000} {i * 71 % 89 / 1000}\n" for i in range(300)
    )
    (tmp_path / "soup.obj").write_text(
        points + "".join(f"f {i + 1} {i + 2} {i + 3}\n" for i in range(0, 297, 3))
    )
    (tmp_path / "soup.yaml").write_text(
        "format: heapseg-scene/1\nname: soup\nobjects:\n"
        "  - {kind: mesh, file: soup.obj, class: parcel, mass: 0.1, position: [0.0, 0.0], name: soup}\n"
    )
    with pytest.raises(SceneError) as info:
        Cell(load_scene(tmp_path / "soup.yaml"), seed=0)
    assert "line 4, objects[0] (soup)" in str(info.value)
    assert "convex decomposition took longer than 3 s" in str(info.value)
