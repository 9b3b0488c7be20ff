"""Every REST request body, defined once: checked strictly (no coercion, no unknown fields) and bounded (every
number in range, every string and list of a limited length), so a malformed request is refused with
FastAPI's 422 naming the field, and nothing changes. Names are checked by `files.checked_name`."""

from __future__ import annotations

from pydantic import BaseModel, ConfigDict, Field, field_validator

from heapseg.server.manual import ManualAction

MAX_SEED = 2**32 - 1
"""Seeds are unsigned 32-bit (numpy takes no negative seed)."""
MAX_INDEX = 2**31 - 1
"""Steps, regions, objects and transitions: far beyond any session's, within every consumer's integers."""
MAX_NAME_TEXT = 256
"""Characters of a name field, at most (the name check allows far fewer: this only bounds the message)."""
MAX_TEXT = 512 * 1024
"""Characters of strategy text (the YAML reader has its own, smaller, byte limit)."""
MAX_ITEMS = 256


class Body(BaseModel):
    model_config = ConfigDict(extra="forbid", strict=True, use_attribute_docstrings=True)


class SpeedBody(Body):
    speed: float = Field(gt=0)
    """Steps per second relative to the default pace (0.05..1000; 100 and more: no pause)."""


class ResetBody(Body):
    seed: int | None = Field(default=None, ge=0, le=MAX_SEED)
    """None: the same seed."""
    scene: str | None = Field(default=None, max_length=MAX_NAME_TEXT)
    """A file in scenes/ (None: the same scene)."""


class SeekBody(Body):
    step: int = Field(ge=0, le=MAX_INDEX)


class LeaseBody(Body):
    client_id: str = Field(max_length=MAX_NAME_TEXT)
    force: bool = False
    """Take the lease from the client holding it."""


class ManualBody(Body):
    kind: ManualAction = Field(strict=False)  # strict enums take only members, and JSON gives strings
    region: int = Field(default=0, ge=0, le=MAX_INDEX)
    """The region of the current Look to pick or push (a shake moves the whole tray)."""


class BreakpointsBody(Body):
    states: list[str] = Field(default=[], max_length=MAX_ITEMS)
    transitions: list[int] = Field(default=[], max_length=MAX_ITEMS)
    scene_change: bool = False

    @field_validator("states")
    @classmethod
    def _short_names(cls, states: list[str]) -> list[str]:
        if any(len(s) > MAX_NAME_TEXT for s in states):
            raise ValueError(f"a state name is at most {MAX_NAME_TEXT} characters")
        return states

    @field_validator("transitions")
    @classmethod
    def _indices(cls, transitions: list[int]) -> list[int]:
        if any(not 0 <= t <= MAX_INDEX for t in transitions):
            raise ValueError(f"a transition is an index from 0 to {MAX_INDEX}")
        return transitions


class OverlaysBody(Body):
    contacts: bool = False
    forces: bool = False


class SelectBody(Body):
    object_id: int = Field(default=0, ge=0, le=MAX_INDEX)
    """0: nothing selected."""
    region_id: int = Field(default=0, ge=0, le=MAX_INDEX)


class TextBody(Body):
    text: str = Field(max_length=MAX_TEXT)
    name: str = Field(default="edited", max_length=MAX_NAME_TEXT)
    """The file's name without .yaml (errors name strategies/NAME.yaml)."""


class SaveBody(Body):
    name: str = Field(max_length=MAX_NAME_TEXT)
    text: str = Field(max_length=MAX_TEXT)
    overwrite: bool = False


class SaveSceneBody(Body):
    name: str = Field(max_length=MAX_NAME_TEXT)
    overwrite: bool = False


class AuthBody(Body):
    token: str = Field(max_length=MAX_NAME_TEXT)
