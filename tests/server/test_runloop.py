"""The run loop and breakpoints: it steps while running and stops, with a reason in the log, at the end,
at a breakpoint or at an error."""

from __future__ import annotations

import pytest
from tests.server._points import point

from heapseg.actions.observer import ActionAborted
from heapseg.control import load_strategy
from heapseg.server import messages as M
from heapseg.server.errors import SessionError
from heapseg.server.runloop import Breakpoints, RunLoop
from heapseg.server.settings import ROOT
from heapseg.server.timeline import Point, Timeline


class FakeStepper:
    """Steps through `script`: a point per step (or an exception to raise)."""

    def __init__(self, script: list[Point | Exception], over: bool = False) -> None:
        self.timeline = Timeline()
        self.timeline.append(point(0, scene_state="OVERLAPPED"))
        self.script, self._over = script, over
        self.halts: list[M.LogEntry | None] = []

    def over(self) -> bool:
        return self._over

    def step_once(self) -> Point:
        item = self.script.pop(0)
        if isinstance(item, Exception):
            raise item
        self.timeline.append(item)
        return item

    def halted(self, entry: M.LogEntry | None) -> None:
        self.halts.append(entry)

    def has_commands(self) -> bool:
        return True  # no pause between steps in tests


def _running(speed: float = 1000.0, breakpoints: Breakpoints | None = None) -> RunLoop:
    loop = RunLoop(speed)
    loop.running = True
    loop.breakpoints = breakpoints or Breakpoints()
    return loop


def test_steps_while_running_and_stops_at_a_state_breakpoint() -> None:
    s = FakeStepper([point(1, "PICK"), point(2, "LOOK"), point(3, "PICK")])
    loop = _running(breakpoints=Breakpoints(states=frozenset({"LOOK"})))
    loop.tick(s)
    assert loop.running and s.halts == []
    loop.tick(s)
    assert not loop.running
    (entry,) = s.halts
    assert entry is not None and entry.kind == "breakpoint" and entry.step == 2 and "LOOK" in entry.text
    loop.tick(s)  # paused: nothing happens
    assert len(s.timeline) == 3


def test_transition_and_scene_change_breakpoints() -> None:
    bp = Breakpoints(transitions=frozenset({4}))
    assert bp.hit(point(1, transition=4), None) and not bp.hit(point(1, transition=5), None)
    change = Breakpoints(scene_change=True)
    before = point(0, scene_state="OVERLAPPED")
    assert change.hit(point(1, scene_state="DISPERSED"), before)
    assert not change.hit(point(1, scene_state="OVERLAPPED"), before)
    assert not change.hit(point(0, scene_state="DISPERSED"), None)


def test_an_error_stops_the_run_and_says_why_an_abandoned_action_stops_it_quietly() -> None:
    s = FakeStepper([RuntimeError("the arm fell off")])
    loop = _running()
    loop.tick(s)
    assert not loop.running
    (entry,) = s.halts
    assert entry is not None and entry.kind == "info" and "run stopped: the arm fell off" in entry.text
    s = FakeStepper([ActionAborted("abandoned")])
    loop = _running()
    loop.tick(s)
    assert not loop.running and s.halts == []


def test_the_end_of_the_episode_stops_the_run() -> None:
    s = FakeStepper([], over=True)
    loop = _running()
    loop.tick(s)
    assert not loop.running and s.halts == [None]


def test_speed_sets_the_pause_between_steps_and_is_bounded() -> None:
    loop = RunLoop(1.0)
    assert loop.pause_between_steps() == pytest.approx(0.25)
    loop.set_speed(100)
    assert loop.pause_between_steps() == 0.0
    for bad in (0.0, 0.01, 5000.0, float("nan"), float("inf")):
        with pytest.raises(SessionError, match=r"speed must be between 0\.05 and 1000"):
            loop.set_speed(bad)
    assert loop.speed == 100


def test_breakpoints_name_only_the_strategys_states_and_transitions() -> None:
    strategy = load_strategy(str(ROOT / "strategies" / "strategy-1.yaml"))
    state = next(iter(strategy.states))
    bp = Breakpoints.checked(strategy, [state], [strategy.transitions[0].index], True)
    assert bp.as_dict() == {
        "states": [state],
        "transitions": [str(strategy.transitions[0].index)],
        "scene_change": ["on"],
    }
    with pytest.raises(SessionError, match="unknown states"):
        Breakpoints.checked(strategy, ["NOWHERE"], [], False)
    with pytest.raises(SessionError, match="no transition t9999 in strategy-1"):
        Breakpoints.checked(strategy, [], [9999], False)


def test_the_scene_change_breakpoint_does_not_stop_at_the_first_look() -> None:
    """Issue 14, defect 15: "pause when the scene state changes" always stopped at the first Look, whose
    scene state follows step 0's "none" (no Look yet): that is no change of the scene."""
    change = Breakpoints(scene_change=True)
    assert not change.hit(point(1, scene_state="OVERLAPPED"), point(0, scene_state="none"))
    s = FakeStepper([point(1, scene_state="OVERLAPPED"), point(2, scene_state="AMBIGUOUS")])
    s.timeline = Timeline()
    s.timeline.append(point(0, scene_state="none"))
    loop = _running(breakpoints=change)
    loop.tick(s)
    assert loop.running, "the first Look is not a change"
    loop.tick(s)
    assert not loop.running
    (entry,) = s.halts
    assert entry is not None and "the scene state changed: OVERLAPPED → AMBIGUOUS" in entry.text


def test_a_breakpoint_on_one_copy_of_an_any_transition_catches_every_copy() -> None:
    strategy = load_strategy(str(ROOT / "strategies" / "strategy-1.yaml"))
    budget = [t for t in strategy.transitions if t.note == "action budget spent"]
    assert len(budget) > 4  # one per state "@any" names
    bp = Breakpoints.checked(strategy, [], [budget[0].index], False)
    assert bp.transitions == {t.index for t in budget}
    last = point(3, state="STOPPED", transition=budget[-1].index)
    assert bp.hit(last, point(2))
    assert bp.why(last, point(2)) == "fired “action budget spent”"
    assert bp.why(point(3, transition=budget[0].index - 1), point(2)) == ""
