"""/api/session: run, pause, step (a transition or one primitive), speed, reset, seek (the timeline),
breakpoints, manual actions, lease."""

from __future__ import annotations

from typing import Any, Literal

from fastapi import APIRouter, HTTPException
from pydantic import BaseModel, ConfigDict, Field

from heapseg.errors import HeapsegError
from heapseg.server import messages as M
from heapseg.server.deps import ClientId, SessionDep

router = APIRouter(prefix="/api/session", tags=["session"])


class Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", strict=True)


class SpeedBody(Strict):
    speed: float = Field(gt=0)


class ResetBody(Strict):
    seed: int | None = None
    scene: str | None = None


class SeekBody(Strict):
    step: int = Field(ge=0)


class LeaseBody(Strict):
    client_id: str
    force: bool = False


class ManualBody(Strict):
    kind: Literal["pick", "push", "shake"]
    region: int = 0


class BreakpointsBody(Strict):
    states: list[str] = []
    transitions: list[int] = []
    scene_change: bool = False


class OverlaysBody(Strict):
    contacts: bool = False
    forces: bool = False


class SelectBody(Strict):
    object_id: int = 0
    region_id: int = 0


def _control(session: SessionDep, client: str | None) -> None:
    try:
        session.check_control(client)
    except HeapsegError as exc:
        raise HTTPException(409, str(exc)) from None


def _do(fn: Any, *args: Any) -> Any:
    try:
        return fn(*args)
    except HeapsegError as exc:
        raise HTTPException(400, str(exc)) from None


def _frame(frame: M.Frame) -> dict[str, Any]:
    return M.to_dict(frame)


@router.get("")
def status(session: SessionDep) -> dict[str, Any]:
    """The session: scene, strategy, seed, step, whether it runs, who controls it."""
    return session.status()


@router.get("/frame")
def frame(session: SessionDep) -> dict[str, Any]:
    """The frame the timeline shows (the same message the websocket sends)."""
    return _frame(session.current_frame())


@router.get("/summary")
def summary(session: SessionDep) -> dict[str, Any]:
    """The episode runner's summary of the run so far."""
    return session.summary()


@router.post("/lease")
def acquire(session: SessionDep, body: LeaseBody) -> dict[str, Any]:
    """Take the control lease (`force` takes it from another tab)."""
    try:
        session.acquire(body.client_id, body.force)
    except HeapsegError as exc:
        raise HTTPException(409, str(exc)) from None
    return {"controller": session.controller}


@router.delete("/lease")
def release(session: SessionDep, client: ClientId = None) -> dict[str, Any]:
    if client:
        session.release(client)
    return {"controller": session.controller}


@router.post("/run")
def run(session: SessionDep, client: ClientId = None) -> dict[str, Any]:
    _control(session, client)
    _do(session.run)
    return session.status()


@router.post("/pause")
def pause(session: SessionDep, client: ClientId = None) -> dict[str, Any]:
    _control(session, client)
    session.pause()
    return session.status()


@router.post("/step")
def step(session: SessionDep, client: ClientId = None) -> dict[str, Any]:
    """One automaton transition (from the step the timeline shows: a fork when that is in the past)."""
    _control(session, client)
    return _frame(_do(session.step))


@router.post("/step_primitive")
def step_primitive(session: SessionDep, client: ClientId = None) -> dict[str, Any]:
    """Run the action to the end of its next primitive and hold it there (the frame's `held` says where);
    step finishes the action, run goes on, anything else abandons it and returns to the step before."""
    _control(session, client)
    return _frame(_do(session.step_primitive))


@router.post("/speed")
def speed(session: SessionDep, body: SpeedBody, client: ClientId = None) -> dict[str, Any]:
    _control(session, client)
    _do(session.set_speed, body.speed)
    return session.status()


@router.post("/reset")
def reset(session: SessionDep, body: ResetBody, client: ClientId = None) -> dict[str, Any]:
    """A new episode: the same or another scene (a file in scenes/), the same or another seed."""
    _control(session, client)
    return _frame(_do(session.reset, body.seed, body.scene))


@router.post("/seek")
def seek(session: SessionDep, body: SeekBody, client: ClientId = None) -> dict[str, Any]:
    """Show step `step` of the timeline and return the simulation to it; run or step resumes from there."""
    _control(session, client)
    return _frame(_do(session.seek, body.step))


@router.post("/manual")
def manual(session: SessionDep, body: ManualBody, client: ClientId = None) -> dict[str, Any]:
    """A manual pick, push (of a region of the current Look) or shake, while paused."""
    _control(session, client)
    return _frame(_do(session.manual, body.kind, body.region))


@router.post("/breakpoints")
def breakpoints(session: SessionDep, body: BreakpointsBody, client: ClientId = None) -> dict[str, Any]:
    """Pause the run on entering these states, firing these transitions, or when the scene state changes."""
    _control(session, client)
    _do(session.set_breakpoints, body.states, body.transitions, body.scene_change)
    return session.status()


@router.post("/overlays")
def overlays(session: SessionDep, body: OverlaysBody) -> dict[str, bool]:
    """Switch the 3D view's overlays: contact points, contact forces (every tab sees the same view)."""
    _do(session.set_overlays, body.contacts, body.forces)
    return {"contacts": body.contacts, "forces": body.forces}


@router.post("/select")
def select(session: SessionDep, body: SelectBody) -> dict[str, Any]:
    """Select an object (and its region) in every panel of every tab; no lease needed."""
    session.select(M.Selection(body.object_id, body.region_id, "api"))
    return M.to_dict(session.selection)
