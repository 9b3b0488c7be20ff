"""Actions that do not touch an object: look (park out of the sensor's view), shake (the stage), stop."""

from __future__ import annotations

import math
from collections.abc import Callable

import mujoco
import numpy as np

from heapseg.actions import primitives as p
from heapseg.actions import supervision as sv
from heapseg.actions.automaton import ANY, ActionAutomaton, Final
from heapseg.actions.context import ActionContext, Selection
from heapseg.actions.vibration import stage_path, vibration
from heapseg.cell.physics import wake_all
from heapseg.control.model import ActionRequest
from heapseg.vocabulary import ActionKind, Pathological

VIEW_MARGIN = 0.12
"""Metres outside the view frustum the wrist must be to count as parked (the hand's half size and more)."""
SHAKE_SETTLE = 0.15

LOOK = ActionAutomaton(
    name=ActionKind.LOOK,
    initial="CHECK",
    states={"CHECK": "(in view?)", "PARK": "move_to"},
    transitions=(
        ("CHECK", "in_view", "PARK"),
        ("CHECK", "clear", "PARKED"),
        ("PARK", "arrived", "PARKED"),
        (ANY, "damaged", "DAMAGED"),
        ("PARK", ANY, "PARKED"),
    ),
    finals={"PARKED": Final("parked"), "DAMAGED": Final("damaged", Pathological.SENSOR_DAMAGED)},
)

SHAKE = ActionAutomaton(
    name=ActionKind.SHAKE,
    initial="CLEAR",
    states={"CLEAR": "move_to (home, if in the way)", "VIBRATE": "stage", "SETTLE": "wait"},
    transitions=(
        ("CLEAR", ANY, "VIBRATE"),
        ("VIBRATE", "done", "SETTLE"),
        ("SETTLE", "waited", "SHAKEN"),
        (ANY, "damaged", "DAMAGED"),
    ),
    finals={"SHAKEN": Final("shaken"), "DAMAGED": Final("damaged", Pathological.SENSOR_DAMAGED)},
)

STOP = ActionAutomaton(
    name=ActionKind.STOP,
    initial="SAFE",
    states={"SAFE": "vacuum_off", "PARK": "move_to"},
    transitions=(("SAFE", ANY, "PARK"), ("PARK", ANY, "STOPPED")),
    finals={"STOPPED": Final("stopped")},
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


def look_handlers() -> dict[str, Callable[[ActionContext], str]]:
    return {
        "CHECK": lambda c: "in_view" if in_view(c) else "clear",
        "PARK": lambda c: p.move_to(c, home(c), 0.0),
    }


def shake_handlers() -> dict[str, Callable[[ActionContext], str]]:
    def clear(ctx: ActionContext) -> str:
        return p.move_to(ctx, home(ctx), 0.0) if in_view(ctx) or ctx.robot.over_tray() else "clear"

    def vibrate(ctx: ActionContext) -> str:
        req, prm = ctx.request, ctx.params
        amp = req.amplitude if req and req.amplitude is not None else prm.shake_amplitude
        freq = req.frequency if req and req.frequency is not None else prm.shake_frequency
        dur = req.duration if req and req.duration is not None else prm.shake_duration
        vib = vibration(ctx.cell.config, amp, freq, float(dur))
        axis = mujoco.mj_name2id(ctx.m, mujoco.mjtObj.mjOBJ_ACTUATOR, "stage_x")
        wake_all(ctx.m, ctx.d)
        t0 = float(ctx.d.time)
        for x in stage_path(vib, ctx.cell.config, ctx.m.opt.timestep):
            ctx.d.ctrl[axis] = x
            mujoco.mj_step(ctx.m, ctx.d)
            if ctx.observer is not None:
                ctx.observer.stepped(ctx.d)
        ctx.d.ctrl[axis] = 0.0
        ctx.measured.update(
            amplitude=vib.amplitude,
            frequency=vib.frequency,
            duration=float(ctx.d.time - t0),
            peak_speed=vib.peak_speed,
            peak_acceleration=vib.peak_acceleration,
        )
        return ctx.record(ActionKind.SHAKE, "done")

    def settle(ctx: ActionContext) -> str:
        return p.wait(ctx, SHAKE_SETTLE)

    return {"CLEAR": clear, "VIBRATE": vibrate, "SETTLE": settle}


def stop_handlers() -> dict[str, Callable[[ActionContext], str]]:
    def safe(ctx: ActionContext) -> str:
        if ctx.robot.tools.vacuum_on:
            return p.vacuum_off(ctx)
        return "safe"

    def park(ctx: ActionContext) -> str:
        if ctx.robot.damaged:
            return "frozen"
        return p.move_to(ctx, home(ctx), 0.0) if in_view(ctx) else "clear"

    return {"SAFE": safe, "PARK": park}


AUTOMATA = (LOOK, SHAKE, STOP)


def select_look(request: ActionRequest, tool: str) -> Selection:
    return LOOK, look_handlers()


def select_shake(request: ActionRequest, tool: str) -> Selection:
    return SHAKE, shake_handlers()


def select_stop(request: ActionRequest, tool: str) -> Selection:
    return STOP, stop_handlers()


__all__ = [
    "AUTOMATA",
    "LOOK",
    "SHAKE",
    "STOP",
    "in_view",
    "look_handlers",
    "select_look",
    "select_shake",
    "select_stop",
    "shake_handlers",
    "stop_handlers",
    "sv",
]
