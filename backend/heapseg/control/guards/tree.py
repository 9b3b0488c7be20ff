"""The guard's syntax tree: frozen nodes, each with the column of its token, and two walks over them."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

Value = int | float | str | bool | tuple[Any, ...]
"""What a guard reads or computes: numbers, strings, truth values, and tuples of them (a [list])."""

COMPARE = ("==", "!=", "<", "<=", ">", ">=", "in", "not in")
"""The comparison operators; they do not chain."""


@dataclass(frozen=True)
class Lit:
    value: Value
    col: int


@dataclass(frozen=True)
class Name:
    parts: tuple[str, ...]
    col: int

    @property
    def key(self) -> str:
        return ".".join(self.parts)


@dataclass(frozen=True)
class Call:
    func: str
    kwargs: tuple[tuple[str, Node], ...]
    col: int

    @property
    def key(self) -> str:
        inner = ", ".join(f"{k}={source(v)}" for k, v in self.kwargs)
        return f"{self.func}({inner})"


@dataclass(frozen=True)
class ListLit:
    items: tuple[Node, ...]
    col: int


@dataclass(frozen=True)
class Unary:
    op: str  # not, -
    operand: Node
    col: int


@dataclass(frozen=True)
class Binary:
    op: str  # or and == != < <= > >= in 'not in' + - * /
    left: Node
    right: Node
    col: int


Node = Lit | Name | Call | ListLit | Unary | Binary


def source(node: Node) -> str:
    """The node written back as guard text, fully parenthesised (for keys and messages)."""
    if isinstance(node, Lit):
        if isinstance(node.value, bool):
            return "true" if node.value else "false"
        return repr(node.value)
    if isinstance(node, Name | Call):
        return node.key
    if isinstance(node, ListLit):
        return "[" + ", ".join(source(i) for i in node.items) + "]"
    if isinstance(node, Unary):
        return f"not {source(node.operand)}" if node.op == "not" else f"-{source(node.operand)}"
    return f"({source(node.left)} {node.op} {source(node.right)})"


def leaves(node: Node) -> list[Name | Call]:
    """Every name and call in the tree, in source order."""
    if isinstance(node, Name | Call):
        return [node]
    if isinstance(node, ListLit):
        return [leaf for item in node.items for leaf in leaves(item)]
    if isinstance(node, Unary):
        return leaves(node.operand)
    if isinstance(node, Binary):
        return leaves(node.left) + leaves(node.right)
    return []
