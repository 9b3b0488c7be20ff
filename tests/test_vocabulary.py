"""The paper's words have one home, `heapseg.vocabulary`: its enums, and no string constant elsewhere."""

from __future__ import annotations

import ast
import sys
from enum import StrEnum
from pathlib import Path

import pytest

import heapseg
from heapseg import vocabulary as V
from heapseg.control import vocabulary as control_vocabulary

PACKAGE = Path(heapseg.__file__).resolve().parent
ENUMS: tuple[type[StrEnum], ...] = (
    V.SceneState,
    V.Shape,
    V.MailClass,
    V.Pathological,
    V.ActionKind,
    V.Role,
    V.Tool,
)
WORDS = {member.value: f"{enum.__name__}.{member.name}" for enum in ENUMS for member in enum}
"""Every word of the vocabulary, with the member to write instead. Checked by exact equality of whole string
constants: "flat" or "pick" inside a message is an ordinary word, a constant "flat" is the shape."""

"""Packages other engineers convert on their branches; the integrator empties this after merging them."""

ALLOWED = {
    ("heapseg.cli", "look"): "the name of the `heapseg look` subcommand, not the action",
    ("heapseg.control.guards.tokens", "end"): "the guard tokenizer's end-of-text token, not the role",
}
"""(module, word) pairs that are another thing with the same name."""


def module_name(path: Path) -> str:
    parts = path.relative_to(PACKAGE.parent).with_suffix("").parts
    return ".".join(parts).removesuffix(".__init__")


def spelled(source: str) -> list[tuple[int, str]]:
    """(line, word) of every string constant in `source` that is a vocabulary word, docstrings and other
    bare string statements (documentation) aside."""
    tree = ast.parse(source)
    docs = {
        id(node.value)
        for node in ast.walk(tree)
        if isinstance(node, ast.Expr) and isinstance(node.value, ast.Constant)
    }
    return sorted(
        (node.lineno, node.value)
        for node in ast.walk(tree)
        if isinstance(node, ast.Constant)
        and isinstance(node.value, str)
        and node.value in WORDS
        and id(node) not in docs
    )


def checked_modules() -> list[tuple[str, Path]]:
    out = []
    for path in sorted(PACKAGE.rglob("*.py")):
        name = module_name(path)
        if name == "heapseg.vocabulary":
            continue
        out.append((name, path))
    return out


def test_no_module_spells_a_word_of_the_vocabulary() -> None:
    found = [
        f"{path.relative_to(PACKAGE.parent)}:{line}: {word!r} (write {WORDS[word]})"
        for name, path in checked_modules()
        for line, word in spelled(path.read_text(encoding="utf-8"))
        if (name, word) not in ALLOWED
    ]
    assert not found, "\n".join(found)


def test_the_check_sees_constants_and_not_documentation() -> None:
    source = '''"""A module about UNSTABLE heaps."""
x = "UNSTABLE"
"""An attribute docstring naming unable_to_pick."""
message = f"pick {x}"
kinds = {"push": 1, "a flat object": 2}
'''
    assert spelled(source) == [(2, "UNSTABLE"), (5, "push")]


def test_the_checked_modules_include_every_package() -> None:
    names = {name for name, _ in checked_modules()}
    assert {"heapseg.control.engine", "heapseg.actions.pick", "heapseg.experiments.metrics"} <= names
    assert {"heapseg.server.session", "heapseg.cell.truth", "heapseg.scene.loader"} <= names


def test_the_vocabulary_is_a_leaf() -> None:
    """Every package may import it: it imports nothing but the standard library."""
    tree = ast.parse((PACKAGE / "vocabulary.py").read_text(encoding="utf-8"))
    imported = {
        (node.module if isinstance(node, ast.ImportFrom) else alias.name).split(".")[0]
        for node in ast.walk(tree)
        if isinstance(node, ast.Import | ast.ImportFrom)
        for alias in node.names
        if not (isinstance(node, ast.ImportFrom) and node.module is None)
    }
    assert imported <= set(sys.stdlib_module_names) | {"__future__"}


@pytest.mark.parametrize("enum", ENUMS, ids=lambda e: e.__name__)
def test_members_equal_their_values(enum: type[StrEnum]) -> None:
    for member in enum:
        assert member == member.value and f"{member}" == member.value and hash(member) == hash(member.value)


def test_pathological_states_in_severity_order() -> None:
    order = [p.value for p in sorted(V.Pathological, key=lambda p: p.severity)]
    assert order[0] == "sensor_damaged" and order[-1] == "unable_to_push"
    assert [p.severity for p in V.Pathological] == list(range(9))


def test_mail_classes_have_shapes() -> None:
    assert {m.value: m.shape.value for m in V.MailClass} == {"parcel": "box", "flat": "flat", "tube": "tube"}


def test_roles() -> None:
    assert {r.value for r in V.Role if r.manipulation} == {
        "acquisition",
        "local_displacement",
        "global_displacement",
    }
    assert {r.value for r in V.Role if r.moves_robot} == {r.value for r in V.Role if r.manipulation} | {
        "tool_change"
    }


def test_the_strategy_language_spells_the_vocabulary_as_plain_strings() -> None:
    """Its tuples are the enums' values, as plain strings (messages quote them as a file spells them)."""
    pairs = (
        (control_vocabulary.SCENE_STATES, V.SceneState),
        (control_vocabulary.PATHOLOGICAL_STATES, V.Pathological),
        (control_vocabulary.SHAPES, V.Shape),
        (control_vocabulary.TOOLS, V.Tool),
    )
    for words, enum in pairs:
        assert words == tuple(m.value for m in enum)
        assert all(type(w) is str for w in words)
