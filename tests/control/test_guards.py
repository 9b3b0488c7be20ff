"""The guard language: parsing, precedence, names read, refusals, bounds."""

from __future__ import annotations

import builtins
from typing import Any

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from heapseg.control.guards import Guard, GuardError, GuardEvalError, Value, parse_guard

from ._guards import NS, FakeInputs


def ev(text: str, **values: Any) -> bool:
    return parse_guard(text, NS).evaluate(FakeInputs(**values))[0]


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("true or false and false", True),  # and binds tighter than or
        ("(true or false) and false", False),
        ("not false and false", False),  # not binds tighter than and
        ("not (false and false)", True),
        ("1 + 2 * 3 == 7", True),
        ("-2 < -1", True),
        ("10 / 4 == 2.5", True),
        ("scene in ['AMBIGUOUS', 'UNSTABLE']", False),
        ("scene not in ['AMBIGUOUS', 'UNSTABLE']", True),
        ("topmost(shape='tube') == 1", True),
        ("regions() > topmost() and graspable() >= 1", True),
        ("params.limit == 3 and params.flag", True),
        ("counters.shakes < rules.ambiguous_global_then_local.max_shakes", True),
        ("True and not False", True),
        ('outcome == "slipped"', False),
    ],
)
def test_evaluation_and_precedence(text: str, expected: bool) -> None:
    assert ev(text, scene="OVERLAPPED") is expected


@pytest.mark.parametrize(
    ("text", "value"),
    [("3", 3), ("3.0", 3.0), (".5", 0.5), ("1e3", 1000.0), ("2.5E-1", 0.25), ("0.000", 0.0), ("007", 7)],
)
def test_number_literals(text: str, value: float) -> None:
    guard = parse_guard(f"{text} == params.limit", NS)
    literal = guard.tree.left  # type: ignore[union-attr]
    assert literal.value == value
    assert type(literal.value) is type(value)


def test_names_read_are_recorded() -> None:
    guard = parse_guard(
        "counters.shakes < params.limit and (scene == 'AMBIGUOUS' or topmost(shape='tube') > 0)", NS
    )
    assert guard.names == ("counters.shakes", "params.limit", "scene", "topmost(shape='tube')")
    values: dict[str, Value] = {"counters.shakes": 1, "scene": "OVERLAPPED"}
    ok, reads = guard.evaluate(FakeInputs(**values))
    assert ok
    assert reads == {
        "counters.shakes": 1,
        "params.limit": 3,
        "scene": "OVERLAPPED",
        "topmost(shape='tube')": 1,
    }


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("__import__('os')", "may not start with '_'"),
        ("().__class__", "may not start with '_'"),
        ("()", "unexpected ')'"),
        ("''.join(['a'])", "unexpected '.'"),
        ("scene.__class__", "may not start with '_'"),
        ("scene.upper()", "only plain functions can be called"),
        ("counters.shakes.real > 0", "unknown counter"),
        ("open('x') == 1", "unknown function 'open'"),
        ("eval('1') == 1", "unknown function 'eval'"),
        ("lambda: 1", "unexpected character ':'"),
        ("1 if true else 2", "unexpected 'if'"),
        ("x = 1", "unexpected '='"),
        ("true; false", "unexpected character ';'"),
        ("counters.shakes <", "unexpected 'end of guard'"),
        ("1 < 2 < 3", "cannot be chained"),
        ("counters.shake < 2", "did you mean 'shakes'"),
        ("sensor.wrist_forc > 1", "did you mean 'wrist_force'"),
        ("params.nope > 1", "unknown param 'nope'"),
        ("rules.no_repeat.y > 1", "unknown parameter of rule no_repeat"),
        ("rules.no_such_rule.x > 1", "unknown rule"),
        ("counters.visits.NOWHERE > 0", "unknown state 'NOWHERE'"),
        ("scene == 'AMBIGUOS'", "did you mean 'AMBIGUOUS'"),
        ("graspable()", "must be a true/false condition"),
        ("graspable() and true", "needs true/false conditions"),
        ("scene < 3", "needs numbers"),
        ("scene == 3", "compares a string with a number"),
        ("regions(kind='flat') > 0", "takes only shape"),
        ("regions(shape='sphere') > 0", "shape must be one of"),
        ("regions('flat') > 0", "keyword arguments only"),
        ("", "empty guard"),
        ("`ls`", "unexpected character"),
    ],
)
def test_refusals_are_clean_errors(text: str, message: str) -> None:
    with pytest.raises(GuardError) as info:
        parse_guard(text, NS)
    assert message in str(info.value)


def test_error_has_column() -> None:
    with pytest.raises(GuardError) as info:
        parse_guard("counters.shakes < 2 and bogus > 1", NS)
    assert info.value.column == 25


def test_never_uses_eval_exec_or_compile(monkeypatch: pytest.MonkeyPatch) -> None:
    def refuse(*_: object, **__: object) -> None:
        raise AssertionError("eval/exec/compile called")

    for name in ("eval", "exec", "compile", "__import__"):
        monkeypatch.setattr(builtins, name, refuse)
    guard = parse_guard("counters.shakes < params.limit and scene in ['AMBIGUOUS'] or not regions() > 2", NS)
    assert guard.evaluate(FakeInputs(scene="AMBIGUOUS"))[0] is True
    with pytest.raises(GuardError):
        parse_guard("__import__('os').system('true')", NS)


def test_division_by_zero_is_a_runtime_guard_error() -> None:
    guard = parse_guard("1 / params.zero > 0", NS)
    with pytest.raises(GuardEvalError):
        guard.evaluate(FakeInputs())


def test_nan_sensor_compares_false() -> None:
    guard = parse_guard("sensor.weight > 1 or sensor.weight <= 1", NS)
    assert guard.evaluate(FakeInputs(**{"sensor.weight": float("nan")}))[0] is False


@pytest.mark.parametrize(
    ("text", "bounded"),
    [
        ("counters.shakes < 2", {"shakes"}),
        ("counters.shakes <= params.limit and scene == 'AMBIGUOUS'", {"shakes"}),
        ("params.limit > counters.failures", {"failures"}),
        ("not (counters.repeats >= 3)", {"repeats"}),
        (
            "counters.visits.lost_tool + counters.visits.tool_and_object_lost <= 2",
            {"visits.lost_tool", "visits.tool_and_object_lost"},
        ),
        ("counters.shakes < 2 or scene == 'AMBIGUOUS'", set()),
        ("counters.shakes > 2", set()),
        ("counters.shakes < counters.pushes", set()),
        ("graspable() > 0", set()),
    ],
)
def test_bounded_counters(text: str, bounded: set[str]) -> None:
    assert parse_guard(text, NS).bounded_counters() == bounded


@settings(max_examples=300, deadline=None)
@given(
    st.lists(
        st.sampled_from([*"ab_.()[]'\"=<>!,+-*/ 019", "and ", "or ", "not ", "scene", "regions"]), max_size=20
    ).map("".join)
)
def test_random_text_only_raises_guard_error(text: str) -> None:
    try:
        guard = parse_guard(text, NS)
    except GuardError:
        return
    assert isinstance(guard, Guard)
