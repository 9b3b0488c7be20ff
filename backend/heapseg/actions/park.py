"""The arm's half of a Look: park it out of the range sensor's view (the sensor then takes the image).

It is the automaton behind the ``look`` action kind; the Look itself (sense, perceive) is the episode's.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from heapseg.actions import primitives as p
from heapseg.actions.automaton import ANY, ActionAutomaton, FinalState
from heapseg.actions.context import ActionContext, Selection
from heapseg.control.model import ActionRequest
from heapseg.vocabulary import Pathological

VIEW_MARGIN = 0.12
"""Metres outside the view frustum the wrist must be to count as parked (the hand's half size and more)."""

PARK = ActionAutomaton(
    name="park",
    initial="CHECK",
    states={"CHECK": "(in view?)", "PARK": "move_to"},
    transitions=(
        ("CHECK", "in_view", "PARK"),
        ("CHECK", "clear", "PARKED"),
        ("PARK", "arrived", "PARKED"),
        (ANY, "damaged", "DAMAGED"),
        ("PARK", ANY, "PARKED"),
    ),
    finals={"PARKED": FinalState("parked"), "DAMAGED": FinalState("damaged", Pathological.SENSOR_DAMAGED)},
)


def in_view(ctx: ActionContext) -> bool:
    """Whether any part of the arm (wrist to tip) is inside the range sensor's view frustum."""
    s = ctx.cell.config.sensor
    half_fov = math.radians(s.fov_y_deg(ctx.cell.config.tray_size)) / 2
    aspect = s.width / s.height_px
    w = ctx.robot.wrist_pos()
    for z in (w[2], w[2] - ctx.robot.tip_offset):
        hy = math.tan(half_fov) * max(s.height - z, 0.0)
        if abs(w[0]) < hy * aspect + VIEW_MARGIN and abs(w[1]) < hy + VIEW_MARGIN:
            return True
    return False


def home(ctx: ActionContext) -> np.ndarray:
    return np.array(ctx.rc.home, dtype=float)


def park_handlers() -> dict[str, Callable[[ActionContext], str]]:
    return {
        "CHECK": lambda c: "in_view" if in_view(c) else "clear",
        "PARK": lambda c: p.move_to(c, home(c), 0.0),
    }


def select_park(request: ActionRequest, tool: str) -> Selection:
    return PARK, park_handlers()


AUTOMATA = (PARK,)
