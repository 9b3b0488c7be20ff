"""Which counters a guard bounds from above: the syntactic argument behind the verifier's cycle check."""

from __future__ import annotations

from heapseg.control.guards.tree import Binary, Name, Node, Unary, leaves


def bounded_counters(tree: Node) -> frozenset[str]:
    """Counters `tree` bounds from above (see `Guard.bounded_counters`)."""
    return frozenset(_bounds(tree, False))


def _counters(node: Node) -> set[str]:
    """The counters of ``counters.A`` or a sum ``counters.A + counters.B + ...`` (counters are >= 0)."""
    if isinstance(node, Name) and node.parts[0] == "counters" and len(node.parts) > 1:
        return {".".join(node.parts[1:])}
    if isinstance(node, Binary) and node.op == "+":
        left, right = _counters(node.left), _counters(node.right)
        if left and right:
            return left | right
    return set()


def _no_counters(node: Node) -> bool:
    return not any(isinstance(leaf, Name) and leaf.parts[0] == "counters" for leaf in leaves(node))


def _bounds(node: Node, negated: bool) -> set[str]:
    if isinstance(node, Unary) and node.op == "not":
        return _bounds(node.operand, not negated)
    if isinstance(node, Binary):
        if (node.op == "and" and not negated) or (node.op == "or" and negated):
            return _bounds(node.left, negated) | _bounds(node.right, negated)
        upper = {"<", "<=", "=="} if not negated else {">", ">="}
        lower = {">", ">="} if not negated else {"<", "<="}
        left, right = _counters(node.left), _counters(node.right)
        if left and node.op in upper and _no_counters(node.right):
            return left
        if right and node.op in lower and _no_counters(node.left):
            return right
    return set()
