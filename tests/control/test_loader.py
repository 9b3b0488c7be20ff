"""The strategy loader: every shipped strategy loads; every bad fixture fails with its line and field."""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

from heapseg.control import load_strategy
from heapseg.control.schema import SCHEMA_PATH, render_schema
from heapseg.control.vocabulary import PATHOLOGICAL_STATES, SCENE_STATES
from heapseg.errors import StrategyError

from ._world import strategy

ROOT = Path(__file__).resolve().parents[2]
SHIPPED = sorted((ROOT / "strategies").glob("*.yaml"))
BAD = sorted((Path(__file__).parent / "bad").glob("*.yaml"))


def test_four_strategies_are_shipped() -> None:
    assert [p.name for p in SHIPPED] == [f"strategy-{i}.yaml" for i in range(1, 5)]


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.stem)
def test_shipped_strategy_loads(path: Path) -> None:
    s = load_strategy(path)
    assert s.initial == "START" and s.goal == "EMPTY"
    assert s.states["EMPTY"].kind == "goal"
    assert {n for n, st in s.states.items() if st.kind == "scene"} == set(SCENE_STATES) - {"EMPTY"}
    assert all(st.kind != "pathological" or n in PATHOLOGICAL_STATES for n, st in s.states.items())
    assert s.rule("no_repeat") is not None
    for key in ("force_limit", "torque_limit", "collision_threshold", "max_actions"):
        assert key in s.params


def test_strategy_1_has_raised_thresholds_and_no_push() -> None:
    s1, s3 = (
        load_strategy(ROOT / "strategies/strategy-1.yaml"),
        load_strategy(ROOT / "strategies/strategy-3.yaml"),
    )
    assert not any(t.action == "push" for t in s1.transitions)
    for key in ("force_limit", "torque_limit", "collision_threshold"):
        assert float(s1.params[key]) > float(s3.params[key])  # type: ignore[arg-type]


def expectations(path: Path) -> tuple[str, str]:
    text = path.read_text()
    where = re.search(r"^# expect-where: (.*)$", text, re.M)
    message = re.search(r"^# expect: (.*)$", text, re.M)
    assert where and message, f"{path.name} needs '# expect-where:' and '# expect:' comments"
    return where.group(1), message.group(1)


@pytest.mark.parametrize("path", BAD, ids=lambda p: p.stem)
def test_bad_file_is_a_strategy_error_with_line_and_field(path: Path) -> None:
    where, message = expectations(path)
    with pytest.raises(StrategyError) as info:
        load_strategy(path)
    err = info.value
    assert err.path == str(path)
    assert err.where.startswith(where), err
    assert message in err.detail, err
    assert str(err).startswith(f"{path}: {where}")


def test_missing_file() -> None:
    with pytest.raises(StrategyError, match="no such file"):
        load_strategy("/nonexistent/strategy.yaml")


def test_published_schema_matches_the_generator() -> None:
    assert SCHEMA_PATH.read_text() == render_schema(), "regenerate: python -m heapseg.control.schema"
    schema = json.loads(SCHEMA_PATH.read_text())
    assert "counters.shakes" in schema["description"]


def test_implicit_states_groups_and_defaults() -> None:
    s = strategy(
        """
        rules: {no_repeat: {x: 5}, topological_acquisition: true}
        transitions:
          - {from: START, action: look}
          - {from: "@scene", action: pick, priority: 2}
          - {from: "@pathological", action: look}
          - {from: EMPTY, action: stop}
        """
    )
    assert s.states["START"].kind == "start" and not s.states["START"].declared
    assert s.states["STOPPED"].kind == "stopped"
    picks = [t for t in s.transitions if t.action == "pick"]
    assert [t.source for t in picks] == ["DISPERSED", "OVERLAPPED", "AMBIGUOUS", "UNSTABLE"]
    assert set(picks[0].targets) == set(SCENE_STATES) | {
        "unable_to_reach_object",
        "unable_to_pick",
        "lost_object_above_workspace",
        "lost_object_away_from_workspace",
        "lost_tool",
        "tool_and_object_lost",
        "sensor_damaged",
    }
    assert sorted(t.source for t in s.transitions if t.action == "look" and t.source != "START") == sorted(
        picks[0].targets[5:]
    )
    assert s.rules["no_repeat"].params == {"x": 5, "tolerance": 0.02}
    assert s.rules["no_repeat"].enabled and s.rules["topological_acquisition"].enabled
    assert not s.rules["acquisition_priority"].enabled
    assert picks[0].priority == 2.0 and picks[0].field == "transitions[1]" and picks[0].line == 8


def test_states_as_a_list_and_narrowed_to() -> None:
    s = strategy(
        """
        states:
          - {name: BEGIN, kind: start}
          - {name: HALT, kind: stopped, note: the end}
        transitions:
          - {from: BEGIN, action: look, to: [DISPERSED, EMPTY]}
          - {from: DISPERSED, action: pick, to: [EMPTY, unable_to_pick]}
          - {from: unable_to_pick, action: stop}
          - {from: EMPTY, action: stop}
        """,
        header="format: heapseg-strategy/1\nname: t\ninitial: BEGIN\n",
    )
    assert s.transitions[0].targets == ("DISPERSED", "EMPTY") and s.transitions[0].explicit_to
    assert s.transitions[2].targets == ("HALT",)
    assert "unable_to_pick" in s.states and "lost_tool" not in s.states


def test_a_bad_guard_is_quoted_short() -> None:
    """A long guard that fails to parse is named by its start, not copied whole into the message."""
    guard = "counters.failures" + " " * 800 + "> nosuchname"
    with pytest.raises(StrategyError) as info:
        strategy(
            f"""
            transitions:
              - {{from: START, action: look, when: "{guard}"}}
              - {{from: EMPTY, action: stop}}
            """
        )
    assert "nosuchname" in info.value.detail
    assert len(info.value.detail) < 300, info.value.detail
