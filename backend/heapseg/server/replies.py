"""Every REST reply, defined once (the frame and the selection are the websocket's messages). Routes
declare them as their `response_model`, so /openapi.json documents them, and `heapseg.server.tsgen`
writes the page's TypeScript types from them."""

from __future__ import annotations

import ast
import dataclasses
import inspect
import itertools
import textwrap
from typing import Any, get_type_hints

from pydantic import BaseModel, ConfigDict, Field, create_model

from heapseg.episode import summary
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


def reply_of(cls: type[Any]) -> type[Reply]:
    """The reply model of a frozen dataclass of the core (its fields, nested dataclasses likewise), so that a
    value defined once in the core is documented and typed for the page without restating it here."""
    hints = get_type_hints(cls)
    docs = _attribute_docs(cls)
    fields: dict[str, Any] = {}
    for f in dataclasses.fields(cls):
        tp = hints[f.name]
        tp = reply_of(tp) if isinstance(tp, type) and dataclasses.is_dataclass(tp) else tp
        fields[f.name] = (tp, Field(description=docs.get(f.name)))
    model: type[Reply] = create_model(cls.__name__, __base__=Reply, __doc__=cls.__doc__, **fields)
    return model


def _attribute_docs(cls: type[Any]) -> dict[str, str]:
    """The docstrings under a class's annotated attributes (the string that follows each)."""
    body = ast.parse(textwrap.dedent(inspect.getsource(cls))).body[0]
    assert isinstance(body, ast.ClassDef)
    docs = {}
    for stmt, after in itertools.pairwise(body.body):
        if not (isinstance(stmt, ast.AnnAssign) and isinstance(stmt.target, ast.Name)):
            continue
        if isinstance(after, ast.Expr) and isinstance(after.value, ast.Constant):
            docs[stmt.target.id] = inspect.cleandoc(str(after.value.value))
    return docs


EpisodeSummary: type[Reply] = reply_of(summary.EpisodeSummary)
"""The episode runner's summary of the run so far (`Episode.summary()`)."""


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
