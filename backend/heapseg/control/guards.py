"""Guard expressions: a tiny declarative language, parsed and interpreted here (never eval).

Grammar (lowest precedence first)::

    expr    := and_ ('or' and_)*
    and_    := not_ ('and' not_)*
    not_    := 'not' not_ | cmp
    cmp     := sum (('=='|'!='|'<'|'<='|'>'|'>='|'in'|'not' 'in') sum)?     (no chaining)
    sum     := prod (('+'|'-') prod)*
    prod    := unary (('*'|'/') unary)*
    unary   := '-' unary | atom
    atom    := NUMBER | 'string' | true | false | name | call | '[' [expr (',' expr)*] ']' | '(' expr ')'
    name    := IDENT ('.' IDENT)*
    call    := IDENT '(' [IDENT '=' expr (',' IDENT '=' expr)*] ')'

Identifiers may not start with an underscore; only whitelisted names and functions resolve (see
`heapseg.control.vocabulary`), and `check` rejects anything else before a guard is ever evaluated. Evaluation
walks the tree with a fixed set of operators: a guard can read inputs and compute a truth value, nothing more.
"""

from __future__ import annotations

import difflib
import re
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any, Protocol

from heapseg.control.rules import RULES
from heapseg.control.vocabulary import COUNTERS, REGION_FUNCTIONS, SCALAR_INPUTS, SENSORS, SHAPES

Value = int | float | str | bool | tuple[Any, ...]


class GuardError(Exception):
    """A guard that cannot be parsed or names something unknown; `column` is 1-based."""

    def __init__(self, message: str, column: int | None = None) -> None:
        self.message = message
        self.column = column
        super().__init__(f"{message} (column {column})" if column is not None else message)


class GuardEvalError(Exception):
    """A guard failed at run time (e.g. division by zero); the engine disables the transition."""


# ------------------------------------------------------------ tokens

_TOKEN = re.compile(
    r"""(?P<ws>\s+)
      |(?P<num>(?:\d+\.\d*|\.\d+|\d+)(?:[eE][+-]?\d+)?)
      |(?P<str>'[^'\n]*'|"[^"\n]*")
      |(?P<ident>[A-Za-z_][A-Za-z0-9_]*)
      |(?P<op>==|!=|<=|>=|[<>()\[\],.=+\-*/])""",
    re.VERBOSE,
)
_KEYWORDS = {"and", "or", "not", "in", "true", "false", "True", "False"}


@dataclass(frozen=True)
class _Tok:
    kind: str  # num, str, ident, kw, op, end
    text: str
    col: int


def _tokenize(text: str) -> list[_Tok]:
    toks: list[_Tok] = []
    pos = 0
    while pos < len(text):
        m = _TOKEN.match(text, pos)
        if m is None:
            raise GuardError(f"unexpected character {text[pos]!r}", pos + 1)
        kind = m.lastgroup or ""
        tok = m.group()
        if kind == "ident":
            if tok.startswith("_"):
                raise GuardError(f"names may not start with '_': {tok!r}", pos + 1)
            if tok in _KEYWORDS:
                kind = "kw"
        if kind != "ws":
            toks.append(_Tok(kind, tok, pos + 1))
        pos = m.end()
    toks.append(_Tok("end", "", len(text) + 1))
    return toks


# ------------------------------------------------------------ tree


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
        inner = ", ".join(f"{k}={_source(v)}" for k, v in self.kwargs)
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

_COMPARE = ("==", "!=", "<", "<=", ">", ">=", "in", "not in")


def _source(node: Node) -> str:
    if isinstance(node, Lit):
        if isinstance(node.value, bool):
            return "true" if node.value else "false"
        return repr(node.value)
    if isinstance(node, Name | Call):
        return node.key
    if isinstance(node, ListLit):
        return "[" + ", ".join(_source(i) for i in node.items) + "]"
    if isinstance(node, Unary):
        return f"not {_source(node.operand)}" if node.op == "not" else f"-{_source(node.operand)}"
    return f"({_source(node.left)} {node.op} {_source(node.right)})"


class _Parser:
    def __init__(self, text: str) -> None:
        self.toks = _tokenize(text)
        self.i = 0

    def peek(self, offset: int = 0) -> _Tok:
        return self.toks[min(self.i + offset, len(self.toks) - 1)]

    def take(self) -> _Tok:
        tok = self.toks[self.i]
        self.i += 1
        return tok

    def accept(self, text: str) -> _Tok | None:
        tok = self.peek()
        if tok.kind in ("op", "kw") and tok.text == text:
            return self.take()
        return None

    def expect(self, text: str) -> _Tok:
        tok = self.accept(text)
        if tok is None:
            got = self.peek()
            raise GuardError(f"expected {text!r}, found {got.text or 'end of guard'!r}", got.col)
        return tok

    def parse(self) -> Node:
        if self.peek().kind == "end":
            raise GuardError("empty guard", 1)
        node = self.or_()
        tok = self.peek()
        if tok.kind != "end":
            raise GuardError(f"unexpected {tok.text!r}", tok.col)
        return node

    def or_(self) -> Node:
        node = self.and_()
        while tok := self.accept("or"):
            node = Binary("or", node, self.and_(), tok.col)
        return node

    def and_(self) -> Node:
        node = self.not_()
        while tok := self.accept("and"):
            node = Binary("and", node, self.not_(), tok.col)
        return node

    def not_(self) -> Node:
        if tok := self.accept("not"):
            return Unary("not", self.not_(), tok.col)
        return self.cmp()

    def _cmp_op(self) -> str | None:
        tok = self.peek()
        if tok.kind == "op" and tok.text in _COMPARE:
            self.take()
            return tok.text
        if tok.kind == "kw" and tok.text == "in":
            self.take()
            return "in"
        if tok.kind == "kw" and tok.text == "not" and self.peek(1).text == "in":
            self.take()
            self.take()
            return "not in"
        return None

    def cmp(self) -> Node:
        node = self.sum()
        col = self.peek().col
        op = self._cmp_op()
        if op is None:
            return node
        node = Binary(op, node, self.sum(), col)
        col = self.peek().col
        if self._cmp_op() is not None:
            raise GuardError("comparisons cannot be chained; join them with 'and'", col)
        return node

    def sum(self) -> Node:
        node = self.prod()
        while (tok := self.accept("+")) or (tok := self.accept("-")):
            node = Binary(tok.text, node, self.prod(), tok.col)
        return node

    def prod(self) -> Node:
        node = self.unary()
        while (tok := self.accept("*")) or (tok := self.accept("/")):
            node = Binary(tok.text, node, self.unary(), tok.col)
        return node

    def unary(self) -> Node:
        if tok := self.accept("-"):
            return Unary("-", self.unary(), tok.col)
        return self.atom()

    def atom(self) -> Node:
        tok = self.take()
        if tok.kind == "num":
            value = float(tok.text)
            return Lit(int(value) if re.fullmatch(r"\d+", tok.text) else value, tok.col)
        if tok.kind == "str":
            return Lit(tok.text[1:-1], tok.col)
        if tok.kind == "kw" and tok.text in ("true", "True", "false", "False"):
            return Lit(tok.text in ("true", "True"), tok.col)
        if tok.kind == "op" and tok.text == "(":
            node = self.or_()
            self.expect(")")
            return node
        if tok.kind == "op" and tok.text == "[":
            items: list[Node] = []
            if not self.accept("]"):
                items.append(self.or_())
                while self.accept(","):
                    items.append(self.or_())
                self.expect("]")
            return ListLit(tuple(items), tok.col)
        if tok.kind == "ident":
            if self.accept("("):
                return self.call(tok)
            parts = [tok.text]
            while self.accept("."):
                nxt = self.take()
                if nxt.kind not in ("ident", "kw"):
                    raise GuardError(
                        f"expected a name after '.', found {nxt.text or 'end of guard'!r}", nxt.col
                    )
                parts.append(nxt.text)
            if self.peek().text == "(":
                raise GuardError(f"only plain functions can be called, not {'.'.join(parts)!r}", tok.col)
            return Name(tuple(parts), tok.col)
        raise GuardError(f"unexpected {tok.text or 'end of guard'!r}", tok.col)

    def call(self, name: _Tok) -> Node:
        if name.text not in REGION_FUNCTIONS:
            raise _unknown("function", name.text, list(REGION_FUNCTIONS), name.col)
        kwargs: list[tuple[str, Node]] = []
        if not self.accept(")"):
            while True:
                key = self.take()
                if key.kind != "ident" or self.peek().text != "=":
                    raise GuardError(
                        f"{name.text}() takes keyword arguments only, e.g. shape='flat'", key.col
                    )
                self.take()
                kwargs.append((key.text, self.or_()))
                if self.accept(")"):
                    break
                self.expect(",")
        return Call(name.text, tuple(kwargs), name.col)


# ------------------------------------------------------------ checking


@dataclass(frozen=True)
class Namespace:
    """What a guard may name: the fixed vocabulary plus the file's states and params."""

    states: frozenset[str]
    params: Mapping[str, Value]


def _type_of(value: object) -> str:
    if isinstance(value, bool):
        return "bool"
    if isinstance(value, int | float):
        return "num"
    if isinstance(value, str):
        return "str"
    return "any"


def _unknown(what: str, name: str, options: Sequence[str], col: int) -> GuardError:
    close = difflib.get_close_matches(name, list(options), n=1)
    hint = f"; did you mean {close[0]!r}?" if close else f"; known: {', '.join(sorted(options))}"
    return GuardError(f"unknown {what} {name!r}{hint}", col)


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
                raise _unknown("state", rest[1], sorted(ns.states), col)
            return "num"
        if len(rest) == 1 and rest[0] in COUNTERS:
            return "num"
        raise _unknown("counter", ".".join(rest), [*COUNTERS, "visits.<STATE>"], col)
    if root == "sensor":
        if len(rest) == 1 and rest[0] in SENSORS:
            return "num"
        raise _unknown("sensor", ".".join(rest), list(SENSORS), col)
    if root == "params":
        if len(rest) == 1 and rest[0] in ns.params:
            return _type_of(ns.params[rest[0]])
        raise _unknown("param", ".".join(rest), list(ns.params), col)
    if root == "rules":
        if len(rest) != 2 or rest[0] not in RULES:
            raise _unknown("rule", rest[0] if rest else "", list(RULES), col)
        spec = RULES[rest[0]]
        if rest[1] not in spec.params:
            raise _unknown(f"parameter of rule {rest[0]}", rest[1], list(spec.params) or ["(none)"], col)
        return _type_of(spec.params[rest[1]])
    raise _unknown("name", ".".join(parts), roots, col)


def _check(node: Node, ns: Namespace) -> str:
    if isinstance(node, Lit):
        return _type_of(node.value)
    if isinstance(node, Name):
        return name_type(node.parts, ns, node.col)
    if isinstance(node, Call):
        if node.func not in REGION_FUNCTIONS:
            raise _unknown("function", node.func, list(REGION_FUNCTIONS), node.col)
        for key, arg in node.kwargs:
            if key != "shape":
                raise GuardError(f"{node.func}() takes only shape=..., not {key!r}", arg.col)
            if not (isinstance(arg, Lit) and arg.value in SHAPES):
                raise GuardError(f"shape must be one of {', '.join(repr(s) for s in SHAPES)}", arg.col)
        return "num"
    if isinstance(node, ListLit):
        for item in node.items:
            _check(item, ns)
        return "list"
    if isinstance(node, Unary):
        t = _check(node.operand, ns)
        want = "bool" if node.op == "not" else "num"
        if t != want:
            raise GuardError(f"{node.op!r} needs a {_WORD[want]}, got a {_WORD[t]}", node.col)
        return want
    lt, rt = _check(node.left, ns), _check(node.right, ns)
    if node.op in ("and", "or"):
        for t, side in ((lt, node.left), (rt, node.right)):
            if t != "bool":
                hint = " (write e.g. graspable() > 0)" if t == "num" else ""
                raise GuardError(f"{node.op!r} needs true/false conditions, got a {_WORD[t]}{hint}", side.col)
        return "bool"
    if node.op in ("in", "not in"):
        if rt not in ("list", "str"):
            raise GuardError(f"{node.op!r} needs a [list] or a string on its right", node.right.col)
        _check_state_literals(node.left, node.right, ns)
        return "bool"
    if node.op in ("==", "!="):
        if "list" in (lt, rt) or (lt != rt and "any" not in (lt, rt)):
            raise GuardError(f"{node.op!r} compares a {_WORD[lt]} with a {_WORD[rt]}", node.col)
        _check_state_literals(node.left, node.right, ns)
        _check_state_literals(node.right, node.left, ns)
        return "bool"
    if lt != "num" or rt != "num":
        raise GuardError(f"{node.op!r} needs numbers, got a {_WORD[lt]} and a {_WORD[rt]}", node.col)
    return "bool" if node.op in _COMPARE else "num"


_WORD = {"num": "number", "str": "string", "bool": "true/false", "list": "list", "any": "value"}


def _check_state_literals(name: Node, lits: Node, ns: Namespace) -> None:
    """`scene == 'AMBIGUOS'` is a typo the loader should catch: state literals must name states."""
    if not (isinstance(name, Name) and name.parts[0] in ("scene", "previous_scene", "state")):
        return
    items = lits.items if isinstance(lits, ListLit) else (lits,)
    allowed = ns.states | {"none"}
    for item in items:
        if isinstance(item, Lit) and isinstance(item.value, str) and item.value not in allowed:
            raise _unknown("state", item.value, sorted(ns.states), item.col)


# ------------------------------------------------------------ evaluation


class Inputs(Protocol):
    """What evaluation reads; the engine provides it."""

    def value(self, parts: tuple[str, ...]) -> Value: ...

    def count(self, func: str, shape: str | None) -> int: ...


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


def _eval(node: Node, reads: Mapping[str, Value]) -> Any:
    if isinstance(node, Lit):
        return node.value
    if isinstance(node, Name | Call):
        return reads[node.key]
    if isinstance(node, ListLit):
        return tuple(_eval(i, reads) for i in node.items)
    if isinstance(node, Unary):
        v = _eval(node.operand, reads)
        return (not v) if node.op == "not" else -v
    if node.op == "and":
        return bool(_eval(node.left, reads)) and bool(_eval(node.right, reads))
    if node.op == "or":
        return bool(_eval(node.left, reads)) or bool(_eval(node.right, reads))
    a, b = _eval(node.left, reads), _eval(node.right, reads)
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
            raise GuardEvalError(f"division by zero in {_source(node)}")
        return a / b
    return _ARITH[node.op](a, b)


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
            result = _eval(self.tree, reads)
        except TypeError as exc:  # e.g. a missing param type at run time; cannot happen after check()
            raise GuardEvalError(str(exc)) from exc
        return bool(result), reads

    def bounded_counters(self) -> frozenset[str]:
        """Counters the guard bounds from above: it can only hold while ``counters.X`` is below a bound.

        Conjunctions are followed (``a and b`` bounds what either side bounds); a comparison bounds X when
        it is ``counters.X < e``, ``<= e``, ``== e``, ``e > counters.X``, ``e >= counters.X`` or
        ``not (counters.X >= e)``, with ``e`` free of counters; ``counters.X + counters.Y < e`` bounds both.
        Used by the verifier's cycle check.
        """
        return frozenset(_bounds(self.tree, False))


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


def parse_guard(text: str, ns: Namespace) -> Guard:
    """Parse and check a guard; raises GuardError with a column."""
    tree = _Parser(text).parse()
    kind = _check(tree, ns)
    if kind != "bool":
        hint = " (write e.g. graspable() > 0)" if kind == "num" else ""
        raise GuardError(f"a guard must be a true/false condition, this is a {_WORD[kind]}{hint}", 1)
    return Guard(text, tree)
