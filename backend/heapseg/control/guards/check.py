"""The guard type checker: every name resolves in the vocabulary or the file, and every operator gets the
types it needs; a guard that passes cannot fail at run time except by arithmetic (division by zero)."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

from heapseg.control.guards.errors import GuardError, unknown
from heapseg.control.guards.tree import COMPARE, Call, ListLit, Lit, Name, Node, Unary, Value
from heapseg.control.rules import RULES
from heapseg.control.vocabulary import COUNTERS, REGION_FUNCTIONS, SCALAR_INPUTS, SENSORS, SHAPES


@dataclass(frozen=True)
class Namespace:
    """What a guard may name: the fixed vocabulary plus the file's states and params."""

    states: frozenset[str]
    params: Mapping[str, Value]


def type_of(value: object) -> str:
    if isinstance(value, bool):
        return "bool"
    if isinstance(value, int | float):
        return "num"
    if isinstance(value, str):
        return "str"
    return "any"


def name_type(parts: tuple[str, ...], ns: Namespace, col: int) -> str:
    """The type of a dotted name (num, str, bool), or a GuardError naming what is unknown."""
    root, rest = parts[0], parts[1:]
    roots = [*SCALAR_INPUTS, "counters", "sensor", "rules", "params"]
    if root in SCALAR_INPUTS:
        if rest:
            raise GuardError(f"{root!r} has no fields", col)
        return "str"
    if root == "counters":
        if len(rest) == 2 and rest[0] == "visits":
            if rest[1] not in ns.states:
                raise unknown("state", rest[1], sorted(ns.states), col)
            return "num"
        if len(rest) == 1 and rest[0] in COUNTERS:
            return "num"
        raise unknown("counter", ".".join(rest), [*COUNTERS, "visits.<STATE>"], col)
    if root == "sensor":
        if len(rest) == 1 and rest[0] in SENSORS:
            return "num"
        raise unknown("sensor", ".".join(rest), list(SENSORS), col)
    if root == "params":
        if len(rest) == 1 and rest[0] in ns.params:
            return type_of(ns.params[rest[0]])
        raise unknown("param", ".".join(rest), list(ns.params), col)
    if root == "rules":
        if len(rest) != 2 or rest[0] not in RULES:
            raise unknown("rule", rest[0] if rest else "", list(RULES), col)
        spec = RULES[rest[0]]
        if rest[1] not in spec.params:
            raise unknown(f"parameter of rule {rest[0]}", rest[1], list(spec.params) or ["(none)"], col)
        return type_of(spec.params[rest[1]])
    raise unknown("name", ".".join(parts), roots, col)


def check(node: Node, ns: Namespace) -> str:
    if isinstance(node, Lit):
        return type_of(node.value)
    if isinstance(node, Name):
        return name_type(node.parts, ns, node.col)
    if isinstance(node, Call):
        if node.func not in REGION_FUNCTIONS:
            raise unknown("function", node.func, list(REGION_FUNCTIONS), node.col)
        for key, arg in node.kwargs:
            if key != "shape":
                raise GuardError(f"{node.func}() takes only shape=..., not {key!r}", arg.col)
            if not (isinstance(arg, Lit) and arg.value in SHAPES):
                raise GuardError(f"shape must be one of {', '.join(repr(s) for s in SHAPES)}", arg.col)
        return "num"
    if isinstance(node, ListLit):
        for item in node.items:
            check(item, ns)
        return "list"
    if isinstance(node, Unary):
        t = check(node.operand, ns)
        want = "bool" if node.op == "not" else "num"
        if t != want:
            raise GuardError(f"{node.op!r} needs a {WORD[want]}, got a {WORD[t]}", node.col)
        return want
    lt, rt = check(node.left, ns), check(node.right, ns)
    if node.op in ("and", "or"):
        for t, side in ((lt, node.left), (rt, node.right)):
            if t != "bool":
                hint = " (write e.g. graspable() > 0)" if t == "num" else ""
                raise GuardError(f"{node.op!r} needs true/false conditions, got a {WORD[t]}{hint}", side.col)
        return "bool"
    if node.op in ("in", "not in"):
        if rt not in ("list", "str"):
            raise GuardError(f"{node.op!r} needs a [list] or a string on its right", node.right.col)
        _check_state_literals(node.left, node.right, ns)
        return "bool"
    if node.op in ("==", "!="):
        if "list" in (lt, rt) or (lt != rt and "any" not in (lt, rt)):
            raise GuardError(f"{node.op!r} compares a {WORD[lt]} with a {WORD[rt]}", node.col)
        _check_state_literals(node.left, node.right, ns)
        _check_state_literals(node.right, node.left, ns)
        return "bool"
    if lt != "num" or rt != "num":
        raise GuardError(f"{node.op!r} needs numbers, got a {WORD[lt]} and a {WORD[rt]}", node.col)
    return "bool" if node.op in COMPARE else "num"


WORD = {"num": "number", "str": "string", "bool": "true/false", "list": "list", "any": "value"}


def _check_state_literals(name: Node, lits: Node, ns: Namespace) -> None:
    """`scene == 'AMBIGUOS'` is a typo the loader should catch: state literals must name states."""
    if not (isinstance(name, Name) and name.parts[0] in ("scene", "previous_scene", "state")):
        return
    items = lits.items if isinstance(lits, ListLit) else (lits,)
    allowed = ns.states | {"none"}
    for item in items:
        if isinstance(item, Lit) and isinstance(item.value, str) and item.value not in allowed:
            raise unknown("state", item.value, sorted(ns.states), item.col)
