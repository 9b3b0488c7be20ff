"""`Guard`, a parsed and checked guard, and `parse_guard`, the one way to make one from text."""

from __future__ import annotations

from dataclasses import dataclass, field

from heapseg.control.guards.bounds import bounded_counters
from heapseg.control.guards.check import WORD, Namespace, check
from heapseg.control.guards.errors import GuardError, GuardEvalError, shorten
from heapseg.control.guards.evaluate import Inputs, evaluate
from heapseg.control.guards.parser import parse
from heapseg.control.guards.tree import Lit, Name, Node, Value, leaves


@dataclass(frozen=True)
class Guard:
    """A parsed, checked guard."""

    text: str
    tree: Node = field(repr=False)

    @property
    def names(self) -> tuple[str, ...]:
        """Every name and call the guard reads, in source order, without duplicates."""
        return tuple(dict.fromkeys(leaf.key for leaf in leaves(self.tree)))

    def read(self, inputs: Inputs) -> dict[str, Value]:
        """The value of every name and call the guard reads."""
        reads: dict[str, Value] = {}
        for leaf in leaves(self.tree):
            if leaf.key in reads:
                continue
            if isinstance(leaf, Name):
                reads[leaf.key] = inputs.value(leaf.parts)
            else:
                shape = next((v.value for k, v in leaf.kwargs if k == "shape" and isinstance(v, Lit)), None)
                reads[leaf.key] = inputs.count(leaf.func, str(shape) if shape is not None else None)
        return reads

    def evaluate(self, inputs: Inputs) -> tuple[bool, dict[str, Value]]:
        """(truth value, the values read). Raises GuardEvalError on a run-time failure."""
        reads = self.read(inputs)
        try:
            result = evaluate(self.tree, reads)
        except TypeError as exc:  # e.g. a missing param type at run time; cannot happen after check()
            raise GuardEvalError(str(exc)) from exc
        except ArithmeticError as exc:  # a huge int read (a param) mixed with a float: too large to convert
            raise GuardEvalError(f"{exc} in {shorten(self.text, 80)}") from exc
        return bool(result), reads

    def bounded_counters(self) -> frozenset[str]:
        """Counters the guard bounds from above: it can only hold while ``counters.X`` is below a bound.

        Conjunctions are followed (``a and b`` bounds what either side bounds); a comparison bounds X when
        it is ``counters.X < e``, ``<= e``, ``== e``, ``e > counters.X``, ``e >= counters.X`` or
        ``not (counters.X >= e)``, with ``e`` free of counters; ``counters.X + counters.Y < e`` bounds both.
        Used by the verifier's cycle check.
        """
        return bounded_counters(self.tree)


def parse_guard(text: str, ns: Namespace) -> Guard:
    """Parse and check a guard; raises GuardError with a column (and a line, in a guard of several lines)."""
    if not isinstance(text, str):
        raise GuardError(f"a guard must be text, not {type(text).__name__}")
    try:
        tree = parse(text)
        kind = check(tree, ns)
        if kind != "bool":
            hint = " (write e.g. graspable() > 0)" if kind == "num" else ""
            raise GuardError(f"a guard must be a true/false condition, this is a {WORD[kind]}{hint}", 1)
    except GuardError as exc:
        raise exc.located(text) from None
    return Guard(text, tree)
