"""Hostile guards (issue 12): every one is a GuardError with a position, within the language's bounds.

Each case runs under a stack budget of `STACK` frames, so a parser that recursed once per nesting level or
operand (as it did: 150 parentheses or 1000 `not` ended in RecursionError) fails here.
"""

from __future__ import annotations

import pytest

from heapseg.control.guards import GuardError, GuardEvalError, parse_guard
from heapseg.control.guards.limits import (
    MAX_DEPTH,
    MAX_GUARD_CHARS,
    MAX_NUMBER,
    MAX_OPERANDS,
    MAX_TOKEN_CHARS,
)
from heapseg.errors import HeapsegError

from ._guards import NS, FakeInputs, stack_budget

STACK = 400
"""Frames a parse may use: the deepest guard within the bounds needs about 300."""


def refusal(text: str) -> GuardError:
    with stack_budget(STACK), pytest.raises(GuardError) as info:
        parse_guard(text, NS)
    assert info.value.column is not None
    return info.value


@pytest.mark.parametrize(
    ("text", "message", "column"),
    [
        ("(" * 150 + "true" + ")" * 150, f"nests deeper than {MAX_DEPTH} levels", MAX_DEPTH + 1),
        ("not " * 40 + "true", f"nests deeper than {MAX_DEPTH} levels", 4 * MAX_DEPTH + 1),
        ("-" * 40 + "1 > 0", f"nests deeper than {MAX_DEPTH} levels", MAX_DEPTH + 1),
        ("1 in " + "[" * 40 + "1" + "]" * 40, f"nests deeper than {MAX_DEPTH} levels", 6 + MAX_DEPTH),
        ("regions(shape=" * 40 + "'flat'" + ")" * 40 + " > 0", "nests deeper", 14 * MAX_DEPTH + 1),
        ("not " * 1000 + "true", f"more than {MAX_GUARD_CHARS}", MAX_GUARD_CHARS + 1),
        (" or ".join(["true"] * 2000), f"more than {MAX_GUARD_CHARS}", MAX_GUARD_CHARS + 1),
        ("+".join(["1"] * 2000) + " > 0", f"more than {MAX_GUARD_CHARS}", MAX_GUARD_CHARS + 1),
        ("+".join(["1"] * 100) + " > 0", f"more than {MAX_OPERANDS} operands", 2 * MAX_OPERANDS + 1),
        ("scene in [" + ", ".join(["'EMPTY'"] * 100) + "]", "operands", 11 + 9 * (MAX_OPERANDS - 2)),
        ("1" * 309 + " > 0", f"number longer than {MAX_TOKEN_CHARS}", 1),
        ("counters.shakes < " + "9" * 309, "number longer", 19),
        ("counters.shakes < " + "9" * 20, "too large: whole numbers go up to", 19),
        ("1e309 > 0", "too large to be a finite number", 1),
        ("-1e309 < 0", "too large to be a finite number", 2),
        ("1e99999999 > 0", "too large to be a finite number", 1),
        ("1e-400 > 0", "too small: it rounds to 0", 1),
        ("sensor.weight > nan", "unknown name 'nan'", 17),
        ("sensor.weight < inf", "unknown name 'inf'", 17),
        ("sensor.weight < Infinity", "unknown name 'Infinity'", 17),
        ("sensor.weight < NaN", "unknown name 'NaN'", 17),
        ("outcome == 'ok\x00'", "control, format or surrogate characters, found U+0000", 15),
        ("outcome == '\ud800'", "found U+D800", 13),
        ("outcome == 'ok\u202e'", "found U+202E", 15),  # a bidi override hides what the text says
        ("outcome == 'ok'\x00", "unexpected character '\\x00'", 16),
        ("\udc80 == 1", "unexpected character '\\udc80'", 1),
        ("outcome == 'ok", "string not closed", 12),
        ("outcome == '" + "a" * 100 + "'", f"string longer than {MAX_TOKEN_CHARS}", 12),
        ("a" * 100 + " > 1", f"name longer than {MAX_TOKEN_CHARS}", 1),
        ("scene == 'ÉMPTY'", "unknown state 'ÉMPTY'; did you mean 'EMPTY'", 10),
        ("١ > 0", "unexpected character", 1),  # only ASCII digits are numbers
    ],
)
def test_hostile_guard_is_a_guard_error_at_its_token(text: str, message: str, column: int) -> None:
    error = refusal(text)
    assert message in error.message
    assert error.column == column
    assert str(error).encode("utf-8")  # the message travels as UTF-8 even when the guard cannot


def test_overlong_text_is_refused_before_it_is_tokenized() -> None:
    # Tokenizing would stop at the first NUL (column 1); the length is measured first.
    error = refusal("\x00" * 10**7)
    assert error.column == MAX_GUARD_CHARS + 1
    assert "10000000 characters long" in error.message


def test_bounds_are_inclusive() -> None:
    with stack_budget(STACK):
        parse_guard("(" * MAX_DEPTH + "true" + ")" * MAX_DEPTH, NS)
        parse_guard("not " * MAX_DEPTH + "true", NS)
        parse_guard("+".join(["1"] * (MAX_OPERANDS - 1)) + " > 0", NS)
        parse_guard(f"counters.shakes < {MAX_NUMBER}", NS)
        parse_guard("counters.shakes < 1e308 and sensor.weight > 5e-324", NS)
        parse_guard(f"outcome == '{'a' * (MAX_TOKEN_CHARS - 2)}'", NS)
        text = " or ".join(["outcome == 'ok'"] * (MAX_OPERANDS // 2))
        parse_guard(text.ljust(MAX_GUARD_CHARS), NS)


@pytest.mark.parametrize(
    ("text", "line", "column"),
    [
        ("counters.shakes < 2\nand bogus > 1", 2, 5),
        ("counters.shakes < 2\n  and (\n    scene == 'AMBIGUOS')", 3, 14),
        ("true and\n" + "(" * 40 + "true" + ")" * 40, 2, MAX_DEPTH + 1),
        ("true\n", None, None),
    ],
)
def test_errors_in_a_guard_of_several_lines_name_line_and_column(
    text: str, line: int | None, column: int | None
) -> None:
    if line is None:
        assert parse_guard(text, NS)
        return
    error = refusal(text)
    assert (error.line, error.column) == (line, column)
    assert str(error).endswith(f"(line {line}, column {column})")


def test_one_line_errors_keep_the_column_only() -> None:
    error = refusal("counters.shakes < 2 and bogus > 1")
    assert (error.line, error.column) == (None, 25)
    assert str(error).endswith("(column 25)")


@pytest.mark.parametrize("text", [None, 5, b"true", ["true"]])
def test_a_guard_that_is_not_text_is_a_guard_error(text: object) -> None:
    with pytest.raises(GuardError, match="a guard must be text"):
        parse_guard(text, NS)  # type: ignore[arg-type]


def test_guard_errors_are_heapseg_errors() -> None:
    assert issubclass(GuardError, HeapsegError)
    assert issubclass(GuardEvalError, HeapsegError)


def test_huge_finite_values_at_run_time_are_no_crash() -> None:
    guard = parse_guard("counters.actions * 1e308 > 1 and sensor.weight * 1e308 * 1e308 > 0", NS)
    ok, reads = guard.evaluate(FakeInputs(**{"counters.actions": 5, "sensor.weight": 1e308}))
    assert ok is True  # inf > 1 and inf > 0
    assert reads["counters.actions"] == 5
    infinite_difference = parse_guard("sensor.weight * 1e308 - sensor.weight * 1e308 == 0", NS)
    assert (
        infinite_difference.evaluate(FakeInputs(**{"sensor.weight": 1e308}))[0] is False
    )  # inf - inf is NaN
    assert parse_guard("1 / params.tiny / params.tiny > 0", NS).evaluate(FakeInputs())[0] is True


@pytest.mark.parametrize("text", ["params.huge * 1.5 > 0", "params.huge / 3 > 0", "params.huge + 0.5 > 0"])
def test_a_huge_integer_mixed_with_a_float_is_a_run_time_guard_error(text: str) -> None:
    guard = parse_guard(text, NS)
    with pytest.raises(GuardEvalError, match="too large"):
        guard.evaluate(FakeInputs())


def test_huge_integers_alone_stay_exact() -> None:
    assert parse_guard("params.huge * params.huge > params.huge", NS).evaluate(FakeInputs())[0] is True
