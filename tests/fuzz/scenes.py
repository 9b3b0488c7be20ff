"""Hypothesis strategies for scene files as an attacker or a careless user writes them.

Three layers, from the most structured to the least: scene documents whose every field is now valid, now a
hostile value (so whole documents load often enough for a cell to be built and looked at); YAML texts with
the issue's hostile constructs spliced in (aliases, nesting, huge integers, control characters); and raw
bytes behind a valid first line. Mesh objects name the files `mesh_folder` writes, good and bad.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import yaml
from hypothesis import strategies as st

from heapseg.scene.schema import FORMAT

TROUGH = Path(__file__).resolve().parents[2] / "scenes" / "meshes" / "trough.obj"

HOSTILE_NUMBERS: list[Any] = [
    0,
    -1,
    -0.0,
    1e-9,
    5e-324,
    1e-4,
    0.0019,
    0.45,
    0.4499,
    1e30,
    1e308,
    math.inf,
    -math.inf,
    math.nan,
    10**309,
    2**63,
    -(2**63),
    2**31,
    41,
    60,
    300,
    1000,
    True,
]
HOSTILE_TEXT: list[str] = [
    "",
    " ",
    "a\0b",
    "a\nb",
    "\ud800",
    "x\x1b[2J",
    "../../etc/passwd",
    "/dev/zero",
    "a" * 300,
    "é" * 100,
    "\u200b",
    ".hidden",
    "con.yaml",
]
HOSTILE: st.SearchStrategy[Any] = st.one_of(
    st.sampled_from(HOSTILE_NUMBERS),
    st.sampled_from(HOSTILE_TEXT),
    st.none(),
    st.lists(st.sampled_from([0, 1e308, "x", None]), max_size=5),
    st.dictionaries(st.sampled_from(["a", "kind", "1"]), st.sampled_from([1, "x"]), max_size=2),
    st.floats(allow_nan=True, allow_infinity=True),
    st.integers(),
    st.text(max_size=20),
)
MESH_FILES = ["trough.obj", "nan.obj", "flat.obj", "sliver.obj", "tetra.obj", "soup.obj", "zero.obj",
              "missing.obj", "broken.stl", "holey.obj", "big.obj"]  # fmt: skip


def mesh_folder(folder: Path) -> None:
    """The mesh files the generated scenes name: a good one, and each way a mesh file can be bad."""
    good = TROUGH.read_text()
    (folder / "trough.obj").write_text(good)
    (folder / "nan.obj").write_text(good.replace("v -0.07000 -0.05000 -0.03000", "v nan -0.05 -0.03"))
    (folder / "flat.obj").write_text(
        "v 0 0 0\nv 0.1 0 0\nv 0 0.1 0\nv 0.1 0.1 0\nf 1 2 3\nf 2 4 3\nf 1 3 2\nf 2 3 4\n"
    )
    (folder / "sliver.obj").write_text(
        "v 0 0 0\nv 0.1 0 0\nv 0 0.1 0\nv 0.05 0.05 0.0021\nf 1 3 2\nf 1 2 4\nf 2 3 4\nf 3 1 4\n"
    )
    (folder / "tetra.obj").write_text(
        "v 0 0 0\nv 0.05 0 0\nv 0 0.05 0\nv 0 0 0.05\nf 1 3 2\nf 1 2 4\nf 2 3 4\nf 3 1 4\n"
    )
    soup = "".join(
        f"v {(i * 37 % 101) / 1000} {(i * 53 % 97) / 1000} {(i * 71 % 89) / 1000}\n" for i in range(300)
    )
    (folder / "soup.obj").write_text(soup + "".join(f"f {i + 1} {i + 2} {i + 3}\n" for i in range(0, 297, 3)))
    (folder / "zero.obj").symlink_to("/dev/zero")
    (folder / "broken.stl").write_bytes(b"solid x\nfacet normal 0 0 1\nouter loop\nvertex 1 2\n")
    (folder / "holey.obj").write_text(good + "f 1 2 999\n")
    (folder / "big.obj").write_text(good.replace("0.0", "5.0"))


def _maybe(valid: st.SearchStrategy[Any]) -> st.SearchStrategy[Any]:
    """Mostly `valid`, sometimes hostile: about one field in ten is broken (so about a third of the documents
    are whole, and a cell is built and looked at)."""
    return st.sampled_from(range(10)).flatmap(lambda i: HOSTILE if i == 0 else valid)


NAMES = _maybe(st.from_regex(r"[a-z][a-z0-9-]{0,10}", fullmatch=True))
COORD = st.floats(-0.2, 0.2).map(lambda v: round(v, 4))
SIZE_SIDE = st.floats(0.02, 0.2).map(lambda v: round(v, 4))


def _object() -> st.SearchStrategy[dict[str, Any]]:
    kinds = _maybe(st.sampled_from(["parcel", "flat", "tube", "mesh"]))

    def shaped(kind: Any) -> st.SearchStrategy[dict[str, Any]]:
        if kind == "tube":
            size: st.SearchStrategy[Any] = st.tuples(SIZE_SIDE, SIZE_SIDE).map(list)
        elif kind == "flat":
            size = st.tuples(SIZE_SIDE, SIZE_SIDE, st.floats(0.002, 0.006)).map(list)
        else:
            size = st.lists(SIZE_SIDE, min_size=3, max_size=3)
        required: dict[str, st.SearchStrategy[Any]] = {
            "kind": st.just(kind),
            "position": _maybe(
                st.one_of(st.tuples(COORD, COORD), st.tuples(COORD, COORD, st.floats(0, 0.3))).map(list)
            ),
        }
        optional: dict[str, st.SearchStrategy[Any]] = {
            "name": NAMES,
            "mass": _maybe(st.floats(0.005, 0.44)),
            "yaw": _maybe(st.floats(-360, 360)),
            "porous": _maybe(st.booleans()),
            "hole": st.booleans(),
            "cavity": st.booleans(),
        }
        if kind == "mesh":
            del optional["mass"]
            required.update(
                file=_maybe(st.sampled_from(MESH_FILES)),
                mass=_maybe(st.floats(0.005, 0.44)),
                **{"class": _maybe(st.sampled_from(["parcel", "flat", "tube"]))},
            )
            optional.update(
                scale=_maybe(
                    st.one_of(st.floats(0.5, 2.0), st.lists(st.floats(0.5, 2), min_size=3, max_size=3))
                )
            )
        else:
            required["size"] = _maybe(size)
        if kind == "flat":
            optional["flexible"] = st.booleans()
        return st.fixed_dictionaries(required, optional=optional)

    return kinds.flatmap(shaped)


def _random_block() -> st.SearchStrategy[dict[str, Any]]:
    return st.fixed_dictionaries(
        {"count": _maybe(st.integers(0, 4))},
        optional={
            "mix": _maybe(
                st.fixed_dictionaries({}, optional={c: st.floats(0, 2) for c in ("parcel", "flat", "tube")})
            ),
            "seed": _maybe(st.integers(0, 2**31 - 1)),
            "porous": _maybe(st.floats(0, 1)),
            "spread": _maybe(st.floats(0.1, 1)),
        },
    )


def scene_documents() -> st.SearchStrategy[dict[str, Any]]:
    """Scene documents: valid in most fields, hostile in some; explicit objects and a small random heap."""
    return st.fixed_dictionaries(
        {"format": _maybe(st.just(FORMAT))},
        optional={
            "name": NAMES,
            "description": _maybe(st.text(st.characters(categories=["L", "N", "P", "Zs"]), max_size=40)),
            "settle": _maybe(st.booleans()),
            "tray": _maybe(
                st.fixed_dictionaries({"size": st.tuples(st.floats(0.3, 1.0), st.floats(0.3, 1.0)).map(list)})
            ),
            "objects": _maybe(st.lists(_object(), max_size=3)),
            "random": _maybe(_random_block()),
        },
    )


def _dump(doc: dict[str, Any]) -> str:
    return yaml.safe_dump(doc, sort_keys=False, allow_unicode=True, width=200)


SPLICES: list[str] = [
    "x: &a [*a]\n",
    "objects: &o [{kind: parcel, size: [0.1, 0.1, 0.1], position: [0, 0]}, *o]\n",
    "l0: &l0 [a, a, a, a, a, a, a, a, a, a]\n"
    + "".join(f"l{i + 1}: &l{i + 1} [{', '.join([f'*l{i}'] * 10)}]\n" for i in range(9)),
    "n: " + "[" * 2000 + "]" * 2000 + "\n",
    "n: " + "{a: " * 500 + "1" + "}" * 500 + "\n",
    "i: 1" + "0" * 310 + "\n",
    "i: " + "9" * 5000 + "\n",
    "i: 0x" + "f" * 5000 + "\n",
    "1: start\n",
    "yes: no\n",
    'name: "\\ud800"\n',
    'name: "a\\0b"\n',
    "name: a\0b\n",
    "t: !!python/object/apply:os.system ['true']\n",
    "t: !!binary AAAA\n",
    "name: x\nname: y\n",
    "d: 2001-13-45\n",
    "objects: [" + ", ".join(["{kind: parcel, size: [0.03, 0.03, 0.03], position: [0, 0]}"] * 300) + "]\n",
    "random: {count: 60}\n",
    "random: {count: 40, seed: -1}\n",
    "\t- tab\n",
    "a: b: c\n",
    "%YAML 1.2\n---\n",
    "--- a\n--- b\n",
]


@st.composite
def scene_texts(draw: st.DrawFn) -> str:
    """A generated document as YAML, with a hostile construct spliced in, or cut short."""
    text = _dump(draw(scene_documents()))
    how = draw(st.sampled_from(["splice", "splice", "cut", "insert"]))
    if how == "splice":
        lines = text.splitlines(keepends=True)
        at = draw(st.integers(0, len(lines)))
        lines.insert(at, draw(st.sampled_from(SPLICES)))
        return "".join(lines)
    if how == "cut":
        return text[: draw(st.integers(0, len(text)))]
    at = draw(st.integers(0, len(text)))
    return text[:at] + draw(st.text(max_size=8)) + text[at:]


def scene_bytes() -> st.SearchStrategy[bytes]:
    """Raw bytes after a valid first line: invalid UTF-8, NULs, BOMs, binary junk."""
    head = st.sampled_from(
        [f"format: {FORMAT}\n".encode(), b"\xef\xbb\xbf" + f"format: {FORMAT}\n".encode(), b""]
    )
    return st.tuples(head, st.binary(max_size=600)).map(lambda parts: parts[0] + parts[1])


def document_text(doc: dict[str, Any]) -> str:
    return _dump(doc)
