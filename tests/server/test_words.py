"""The server spells none of the paper's words as a string literal: it uses `heapseg.vocabulary`."""

from __future__ import annotations

import ast
from pathlib import Path

from heapseg import vocabulary as V
from heapseg.server.settings import ROOT

WORDS = {
    m.value for e in (V.SceneState, V.Shape, V.MailClass, V.Pathological, V.ActionKind, V.Tool) for m in e
}


def literals(path: Path) -> list[tuple[int, str]]:
    """The string constants of a module that are not docstrings, with their lines."""
    tree = ast.parse(path.read_text())
    docstrings = {
        id(node.body[0].value)
        for node in ast.walk(tree)
        if isinstance(node, ast.Module | ast.ClassDef | ast.FunctionDef | ast.AsyncFunctionDef)
        and node.body
        and isinstance(node.body[0], ast.Expr)
        and isinstance(node.body[0].value, ast.Constant)
    }
    return [
        (node.lineno, node.value)
        for node in ast.walk(tree)
        if isinstance(node, ast.Constant) and isinstance(node.value, str) and id(node) not in docstrings
    ]


def test_server_code_uses_the_vocabulary_for_the_papers_words() -> None:
    modules = sorted((ROOT / "backend" / "heapseg" / "server").rglob("*.py"))
    modules.append(ROOT / "backend" / "heapseg" / "commands" / "serve.py")
    found = [f"{p.relative_to(ROOT)}:{line}: {s!r}" for p in modules for line, s in literals(p) if s in WORDS]
    assert not found, "use heapseg.vocabulary instead:\n" + "\n".join(found)


def test_the_check_sees_a_literal(tmp_path: Path) -> None:
    module = tmp_path / "m.py"
    module.write_text('"""Pick a box."""\nKIND = "pick"\n')
    assert literals(module) == [(2, "pick")]
