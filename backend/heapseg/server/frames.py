"""Frame assembly: the messages of one recorded step (its frame, its log entry) from the episode and the
step's record, and the frame as the page sees it now (running, speed, a held action)."""

from __future__ import annotations

import time
from dataclasses import dataclass, replace

from heapseg.episode import Episode, StepRecord
from heapseg.server import messages as M
from heapseg.server import views
from heapseg.server.stepping import Held

NO_LOOK = "none"
"""The frame's scene state before the first Look."""
MANUAL = "manual"
"""The decision choice of a user's manual action."""


@dataclass(frozen=True)
class Context:
    """What a frame says about the session beyond the episode."""

    strategy_path: str
    running: bool
    speed: float
    breakpoints: dict[str, list[str]]


def frame(
    ep: Episode, rec: StepRecord | None, step: int, fired_at: float, owners: dict[int, int], ctx: Context
) -> M.Frame:
    """The frame of `step`, whose record is `rec` (None: step 0, before any transition)."""
    look = ep.look
    edges, cycles = views.digraph(look)
    d = rec.decision if rec is not None else None
    alternatives = [
        M.AlternativeView(a.transition, a.label, a.enabled, a.reason)
        for a in (d.alternatives if d is not None else ())
    ]
    objects = [M.ObjectView(o.id, o.name, o.kind, o.in_tray) for o in ep.cell.object_states()]
    return M.Frame(
        step=step,
        history=step + 1,
        running=ctx.running,
        done=bool(ep.done),
        end_reason=str(ep.end_reason),
        scene=ep.scene.name,
        seed=ep.seed,
        strategy=ep.engine.strategy.name,
        strategy_path=ctx.strategy_path,
        automaton_state=ep.engine.state,
        scene_state=look.state.value if look is not None else NO_LOOK,
        fired_transition=d.transition.index if d is not None and d.transition is not None else -1,
        state_before=rec.state_before if rec is not None else "",
        guard_values={k: views.plain(v) for k, v in (d.guard_values.items() if d is not None else ())},
        why=d.reason if d is not None else "",
        alternatives=alternatives,
        request=rec.request.to_dict() if rec is not None else {},
        pathological=rec.pathological if rec is not None else None,
        regions=views.region_views(look, owners),
        edges=edges,
        cycles=cycles,
        objects=objects,
        sensors=views.finite(dict(rec.sensors)) if rec is not None else {},
        sim_time=float(rec.sim_time) if rec is not None else 0.0,
        speed=ctx.speed,
        server_time=time.time(),
        fired_at=fired_at,
        breakpoints=ctx.breakpoints,
    )


def shown(recorded: M.Frame, history: int, ctx: Context, held: Held | None) -> M.Frame:
    """A recorded frame as the page sees it now: the timeline's length, the run's state, a held action."""
    return replace(
        recorded,
        running=ctx.running,
        history=history,
        speed=ctx.speed,
        server_time=time.time(),
        breakpoints=ctx.breakpoints,
        held=held_view(held) if held is not None else None,
    )


def held_view(held: Held) -> M.HeldView:
    r = held.record
    readings = views.finite(dict(r.readings))
    return M.HeldView(held.action, r.state, r.primitive, r.result, float(r.time), readings)


def log_entry(rec: StepRecord) -> M.LogEntry:
    """The log line of a recorded step: a transition, a pathological outcome, or a manual action."""
    d = rec.decision
    label = d.transition.label if d.transition is not None else rec.request.kind
    if d.choice == MANUAL:
        return M.LogEntry(
            rec.index + 1, "manual", f"manual {rec.request.kind}: {label}", rec.state_before, rec.state_after
        )
    text = f"{rec.state_before} --{label}--> {rec.state_after}"
    if rec.pathological:
        return M.LogEntry(
            rec.index + 1, "pathological", f"{text} ({rec.pathological})", rec.state_before, rec.state_after
        )
    return M.LogEntry(rec.index + 1, "transition", text, rec.state_before, rec.state_after)


def info(step: int, text: str) -> M.LogEntry:
    """A note in the log at `step` (an abandoned action, a stopped run, an applied strategy)."""
    return M.LogEntry(step, "info", text, "", "")


def fork(step: int) -> M.LogEntry:
    """The log's mark where the run was forked (stepped on from a point in the past)."""
    return M.LogEntry(step, "fork", f"forked the run at step {step}", "", "")
