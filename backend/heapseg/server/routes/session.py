"""/api/session: run, pause, step (a transition or one primitive), speed, reset, seek (the timeline),
breakpoints, manual actions, the control lease, the 3D view's overlays, the shared selection."""

from __future__ import annotations

from fastapi import APIRouter

from heapseg import __version__
from heapseg.server import messages as M
from heapseg.server.bodies import (
    BreakpointsBody,
    LeaseBody,
    ManualBody,
    OverlaysBody,
    ResetBody,
    SeekBody,
    SelectBody,
    SpeedBody,
)
from heapseg.server.deps import ClientId, HubDep, SessionDep
from heapseg.server.errors import NOT_HOLDER, REFUSED
from heapseg.server.hub import Hub
from heapseg.server.replies import Controller, EpisodeSummary, Overlays, Reply, SessionStatus
from heapseg.server.session import Session

router = APIRouter(prefix="/api/session", tags=["session"], responses={**REFUSED, **NOT_HOLDER})


def status_of(session: Session, hub: Hub) -> SessionStatus:
    """The reply of `GET /api/session`, and of the controls that change the run."""
    return SessionStatus(
        version=__version__,
        scene=session.scene.name,
        scene_path=str(session.scene_path),
        strategy=session.strategy.name,
        strategy_path=str(session.strategy_path),
        seed=session.seed,
        running=session.loop.running,
        step=session.timeline.cursor,
        history=len(session.timeline),
        controller=session.lease.controller,
        speed=session.loop.speed,
        clients=len(hub.clients),
        breakpoints=session.loop.breakpoints.as_dict(),
        selection=session.selection,
    )


@router.get("")
def status(session: SessionDep, hub: HubDep) -> SessionStatus:
    """The session: scene, strategy, seed, step, whether it runs, who controls it."""
    return status_of(session, hub)


@router.get("/frame")
def frame(session: SessionDep) -> M.Frame:
    """The frame the timeline shows (the same message the websocket sends)."""
    return session.current_frame()


@router.get("/summary", response_model=EpisodeSummary)
def summary(session: SessionDep) -> Reply:
    """The episode runner's summary of the run so far."""
    return EpisodeSummary.model_validate(session.summary().to_dict())


@router.post("/lease")
def acquire(session: SessionDep, body: LeaseBody) -> Controller:
    """Take the control lease (`force` takes it from another tab)."""
    session.lease.acquire(body.client_id, body.force)
    return Controller(controller=session.lease.controller)


@router.delete("/lease")
def release(session: SessionDep, client: ClientId = None) -> Controller:
    """Give the control lease up (when this client holds it)."""
    if client:
        session.lease.release(client)
    return Controller(controller=session.lease.controller)


@router.post("/run")
def run(session: SessionDep, hub: HubDep, client: ClientId = None) -> SessionStatus:
    """Run from the step the timeline shows until the end, a breakpoint or a pause."""
    session.lease.check(client)
    session.run()
    return status_of(session, hub)


@router.post("/pause")
def pause(session: SessionDep, hub: HubDep, client: ClientId = None) -> SessionStatus:
    session.lease.check(client)
    session.pause()
    return status_of(session, hub)


@router.post("/step")
def step(session: SessionDep, client: ClientId = None) -> M.Frame:
    """One automaton transition (from the step the timeline shows: a fork when that is in the past)."""
    session.lease.check(client)
    return session.step()


@router.post("/step_primitive")
def step_primitive(session: SessionDep, client: ClientId = None) -> M.Frame:
    """Run the action to the end of its next primitive and hold it there (the frame's `held` says where);
    step finishes the action, run goes on, anything else abandons it and returns to the step before."""
    session.lease.check(client)
    return session.step_primitive()


@router.post("/speed")
def speed(session: SessionDep, hub: HubDep, body: SpeedBody, client: ClientId = None) -> SessionStatus:
    session.lease.check(client)
    session.set_speed(body.speed)
    return status_of(session, hub)


@router.post("/reset")
def reset(session: SessionDep, body: ResetBody, client: ClientId = None) -> M.Frame:
    """A new episode: the same or another scene (a file in scenes/), the same or another seed."""
    session.lease.check(client)
    return session.reset(body.seed, body.scene)


@router.post("/seek")
def seek(session: SessionDep, body: SeekBody, client: ClientId = None) -> M.Frame:
    """Show step `step` of the timeline and return the simulation to it; run or step resumes from there."""
    session.lease.check(client)
    return session.seek(body.step)


@router.post("/manual")
def manual(session: SessionDep, body: ManualBody, client: ClientId = None) -> M.Frame:
    """A manual pick, push (of a region of the current Look) or shake, while paused."""
    session.lease.check(client)
    return session.manual(body.kind, body.region)


@router.post("/breakpoints")
def breakpoints(
    session: SessionDep, hub: HubDep, body: BreakpointsBody, client: ClientId = None
) -> SessionStatus:
    """Pause the run on entering these states, firing these transitions, or when the scene state changes."""
    session.lease.check(client)
    session.set_breakpoints(body.states, body.transitions, body.scene_change)
    return status_of(session, hub)


@router.post("/overlays")
def overlays(session: SessionDep, body: OverlaysBody) -> Overlays:
    """Switch the 3D view's overlays: contact points, contact forces (every tab sees the same view)."""
    session.set_overlays(body.contacts, body.forces)
    return Overlays(contacts=body.contacts, forces=body.forces)


@router.post("/select")
def select(session: SessionDep, body: SelectBody) -> M.Selection:
    """Select an object (and its region) in every panel of every tab; no lease needed."""
    session.select(M.Selection(body.object_id, body.region_id, "api"))
    return session.selection
