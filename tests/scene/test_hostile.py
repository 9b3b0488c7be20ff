"""Scene files as an attacker or a careless user writes them (issue 12): each is a SceneError naming the file,
the line, the object and the field, never another exception, and is refused before the expensive work."""

from __future__ import annotations

from pathlib import Path

import pytest

from heapseg.errors import SceneError
from heapseg.scene import load_scene
from heapseg.scene.spec import MAX_MESH_BYTES, MAX_MESH_FACES, MAX_OBJECTS

MESH = Path(__file__).resolve().parents[2] / "scenes" / "meshes" / "trough.obj"
HEAD = "format: heapseg-scene/1\nobjects:\n"


def parcel(extra: str = "", size: str = "[0.1, 0.08, 0.05]") -> str:
    return HEAD + f"  - {{kind: parcel, size: {size}, position: [0, 0]{extra}}}\n"


def mesh(file: str = "m.obj", scale: str = "1.0") -> str:
    return (
        HEAD
        + f"  - {{kind: mesh, file: {file}, scale: {scale}, class: parcel, mass: 0.3, position: [0, 0]}}\n"
    )


HOSTILE: dict[str, tuple[str, list[str]]] = {
    "size-1e-9": (parcel(size="[1e-9, 0.1, 0.1]"), ["line 3, objects[0], field 'size'", ">= 0.002", "2 mm"]),
    "size-denormal": (parcel(size="[5.0e-324, 0.1, 0.1]"), ["field 'size'", "item 0 must be >= 0.002"]),
    "size-1e30": (parcel(size="[1.0e30, 0.1, 0.1]"), ["field 'size'", "<= 2"]),
    "size-1e308-integer": (parcel(size="[1" + "0" * 310 + ", 0.1, 0.1]"), ["field 'size.0'", "too large"]),
    "size-4400-digits": (parcel(size="[" + "9" * 4400 + ", 0.1, 0.1]"), ["field 'size.0'", "too large"]),
    "mass-1e-9": (parcel(", mass: 1.0e-9"), ["field 'mass'", ">= 0.005"]),
    "mass-infinite": (parcel(", mass: .inf"), ["field 'mass'", "expected a number"]),
    "seed-negative": ("format: heapseg-scene/1\nrandom: {count: 1, seed: -1}\n", ["random.seed", ">= 0"]),
    "seed-huge": ("format: heapseg-scene/1\nrandom: {count: 1, seed: 4294967296}\n", ["random.seed", "<="]),
    "count-documented-max-plus-one": (
        f"format: heapseg-scene/1\nrandom: {{count: {MAX_OBJECTS + 1}}}\n",
        ["random.count", f"<= {MAX_OBJECTS}"],
    ),
    "explicit-objects-cap": (
        HEAD
        + "".join("  - {kind: parcel, size: [0.05, 0.05, 0.05], position: [0, 0]}\n" for _ in range(300)),
        ["line 2, field 'objects'", f"{MAX_OBJECTS}"],
    ),
    "explicit-and-random-cap": (
        HEAD
        + "".join("  - {kind: parcel, size: [0.05, 0.05, 0.05], position: [0, 0]}\n" for _ in range(30))
        + "random: {count: 20}\n",
        ["random.count", f"at most {MAX_OBJECTS} objects in a cell: 30 explicit and 20 random"],
    ),
    "mix-overflow": (
        "format: heapseg-scene/1\nrandom: {count: 3, mix: {parcel: 1.0e308, flat: 1.0e308}}\n",
        ["random.mix.parcel", "<= 1e+06"],
    ),
    "name-surrogate-escape": (parcel(', name: "a\\ud800"'), ["line 3"]),
    "name-nul-escape": (parcel(', name: "a\\0b"'), ["line 3, objects[0], field 'name'", "U+0000"]),
    "name-trailing-newline": (parcel(', name: "a\\n"'), ["objects[0] (a\n), field 'name'", "U+000A"]),
    "name-space": (parcel(", name: my box"), ["field 'name'", "U+0020"]),
    "name-long": (parcel(", name: " + "b" * 300), ["field 'name'", "too long: 300 characters"]),
    "name-integer": (parcel(", name: 1"), ["field 'name'", "expected a string"]),
    "scene-name-path": ("format: heapseg-scene/1\nname: ../../x\n", ["line 2, field 'name'", "not a path"]),
    "control-in-description": ('format: heapseg-scene/1\ndescription: "\\e[31m"\n', ["line 2", "U+001B"]),
    "raw-nul": ("format: heapseg-scene/1\nname: a\0b\n", ["line 2, column 8", "U+0000"]),
    "nesting-1000": (
        "format: heapseg-scene/1\nname: " + "[" * 1000 + "]" * 1000 + "\n",
        ["line 2", "nested"],
    ),
    "recursive-alias": (
        "format: heapseg-scene/1\nobjects: &a [*a]\n",
        ["line 2", "inside the node it names"],
    ),
    "billion-laughs": (
        "format: heapseg-scene/1\nx0: &x0 [a, a, a, a, a, a, a, a, a, a]\n"
        + "".join(f"x{i + 1}: &x{i + 1} [{', '.join([f'*x{i}'] * 10)}]\n" for i in range(8)),
        ["too many values"],
    ),
    "integer-key": ("format: heapseg-scene/1\n1: x\n", ["line 2", "read as an integer"]),
    "scale-tiny": (mesh(scale="1.0e-6"), ["field 'scale'", ">= 0.0001"]),
    "scale-flattens": (mesh(scale="[1, 0.01, 1]"), ["objects[0], field 'scale'", "too thin", "2 mm"]),
    "scale-1000": (mesh(scale="1000"), ["field 'scale'", "larger than the tray"]),
    "mesh-nan": (mesh("nan.obj"), ["field 'file'", "nan.obj: a vertex is not finite"]),
    "mesh-inf": (mesh("inf.obj"), ["field 'file'", "not finite"]),
    "mesh-faces": (mesh("many.obj"), ["field 'file'", f"too many triangles, {MAX_MESH_FACES + 1}"]),
    "mesh-missing-vertex": (mesh("holey.obj"), ["field 'file'", "refers to a vertex"]),
    "mesh-zero": (mesh("zero.obj"), ["field 'file'", "not a regular file"]),
    "mesh-too-large": (mesh("large.obj"), ["field 'file'", "too large"]),
    "mesh-long-name": (mesh("a" * 300 + ".obj"), ["field 'file'", "file name is too long"]),
    "mesh-folder": (mesh("folder.obj"), ["field 'file'", "a folder"]),
}


@pytest.fixture
def folder(tmp_path: Path) -> Path:
    """A folder with the mesh files the hostile scenes name."""
    good = MESH.read_text()
    (tmp_path / "m.obj").write_text(good)
    (tmp_path / "nan.obj").write_text(good.replace("v -0.07000 -0.05000 -0.03000", "v nan -0.05 -0.03"))
    (tmp_path / "inf.obj").write_text(good.replace("v -0.07000 -0.05000 -0.03000", "v 1 inf -0.03"))
    (tmp_path / "holey.obj").write_text(good + "f 1 2 99\n")
    n = MAX_MESH_FACES + 1
    fan = "".join(f"v {i} {i % 7} {i % 3}\n" for i in range(n + 2)) + "".join(
        f"f 1 {i + 2} {i + 3}\n" for i in range(n)
    )
    (tmp_path / "many.obj").write_text(fan)
    with (tmp_path / "large.obj").open("w") as f:
        f.write(good)
        f.write("#" * MAX_MESH_BYTES)
    (tmp_path / "zero.obj").symlink_to("/dev/zero")
    (tmp_path / "folder.obj").mkdir()
    return tmp_path


@pytest.mark.parametrize(("text", "needles"), HOSTILE.values(), ids=HOSTILE.keys())
def test_hostile_scene_is_a_precise_scene_error(folder: Path, text: str, needles: list[str]) -> None:
    path = folder / "scene.yaml"
    path.write_text(text, encoding="utf-8", errors="surrogatepass")
    with pytest.raises(SceneError) as info:
        load_scene(path)
    message = str(info.value)
    assert message.startswith(f"{path}: line "), message
    for needle in needles:
        assert needle in message, message


def test_the_scene_file_itself_as_a_symlink_to_dev_zero(tmp_path: Path) -> None:
    (tmp_path / "scene.yaml").symlink_to("/dev/zero")
    with pytest.raises(SceneError, match=r"scene\.yaml: not a regular file"):
        load_scene(tmp_path / "scene.yaml")


def test_the_largest_allowed_cell_loads(tmp_path: Path) -> None:
    objects = "".join(
        f"  - {{kind: parcel, size: [0.03, 0.03, 0.03], position: [{-0.25 + 0.05 * (i % 10):.2f}, 0]}}\n"
        for i in range(MAX_OBJECTS // 2)
    )
    path = tmp_path / "scene.yaml"
    path.write_text(HEAD + objects + f"random: {{count: {MAX_OBJECTS // 2}}}\n")
    scene = load_scene(path)
    assert len(scene.objects) + (scene.random.count if scene.random else 0) == MAX_OBJECTS
    assert [o.line for o in scene.objects[:2]] == [3, 4] and scene.random is not None and scene.random.line
