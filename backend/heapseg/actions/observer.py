"""A hook into running actions, for whoever shows them live (the workbench): it sees every physics step
and every finished primitive, on the simulation's own thread, so it can copy a consistent state or hold
the action between primitives. Actions run the same with no observer."""

from __future__ import annotations

from typing import Protocol

import mujoco

from heapseg.actions.outcome import PrimitiveRecord
from heapseg.control.model import ActionRequest


class ActionAborted(Exception):
    """Raised by an observer to abandon the running action (the caller restores a snapshot)."""


class ActionObserver(Protocol):
    def action_started(self, request: ActionRequest, tool: str) -> None:
        """Before an action's first primitive, with the tool it acts with (to show what the robot means to
        do while it does it)."""

    def stepped(self, d: mujoco.MjData) -> None:
        """After every physics step of an action: must be cheap (hundreds of calls per simulated second)."""

    def primitive_done(self, action: str, record: PrimitiveRecord) -> None:
        """After each primitive; may block (to pause the action there) or raise `ActionAborted`."""
