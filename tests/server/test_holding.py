"""The step controls on a real worker and gate, with a fake two-primitive action in place of an episode."""

from __future__ import annotations

from collections.abc import Iterator
from typing import cast

import pytest

from heapseg.actions.outcome import PrimitiveRecord
from heapseg.server import messages as M
from heapseg.server.holding import Stepper
from heapseg.server.stepping import PrimitiveGate
from heapseg.server.worker import Worker


class FakeSession:
    """Counts transitions; each runs the primitives 'approach' then 'grasp' through the gate."""

    def __init__(self) -> None:
        self.gate = PrimitiveGate(lambda held: None)
        self.worker = Worker("test-holding", lambda: None)
        self.steps = 0
        self.primitives: list[str] = []
        self.stepper = Stepper(self.gate, self.worker, lambda: None, self.step, self.frame)

    def step(self) -> None:
        for name in ("approach", "grasp"):
            self.primitives.append(name)
            self.gate.primitive_done("pick", PrimitiveRecord(name, "s0", 0.0, "ok"))
        self.steps += 1

    def frame(self) -> M.Frame:
        return cast(M.Frame, self.steps)  # the controls only pass it through


@pytest.fixture
def session() -> Iterator[FakeSession]:
    s = FakeSession()
    s.worker.start()
    yield s
    s.gate.abort()
    s.worker.stop(1.0)


def test_step_primitive_holds_after_each_primitive_then_the_step_completes(session: FakeSession) -> None:
    session.stepper.step_primitive()
    assert session.gate.held is not None and session.gate.held.record.primitive == "approach"
    assert session.steps == 0
    session.stepper.step_primitive()
    assert session.gate.held is not None and session.gate.held.record.primitive == "grasp"
    session.stepper.step_primitive()  # the action ends before a third hold
    assert session.gate.held is None and session.steps == 1


def test_step_finishes_the_held_action_without_holding_again(session: FakeSession) -> None:
    session.stepper.step_primitive()
    session.stepper.step()
    assert session.gate.held is None
    assert session.steps == 1 and session.primitives == ["approach", "grasp"]


def test_abandon_unwinds_the_held_step(session: FakeSession) -> None:
    session.stepper.step_primitive()
    session.stepper.abandon()
    assert session.gate.held is None
    assert session.steps == 0 and session.primitives == ["approach"]  # aborted at its first hold
    session.stepper.step()  # the worker takes commands again
    assert session.steps == 1
