"""Global displacement (shake): the linear stage vibrates the tray under the heap, in the paper's "vibration
mode at maximum speed and acceleration" (`heapseg.actions.vibration`)."""

from __future__ import annotations

from collections.abc import Callable

import mujoco

from heapseg.actions import primitives as p
from heapseg.actions.automaton import ANY, ActionAutomaton, FinalState
from heapseg.actions.context import ActionContext, Selection
from heapseg.actions.park import home, in_view
from heapseg.actions.vibration import stage_positions, vibration
from heapseg.cell.physics import wake_all
from heapseg.control.model import ActionRequest
from heapseg.vocabulary import ActionKind, Pathological

SHAKE_SETTLE = 0.15
"""Seconds the heap is left to settle after the stage stops."""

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
    finals={"SHAKEN": FinalState("shaken"), "DAMAGED": FinalState("damaged", Pathological.SENSOR_DAMAGED)},
)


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
        try:
            for x in stage_positions(vib, ctx.cell.config, ctx.m.opt.timestep):
                ctx.clock.check(ctx.d)
                ctx.d.ctrl[axis] = x
                mujoco.mj_step(ctx.m, ctx.d)
                if ctx.observer is not None:
                    ctx.observer.stepped(ctx.d)
        finally:  # an interrupted shake leaves the stage at rest, not at its last offset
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


def select_shake(request: ActionRequest, tool: str) -> Selection:
    return SHAKE, shake_handlers()


AUTOMATA = (SHAKE,)
