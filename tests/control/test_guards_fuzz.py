"""Generated guards, hostile and well-formed: parsing ends in a Guard or a GuardError, nothing else.

Three generators: token soup (fragments of the language mixed with hostile characters and numbers), nests
(deep wrappers around long operand chains, crossing `MAX_DEPTH` and `MAX_OPERANDS`), and well-typed guards
that evaluate against huge, infinite and NaN readings. Each property runs `QUICK` examples by default and
`THOROUGH` under ``pytest -m fuzz``; every parse runs under the hostile tests' stack budget.
"""

from __future__ import annotations

import pytest
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st

from heapseg.control.guards import Guard, GuardError, GuardEvalError, parse_guard
from heapseg.control.guards.limits import MAX_DEPTH, MAX_GUARD_CHARS, MAX_OPERANDS

from ._guards import HOSTILE_NUMBERS, NS, HostileInputs, stack_budget
from .test_guards_hostile import STACK

QUICK = 120
THOROUGH = 3000
SETTINGS = {"deadline": None, "suppress_health_check": [HealthCheck.too_slow, HealthCheck.data_too_large]}

NAMES = ["scene", "state", "outcome", "tool", "counters.shakes", "counters.visits.AMBIGUOUS", "sensor.weight"]
NAMES += [
    "params.limit",
    "params.flag",
    "rules.no_repeat.x",
    "regions()",
    "topmost(shape='tube')",
    "nan",
    "inf",
]
NUMBERS = ["0", "1", "2.5", ".5", "1e3", "1e308", "1e309", "1e-400", "9" * 20, "9" * 309, "0x1", "1_0"]
STRINGS = ["'AMBIGUOUS'", "'EMPTY'", '"ok"', "'none'", "'\x00'", "'\ud800'", "'\u202e'", "'unclosed", "''"]
SYMBOLS = [
    *"()[],.=<>!+-*/'\"_;:`\\",
    "==",
    "!=",
    "<=",
    ">=",
    " ",
    "\n",
    "\t",
    "\r",
    "\x00",
    "\ud800",
    "é",
    "١",
]
KEYWORDS = ["and ", "or ", "not ", " in ", " not in ", "true", "false", "True", "None", "__class__", "lambda"]


def soup() -> st.SearchStrategy[str]:
    """Fragments of the language in any order, with hostile characters and any character at all."""
    fragment = st.one_of(
        st.sampled_from(NAMES + NUMBERS + STRINGS + SYMBOLS + KEYWORDS),
        st.characters(exclude_categories=()),  # surrogates and controls included
        st.text(max_size=4),
    )
    return st.lists(fragment, max_size=60).map("".join)


WRAPPERS = [("(", ")"), ("[", "]"), ("regions(shape=", ")"), ("not (", ")"), ("-(", ")")]
"""Each opens with a bracket, so any stack of them is syntax the parser reads down to its depth bound."""
ARITHMETIC = [" + ", " - ", " * ", " / "]
LOGIC = [" and ", " or "]
COMPARISON = [" < ", " <= ", " > ", " >= ", " == ", " != ", " in ", " not in "]


@st.composite
def nest(draw: st.DrawFn) -> str:
    """Operand chains under stacks of wrappers, repeated and joined: deep and long at once."""
    parts = []
    for _ in range(draw(st.integers(1, 3))):
        depth, length = draw(st.integers(0, 50)), draw(st.integers(1, 90))
        wrappers = draw(st.lists(st.sampled_from(WRAPPERS), min_size=depth, max_size=depth))
        operands = draw(
            st.lists(st.sampled_from(NAMES + NUMBERS[:6] + STRINGS[:4]), min_size=length, max_size=length)
        )
        family = draw(st.sampled_from([ARITHMETIC, LOGIC, ARITHMETIC + LOGIC + COMPARISON]))
        ops = draw(st.lists(st.sampled_from(family), min_size=len(operands), max_size=len(operands)))
        chain = operands[0] + "".join(op + x for op, x in zip(ops, operands[1:], strict=False))
        if family is ARITHMETIC and draw(st.booleans()):
            chain += draw(st.sampled_from(COMPARISON)) + draw(st.sampled_from(NAMES + NUMBERS[:6]))
        parts.append("".join(w for w, _ in wrappers) + chain + "".join(c for _, c in reversed(wrappers)))
    return draw(st.sampled_from(LOGIC)).join(parts)


NUMERIC = ["counters.shakes", "counters.actions", "sensor.weight", "sensor.wrist_force", "regions()"]
NUMERIC += [
    "graspable(shape='flat')",
    "params.limit",
    "params.huge",
    "params.tiny",
    "1e308",
    "5e-324",
    "0",
    "3",
]

Sized = tuple[str, int, int]
"""A generated guard with its operand count and nesting depth, counted as the parser counts them."""


def _join(left: Sized, op: str, right: Sized, wrap: bool = False) -> Sized:
    text = f"{left[0]}{op}{right[0]}"
    depth = max(left[2], right[2])
    return (f"({text})", left[1] + right[1], depth + 1) if wrap else (text, left[1] + right[1], depth)


def _operands_in(name: str) -> int:
    """The parser counts a call's literal arguments as operands too: graspable(shape='flat') is two."""
    return 1 + name.count("'") // 2


def _depth_in(name: str) -> int:
    """The parser nests a call's arguments one level down: regions() is depth 1."""
    return 1 if "(" in name else 0


def typed() -> st.SearchStrategy[Sized]:
    """Guards that type-check: numeric sums compared, joined with and / or / not, sized as they grow."""
    number: st.SearchStrategy[Sized] = st.recursive(
        st.sampled_from(NUMERIC).map(lambda name: (name, _operands_in(name), _depth_in(name))),
        lambda inner: st.one_of(
            st.builds(_join, inner, st.sampled_from(ARITHMETIC), inner),
            inner.map(lambda x: (f"-({x[0]})", x[1], x[2] + 2)),  # the minus and the parenthesis
        ),
        max_leaves=40,
    )
    comparison = st.builds(
        _join, number, st.sampled_from([" < ", " <= ", " > ", " >= ", " == ", " != "]), number
    )
    condition = st.recursive(
        comparison,
        lambda inner: st.one_of(
            st.builds(_join, inner, st.sampled_from(LOGIC), inner, st.just(True)),
            inner.map(lambda x: (f"not {x[0]}", x[1], x[2] + 1)),
        ),
        max_leaves=20,
    )
    # Grown past the bounds now and then: nested under many `not (...)`, or repeated many times.
    return st.one_of(
        condition,
        st.builds(_deepen, condition, st.integers(1, MAX_DEPTH // 2 + 4)),
        st.builds(_repeat, condition, st.integers(2, MAX_OPERANDS // 2 + 4)),
    )


def _deepen(sized: Sized, times: int) -> Sized:
    text, operands, depth = sized
    return "not (" * times + text + ")" * times, operands, depth + 2 * times


def _repeat(sized: Sized, times: int) -> Sized:
    text, operands, depth = sized
    return " and ".join([f"({text})"] * times), operands * times, depth + 1


def parses_or_refuses(text: str) -> Guard | None:
    """The guard, or None after a GuardError that points inside the text; anything else fails the test."""
    try:
        with stack_budget(STACK):
            return parse_guard(text, NS)
    except GuardError as error:
        assert error.column is not None
        if error.line is None:
            assert 1 <= error.column <= min(len(text), MAX_GUARD_CHARS) + 1
        else:
            lines = text.split("\n")
            assert 1 <= error.line <= len(lines)
            assert 1 <= error.column <= len(lines[error.line - 1]) + 1
        str(error).encode("utf-8")  # a message with a lone surrogate could not be sent to the browser
        return None


def evaluates_or_fails_cleanly(guard: Guard) -> None:
    for number in HOSTILE_NUMBERS:
        try:
            with stack_budget(STACK):
                ok, _ = guard.evaluate(HostileInputs(number))
        except GuardEvalError:
            continue
        assert isinstance(ok, bool)


@settings(max_examples=QUICK, **SETTINGS)  # type: ignore[arg-type]
@given(soup())
@example("(" * 150 + "true" + ")" * 150)
@example("not " * 1000 + "true")
@example(" or ".join(["counters.shakes < 1"] * 2000))
@example("1" * 309 + " > 0")
@example("scene == '\ud800' or outcome == '\x00'")
def test_token_soup_parses_or_is_refused(text: str) -> None:
    if (guard := parses_or_refuses(text)) is not None:
        evaluates_or_fails_cleanly(guard)


@pytest.mark.fuzz
@settings(max_examples=THOROUGH, **SETTINGS)  # type: ignore[arg-type]
@given(soup())
def test_token_soup_parses_or_is_refused_thoroughly(text: str) -> None:
    if (guard := parses_or_refuses(text)) is not None:
        evaluates_or_fails_cleanly(guard)


@settings(max_examples=QUICK, **SETTINGS)  # type: ignore[arg-type]
@given(nest())
def test_deep_and_long_guards_parse_or_are_refused(text: str) -> None:
    if (guard := parses_or_refuses(text)) is not None:
        evaluates_or_fails_cleanly(guard)


@pytest.mark.fuzz
@settings(max_examples=THOROUGH, **SETTINGS)  # type: ignore[arg-type]
@given(nest())
def test_deep_and_long_guards_parse_or_are_refused_thoroughly(text: str) -> None:
    if (guard := parses_or_refuses(text)) is not None:
        evaluates_or_fails_cleanly(guard)


def typed_guard_holds(sized: Sized) -> None:
    """A well-typed guard parses exactly when it is within the bounds, and then evaluates cleanly."""
    text, operands, depth = sized
    guard = parses_or_refuses(text)
    within = len(text) <= MAX_GUARD_CHARS and operands <= MAX_OPERANDS and depth <= MAX_DEPTH
    assert (guard is not None) == within, f"{len(text)} characters, {operands} operands, depth {depth}"
    if guard is not None:
        evaluates_or_fails_cleanly(guard)


@settings(max_examples=QUICK, **SETTINGS)  # type: ignore[arg-type]
@given(typed())
@example(_deepen(("not (counters.shakes < -(-(-(-(regions())))))", 2, 11), 11))  # a call is a level: depth 33
def test_well_typed_guards_parse_within_the_bounds_and_evaluate(sized: Sized) -> None:
    typed_guard_holds(sized)


@pytest.mark.fuzz
@settings(max_examples=THOROUGH, **SETTINGS)  # type: ignore[arg-type]
@given(typed())
def test_well_typed_guards_parse_within_the_bounds_and_evaluate_thoroughly(sized: Sized) -> None:
    typed_guard_holds(sized)
