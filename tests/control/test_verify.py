"""The verifier: shipped strategies pass; each defect is caught; the command's exit codes."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import pytest

from heapseg.control import load_strategy, verify, verify_command

from ._world import strategy

ROOT = Path(__file__).resolve().parents[2]
SHIPPED = sorted((ROOT / "strategies").glob("*.yaml"))

# A tiny correct strategy: look, pick whatever is there, recover from every pick failure (look or stop).
GOOD = """
rules: {no_repeat: true}
transitions:
  - {from: START, action: look}
  - {from: "@scene", action: pick}
  - {from: "@scene", action: stop, priority: -1}
  - {from: [sensor_damaged, tool_and_object_lost, lost_tool], action: stop}
  - {from: [lost_object_above_workspace, lost_object_away_from_workspace, unable_to_reach_object,
            unable_to_pick], action: look}
  - {from: EMPTY, action: stop}
"""


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.stem)
def test_shipped_strategies_verify(path: Path) -> None:
    report = verify(load_strategy(path))
    assert report.ok, report.format()
    assert all(c.ok for c in report.checks), report.format()
    assert set(report.fatal) == {"sensor_damaged", "unable_to_get_tool"}


def test_good_minimal_strategy() -> None:
    report = verify(strategy(GOOD))
    assert report.ok, report.format()


def test_unreachable_state() -> None:
    body = GOOD + "  - {from: unable_to_push, action: look}\n" + "states: {unable_to_push: pathological}\n"
    report = verify(strategy(body))
    assert not report.check("reachable").ok
    assert "unable_to_push" in report.check("reachable").summary


def test_deadlock_pathological_state_without_recovery() -> None:
    body = GOOD.replace("unable_to_reach_object,\n            unable_to_pick]", "unable_to_reach_object]")
    report = verify(strategy(body))
    dead = report.check("deadlock")
    assert not dead.ok
    assert any(
        d.startswith("unable_to_pick: no outgoing transition") and "-pick-> unable_to_pick" in d
        for d in dead.details
    )
    assert not report.ok


def test_goal_unreachable() -> None:
    body = """
    transitions:
      - {from: START, action: look}
      - {from: "@scene", action: stop}
      - {from: EMPTY, action: stop}
    """
    report = verify(strategy(body))
    goal = report.check("goal")
    assert not goal.ok
    assert "DISPERSED" in goal.summary and "START" not in goal.summary


def test_unbounded_cycle_and_its_bounded_version() -> None:
    body = """
    transitions:
      - {from: START, action: look}
      - {from: "@scene", action: shake, WHEN}
      - {from: "@scene", action: pick}
      - {from: "@pathological", action: stop}
      - {from: EMPTY, action: stop}
    """
    report = verify(strategy(body.replace(", WHEN", "")))
    cycles = report.check("cycles")
    assert not cycles.ok and report.cycles
    assert any("-shake->" in edge for cyc in report.cycles for edge in cyc)
    assert "FAIL" in report.format()
    bounded = verify(strategy(body.replace("WHEN", "when: 'counters.shakes < 3'")))
    assert bounded.check("cycles").ok, bounded.format()
    # Without rule 1 a pick into a pathological state is no progress; here those states only stop.
    assert bounded.ok


def test_rule_bounds_count_for_cycles() -> None:
    body = """
    rules: RULES
    transitions:
      - {from: START, action: look}
      - {from: [AMBIGUOUS, UNSTABLE], action: shake}
      - {from: "@scene", action: pick}
      - {from: unable_to_pick, action: pick}
      - {from: "@pathological", action: stop, priority: -1}
      - {from: EMPTY, action: stop}
    """
    bare = verify(strategy(body.replace("RULES", "{}")))
    assert not bare.check("cycles").ok
    loops = {edge for cyc in bare.cycles for edge in cyc}
    assert "unable_to_pick -pick-> unable_to_pick" in loops
    ruled = verify(
        strategy(
            body.replace(
                "RULES", "{no_repeat: true, ambiguous_global_then_local: true, unstable_global: true}"
            )
        )
    )
    assert ruled.check("cycles").ok, ruled.format()


def test_unknown_names_in_a_strategy_built_in_code() -> None:
    s = strategy(GOOD)
    bad = dataclasses.replace(s.transitions[1], targets=(*s.transitions[1].targets, "NOWHERE"), action="grab")
    s2 = dataclasses.replace(s, transitions=(s.transitions[0], bad, *s.transitions[2:]))
    names = verify(s2).check("names")
    assert not names.ok
    assert any("unknown state 'NOWHERE'" in d for d in names.details)
    assert any("unknown action 'grab'" in d for d in names.details)


def test_fallback_is_a_warning() -> None:
    body = GOOD.replace('  - {from: "@scene", action: stop, priority: -1}\n', "")
    report = verify(strategy(body))
    assert not report.check("fallback").ok and report.check("fallback").warning
    assert report.ok
    assert "WARN" in report.format()


def test_verify_command_exit_codes(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert verify_command(str(SHIPPED[0])) == 0
    out = capsys.readouterr().out
    assert "[ok  ] cycles" in out and "verified: ok" in out and "pathological:" in out

    failing = tmp_path / "failing.yaml"
    failing.write_text(
        "format: heapseg-strategy/1\nname: f\ninitial: START\ntransitions:\n"
        "  - {from: START, action: look}\n  - {from: '@scene', action: look}\n"
    )
    assert verify_command(str(failing)) == 1
    out = capsys.readouterr().out
    assert "[FAIL] cycles" in out and "among DISPERSED, OVERLAPPED" in out and "verified: FAILED" in out

    broken = tmp_path / "broken.yaml"
    broken.write_text("format: heapseg-strategy/1\nname: [\n")
    assert verify_command(str(broken)) == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    assert captured.err.startswith(f"error: {broken}: line ") and "Traceback" not in captured.err


def _strategy_1_with(entry: str) -> str:
    """Strategy 1's text with `entry` added before its error recovery."""
    text = (ROOT / "strategies/strategy-1.yaml").read_text()
    marker = "  # --- error recovery"
    assert marker in text
    return text.replace(marker, entry + marker)


def test_a_shake_that_nothing_but_the_action_budget_bounds_is_a_warning(tmp_path: Path) -> None:
    """Issue 14, defect 15: a shake with no guard out of a failure state passed every check ("6 checks
    hold"), though rule 1 bounds picks of one object and a shake moves the objects: only the action budget
    ends a pick, fail, shake, pick... loop."""
    from heapseg.control import parse_strategy

    unguarded = "  - {from: unable_to_pick, action: shake, priority: 1, note: shake it loose}\n"
    report = verify(parse_strategy(_strategy_1_with(unguarded), "s.yaml"))
    shakes = report.check("shakes")
    assert report.ok and shakes.warning and not shakes.ok, report.format()
    (detail,) = shakes.details
    assert "transitions[" in detail and "line " in detail and "unable_to_pick" in detail
    assert "only the action budget (counters.actions >= params.max_actions) stops it" in detail
    assert "[WARN] shakes" in report.format()

    guarded = unguarded.replace("priority: 1", "priority: 1, when: counters.shakes < 2")
    assert verify(parse_strategy(_strategy_1_with(guarded), "s.yaml")).check("shakes").ok
    # Rule 5 bounds shakes in AMBIGUOUS without a guard: no warning.
    ruled = "  - {from: AMBIGUOUS, action: shake, priority: 1}\n"
    assert verify(parse_strategy(_strategy_1_with(ruled), "s.yaml")).check("shakes").ok
