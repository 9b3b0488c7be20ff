"""The guard evaluator: walks a checked tree with a fixed set of operators over the values read."""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import Any, Protocol

from heapseg.control.guards.errors import GuardEvalError
from heapseg.control.guards.tree import Binary, Call, ListLit, Lit, Name, Node, Unary, Value, source


class Inputs(Protocol):
    """What evaluation reads; the engine provides it."""

    def value(self, parts: tuple[str, ...]) -> Value: ...

    def count(self, func: str, shape: str | None) -> int: ...


_ARITH: dict[str, Callable[[Any, Any], Any]] = {
    "+": lambda a, b: a + b,
    "-": lambda a, b: a - b,
    "*": lambda a, b: a * b,
}
_ORDER: dict[str, Callable[[Any, Any], bool]] = {
    "<": lambda a, b: a < b,
    "<=": lambda a, b: a <= b,
    ">": lambda a, b: a > b,
    ">=": lambda a, b: a >= b,
}


def evaluate(node: Node, reads: Mapping[str, Value]) -> Any:
    """The value of `node`, given the value of every name and call it reads (keyed by `key`)."""
    if isinstance(node, Lit):
        return node.value
    if isinstance(node, Name | Call):
        return reads[node.key]
    if isinstance(node, ListLit):
        return tuple(evaluate(i, reads) for i in node.items)
    if isinstance(node, Unary):
        v = evaluate(node.operand, reads)
        return (not v) if node.op == "not" else -v
    return _binary(node, reads)


def _binary(node: Binary, reads: Mapping[str, Value]) -> Any:
    if node.op == "and":
        return bool(evaluate(node.left, reads)) and bool(evaluate(node.right, reads))
    if node.op == "or":
        return bool(evaluate(node.left, reads)) or bool(evaluate(node.right, reads))
    a, b = evaluate(node.left, reads), evaluate(node.right, reads)
    if node.op == "==":
        return a == b
    if node.op == "!=":
        return a != b
    if node.op in ("in", "not in"):
        return (a in b) == (node.op == "in")
    if node.op in _ORDER:
        return _ORDER[node.op](a, b)
    if node.op == "/":
        if b == 0:
            raise GuardEvalError(f"division by zero in {source(node)}")
        return a / b
    return _ARITH[node.op](a, b)
