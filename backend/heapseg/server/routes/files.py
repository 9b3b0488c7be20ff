"""/api/strategies and /api/scenes: list, read, validate, apply, save."""

from __future__ import annotations

from typing import Any

from fastapi import APIRouter, HTTPException, Request
from pydantic import BaseModel, ConfigDict

from heapseg.errors import HeapsegError
from heapseg.server import files
from heapseg.server.deps import ClientId, SessionDep, SettingsDep

strategies = APIRouter(prefix="/api/strategies", tags=["strategies"])
scenes = APIRouter(prefix="/api/scenes", tags=["scenes"])


class Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", strict=True)


class TextBody(Strict):
    text: str
    name: str = "edited"


class SaveBody(Strict):
    name: str
    text: str
    overwrite: bool = False


class SaveSceneBody(Strict):
    name: str
    overwrite: bool = False


def _shipped(request: Request, key: str) -> frozenset[str]:
    shipped: frozenset[str] = getattr(request.app.state, key)
    return shipped


@strategies.get("")
def list_strategies(request: Request, settings: SettingsDep) -> list[dict[str, Any]]:
    return files.listing(settings.strategies_dir, _shipped(request, "shipped_strategies"))


@strategies.get("/{name}")
def read_strategy(name: str, settings: SettingsDep) -> dict[str, Any]:
    """The text of strategies/NAME.yaml (Revert reads it again)."""
    try:
        path = settings.strategies_dir / f"{files.checked_name(name)}.yaml"
    except HeapsegError as exc:
        raise HTTPException(400, str(exc)) from None
    if not path.is_file():
        raise HTTPException(404, f"no strategy {name!r} in strategies/")
    return {"name": path.stem, "file": path.name, "text": path.read_text(encoding="utf-8")}


@strategies.post("/validate")
def validate(body: TextBody) -> dict[str, Any]:
    """Run the loader and the verifier on `text`: errors with their line, the verifier's checks."""
    _, report = files.validate(body.text, f"strategies/{body.name}.yaml")
    return report


@strategies.post("/apply")
def apply(
    body: TextBody, session: SessionDep, settings: SettingsDep, client: ClientId = None
) -> dict[str, Any]:
    """Validate `text` and swap it into the session at the next Look (refused, unchanged, when invalid)."""
    try:
        session.check_control(client)
    except HeapsegError as exc:
        raise HTTPException(409, str(exc)) from None
    strategy, report = files.validate(body.text, f"strategies/{body.name}.yaml")
    if strategy is None or not report["ok"]:
        raise HTTPException(422, report)
    path = settings.strategies_dir / f"{body.name}.yaml"
    when = session.apply_strategy(strategy, path if path.is_file() else None)
    return {**report, "applied": when}


@strategies.post("/save")
def save(body: SaveBody, request: Request, settings: SettingsDep) -> dict[str, Any]:
    """Write strategies/NAME.yaml atomically; an existing (or shipped) file needs `overwrite`."""
    strategy, report = files.validate(body.text, f"strategies/{body.name}.yaml")
    if strategy is None:
        raise HTTPException(422, report)
    try:
        path = files.save(
            settings.strategies_dir,
            body.name,
            body.text,
            _shipped(request, "shipped_strategies"),
            body.overwrite,
        )
    except HeapsegError as exc:
        raise HTTPException(409, str(exc)) from None
    return {"file": path.name, "report": report}


@scenes.get("")
def list_scenes(request: Request, settings: SettingsDep) -> list[dict[str, Any]]:
    return files.listing(settings.scenes_dir, _shipped(request, "shipped_scenes"))


@scenes.post("/save")
def save_scene(
    body: SaveSceneBody, request: Request, session: SessionDep, settings: SettingsDep
) -> dict[str, Any]:
    """Save the heap as it is now as scenes/NAME.yaml (explicit poses: position + rpy, not settled)."""
    try:
        name = files.checked_name(body.name)
        text = session.scene_yaml(name)
        path = files.save(
            settings.scenes_dir, name, text, _shipped(request, "shipped_scenes"), body.overwrite
        )
    except HeapsegError as exc:
        raise HTTPException(409, str(exc)) from None
    return {"file": path.name, "text": text}
