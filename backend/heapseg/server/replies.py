"""Every REST reply, defined once (the frame and the selection are the websocket's messages). Routes
declare them as their `response_model`, so /openapi.json documents them, and `heapseg.server.tsgen`
writes the page's TypeScript types from them."""

from __future__ import annotations

from typing import Any

from pydantic import BaseModel, ConfigDict

from heapseg.server import messages as M


class Reply(BaseModel):
    # Replies carry every field, defaults too: the schema says so (the page reads them as required).
    model_config = ConfigDict(json_schema_serialization_defaults_required=True, use_attribute_docstrings=True)


class SessionStatus(Reply):
    """The session: scene, strategy, seed, step, whether it runs, who controls it."""

    version: str
    scene: str
    scene_path: str
    strategy: str
    strategy_path: str
    seed: int
    running: bool
    step: int
    """The step the timeline shows."""
    history: int
    """Number of recorded steps."""
    controller: str | None
    """The client holding the control lease (None: nobody)."""
    speed: float
    clients: int
    """Connected websocket clients."""
    breakpoints: dict[str, list[str]]
    selection: M.Selection


class Controller(Reply):
    """Who holds the control lease now (None: nobody)."""

    controller: str | None


class Overlays(Reply):
    """The 3D view's overlays, as switched."""

    contacts: bool
    forces: bool


class SimCounts(Reply):
    """Where the objects are, counted in the simulation (evaluation only)."""

    objects_in_bin: int
    objects_in_tray: int


class RobotCounts(Reply):
    """What the robot's own sensors reported."""

    objects_picked: int
    objects_reported_lost: int


class EpisodeSummary(Reply):
    """The episode runner's summary of the run so far (`Episode.summary()`)."""

    scene: str
    strategy: str
    seed: int
    converged: bool
    final_state: str
    last_scene_state: str | None
    why: str
    actions: dict[str, int]
    """Actions by kind: look, pick, push, shake, tool_change."""
    objects: int
    objects_removed: int
    objects_lost: int
    tool_losses: int
    pathological: dict[str, int]
    states_visited: dict[str, int]
    scene_states_seen: dict[str, int]
    pick_attempts: int
    picks_succeeded: int
    max_consecutive_failures: int
    steps: int
    sim_seconds: float
    wall_seconds: float
    truth: SimCounts
    robot: RobotCounts


class FileEntry(Reply):
    """A file in scenes/ or strategies/."""

    name: str
    file: str
    shipped: bool
    """Shipped with Heapseg (else saved by a user)."""


class StrategyText(Reply):
    name: str
    file: str
    text: str


class ReportError(Reply):
    """Why strategy text is not valid: where (with its line when known) and what."""

    line: int | None
    where: str
    message: str


class Check(Reply):
    """One of the verifier's checks."""

    name: str
    ok: bool
    warning: bool
    """A failed warning does not make the strategy invalid."""
    summary: str
    details: list[str]


class ValidationReport(Reply):
    """The loader's and the verifier's verdict on strategy text."""

    ok: bool
    loaded: bool
    errors: list[ReportError]
    checks: list[Check]
    name: str | None = None
    """The strategy's name (None when the text did not load), as are `params` and `param_help`."""
    params: dict[str, Any] | None = None
    param_help: dict[str, str] | None = None
    """What each known parameter means, unit first ("N, wrist force above which ...")."""


class Applied(ValidationReport):
    applied: str
    """When the session switches to the strategy."""


class SavedStrategy(Reply):
    file: str
    report: ValidationReport


class SavedScene(Reply):
    file: str
    text: str
    """The scene file written (explicit poses)."""


class AuthConfig(Reply):
    """Whether a token is needed, and whether this browser has it."""

    token_required: bool
    authorized: bool
    version: str


class Authorized(Reply):
    ok: bool


class SelectedInstance(Reply):
    shape: str
    instance: int
    geom: int


class ViewerState(Reply):
    """What the 3D view shows selected, pose updates made, frames forwarded to browsers' 3D views."""

    selected: int
    instances: list[SelectedInstance]
    updates: int
    proxied_frames: int
    overlays: dict[str, int]
