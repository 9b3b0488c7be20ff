"""Frame assembly: the messages of one recorded step (its frame, its log entries) from the episode and the
step's record, and the frame as the page sees it now (running, speed, a held action).

Where the objects are is simulation truth, which the robot never reads: an object that left the tray
without reaching the bin is said to be lost in the page's words ("simulation truth"), apart from what the
robot's own sensors reported."""

from __future__ import annotations

import time
from dataclasses import dataclass, replace

from heapseg.episode import Episode, StepRecord
from heapseg.server import messages as M
from heapseg.server import views
from heapseg.server.failures import explain
from heapseg.server.stepping import Held
from heapseg.server.timeline import Point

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


def objects(ep: Episode) -> list[M.ObjectView]:
    """Every object and where it is (simulation truth): tray, bin, held by the robot, or lost."""
    binned = set(ep.hands.binned_objects())
    holding = ep.hands.snapshot().holding is not None
    out = []
    for o in ep.cell.object_states():
        where = "tray" if o.in_tray else "bin" if o.id in binned else "held" if holding else "lost"
        out.append(M.ObjectView(o.id, o.name, o.kind, o.in_tray, where))  # type: ignore[arg-type]
    return out


def truth_note(views_: list[M.ObjectView], reported_lost: int) -> str:
    """What simulation truth adds to the robot's account: the objects lost ("" when none is)."""
    lost = [o.name for o in views_ if o.where == "lost"]
    if not lost:
        return ""
    n = len(lost)
    robot = (
        f"the robot's sensors reported {reported_lost} lost"
        if reported_lost
        else "the robot's sensors did not report it"
        if n == 1
        else "the robot's sensors reported none"
    )
    return f"simulation truth: {n} object{'s' if n > 1 else ''} lost ({', '.join(lost)}): {robot}"


def lost_entries(step: int, before: list[M.ObjectView], after: list[M.ObjectView]) -> list[M.LogEntry]:
    """A log line for each object lost at `step` (not lost in `before`, lost in `after`)."""
    was = {o.id: o.where for o in before}
    return [
        M.LogEntry(
            step,
            "lost",
            f"simulation truth: {o.name} left the tray and is lost (the robot does not know)",
            "",
            "",
        )
        for o in after
        if o.where == "lost" and was.get(o.id) != "lost"
    ]


def frame(
    ep: Episode,
    rec: StepRecord | None,
    step: int,
    fired_at: float,
    owners: dict[int, int],
    ctx: Context,
    trace: M.SensorTraceView | None = None,
    intent: M.Intent | None = None,
    where: list[M.ObjectView] | None = None,
) -> M.Frame:
    """The frame of `step`, whose record is `rec` (None: step 0, before any transition); `where`: the
    objects as `objects(ep)` gives them (computed here when not given)."""
    look = ep.look
    edges, cycles = views.digraph(look)
    d = rec.decision if rec is not None else None
    alternatives = [
        M.AlternativeView(a.transition, a.label, a.enabled, a.reason, a.weighed)
        for a in (d.alternatives if d is not None else ())
    ]
    shown_objects = where if where is not None else objects(ep)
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
        objects=shown_objects,
        sensors=views.finite(dict(rec.sensors)) if rec is not None else {},
        sim_time=float(rec.sim_time) if rec is not None else 0.0,
        speed=ctx.speed,
        server_time=time.time(),
        fired_at=fired_at,
        breakpoints=ctx.breakpoints,
        truth_note=truth_note(shown_objects, ep.tally.lost),
        sensor_trace=trace,
        intent=intent,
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
    """The log line of a recorded step: a transition, a pathological outcome (with why the action failed),
    or a manual action."""
    d = rec.decision
    label = d.transition.label if d.transition is not None else rec.request.kind
    detail = explain(rec.outcome)
    if d.choice == MANUAL:
        return M.LogEntry(
            rec.index + 1, "manual", manual_text(rec), rec.state_before, rec.state_after, detail
        )
    text = f"{rec.state_before} --{label}--> {rec.state_after}"
    if rec.pathological:
        return M.LogEntry(
            rec.index + 1,
            "pathological",
            f"{text} ({rec.pathological})",
            rec.state_before,
            rec.state_after,
            detail,
        )
    return M.LogEntry(rec.index + 1, "transition", text, rec.state_before, rec.state_after)


def manual_text(rec: StepRecord) -> str:
    """A manual action as the log says it: what was done to which region with which tool, and what the Look
    after it saw (or what went wrong), e.g. "manual pick of region 3 with suction → DISPERSED"."""
    req = rec.request
    what = f"manual {req.kind}" + (f" of region {req.target_region}" if req.target_region else "")
    what += f" with {req.tool}" if req.tool else ""
    seen = rec.pathological or (rec.look.state.value if rec.look is not None else NO_LOOK)
    return f"{what} → {seen}"


def info(step: int, text: str) -> M.LogEntry:
    """A note in the log at `step` (an abandoned action, a stopped run, an applied strategy)."""
    return M.LogEntry(step, "info", text, "", "")


def fork(step: int) -> M.LogEntry:
    """The log's mark where the run was forked (stepped on from a point in the past)."""
    return M.LogEntry(step, "fork", f"forked the run at step {step}", "", "")


def point(
    ep: Episode,
    rec: StepRecord | None,
    step: int,
    fired_at: float,
    ctx: Context,
    narrated: tuple[M.SensorTraceView | None, M.Intent | None],
    before: list[M.ObjectView],
) -> Point:
    """The timeline's point of `step` (the episode as it is now): its frame, range image and log; `before`:
    where the objects were at the step before (a log line for each object lost since)."""
    look = ep.look
    owners = views.region_objects(look, ep.cell.label_image()) if look is not None else {}
    where = objects(ep)
    trace, meant = narrated
    shown_frame = frame(ep, rec, step, fired_at, owners, ctx, trace, meant, where)
    image = views.encode_binary(views.range_image(step, ep.image, look, live=False))
    log = [log_entry(rec)] if rec is not None else []
    if step > 0:
        log += lost_entries(step, before, where)
    return Point(step, ep.snapshot(), shown_frame, image, log)
