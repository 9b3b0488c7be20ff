"""Every REST request body, defined once: checked strictly (no coercion, no unknown fields), so a
malformed request is refused with FastAPI's 422 naming the field, and nothing changes."""

from __future__ import annotations

from pydantic import BaseModel, ConfigDict, Field

from heapseg.server.manual import ManualAction


class Body(BaseModel):
    model_config = ConfigDict(extra="forbid", strict=True, use_attribute_docstrings=True)


class SpeedBody(Body):
    speed: float = Field(gt=0)
    """Steps per second relative to the default pace (0.05..1000; 100 and more: no pause)."""


class ResetBody(Body):
    seed: int | None = None
    """None: the same seed."""
    scene: str | None = None
    """A file in scenes/ (None: the same scene)."""


class SeekBody(Body):
    step: int = Field(ge=0)


class LeaseBody(Body):
    client_id: str
    force: bool = False
    """Take the lease from the client holding it."""


class ManualBody(Body):
    kind: ManualAction = Field(strict=False)  # strict enums take only members, and JSON gives strings
    region: int = 0
    """The region of the current Look to pick or push (a shake moves the whole tray)."""


class BreakpointsBody(Body):
    states: list[str] = []
    transitions: list[int] = []
    scene_change: bool = False


class OverlaysBody(Body):
    contacts: bool = False
    forces: bool = False


class SelectBody(Body):
    object_id: int = 0
    """0: nothing selected."""
    region_id: int = 0


class TextBody(Body):
    text: str
    name: str = "edited"
    """The file's name without .yaml (errors name strategies/NAME.yaml)."""


class SaveBody(Body):
    name: str
    text: str
    overwrite: bool = False


class SaveSceneBody(Body):
    name: str
    overwrite: bool = False


class AuthBody(BaseModel):
    token: str
