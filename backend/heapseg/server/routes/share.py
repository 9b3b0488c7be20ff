"""Export and sharing: the trace as JSONL, the scenario (a file or URL that reopens the same moment), the
truth beside the vision, and a slow-motion replay of the step shown."""

from __future__ import annotations

import json

from fastapi import APIRouter
from fastapi.responses import Response
from pydantic import Field

from heapseg.server import messages as M
from heapseg.server import scenario, truthview
from heapseg.server.bodies import Body
from heapseg.server.deps import ClientId, SessionDep, SettingsDep
from heapseg.server.errors import NOT_HOLDER, REFUSED
from heapseg.server.replay import MAX_RATE, MIN_RATE

router = APIRouter(tags=["share"], responses=REFUSED)


class ReplayBody(Body):
    rate: float = Field(ge=MIN_RATE, le=MAX_RATE)
    """Simulated seconds per real second (0.25: four times slower than real time)."""


# A download, not a JSON reply: left out of the schema (and of the page's generated types).
@router.get("/api/session/trace.jsonl", response_class=Response, include_in_schema=False)
def trace(session: SessionDep) -> Response:
    """The run up to the step shown, one JSON line per step (what `heapseg run --trace` writes)."""
    lines = session.call(lambda: [json.dumps(r.to_json(), default=str) for r in session.ep.history])
    name = f"{session.scene.name}-seed{session.seed}-trace.jsonl"
    return Response(
        "".join(line + "\n" for line in lines),
        media_type="application/x-ndjson",
        headers={"Content-Disposition": f'attachment; filename="{name}"'},
    )


@router.get("/api/session/truth")
def truth(session: SessionDep) -> truthview.TruthReport:
    """The last Look against the simulation's truth (evaluation only: the robot never reads it)."""
    return session.call(lambda: truthview.report(session.timeline.cursor, session.ep.cell, session.ep.look))


@router.get("/api/scenario")
def get_scenario(session: SessionDep) -> scenario.Scenario:
    """The moment shown as a scenario: scene text, running strategy text, seed, step."""
    return scenario.current(
        session.scene_path,
        session.strategy_path,
        session.strategy.source,
        session.seed,
        session.timeline.cursor,
    )


@router.post("/api/scenario", responses=NOT_HOLDER)
def load_scenario(
    body: scenario.Scenario, session: SessionDep, settings: SettingsDep, client: ClientId = None
) -> M.Frame:
    """Reopen a scenario: its scene, strategy and seed from the start, stepped to its step."""
    session.lease.check(client)
    return scenario.load(session, body, settings.scenes_dir, settings.strategies_dir)


@router.post("/api/session/replay", responses=NOT_HOLDER)
def replay(body: ReplayBody, session: SessionDep, client: ClientId = None) -> M.Frame:
    """Replay the physics of the step shown in slow motion (nothing is recorded; the state is the step's)."""
    session.lease.check(client)
    return session.replay(body.rate)
