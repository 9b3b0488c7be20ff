"""Manual requests: the user's pick, push or shake while paused, made by the episode's engine as its
strategy makes its own requests (tools by its rules, contact points, its parameters)."""

from __future__ import annotations

from enum import StrEnum

from heapseg.control.model import ActionRequest
from heapseg.episode import Episode
from heapseg.server.errors import SessionError
from heapseg.vocabulary import ActionKind


class ManualAction(StrEnum):
    """The actions a user can ask for: the paper's manipulations (a look or a stop is the run's business)."""

    PICK = ActionKind.PICK
    PUSH = ActionKind.PUSH
    SHAKE = ActionKind.SHAKE


def manual_request(kind: ManualAction, region: int, ep: Episode) -> ActionRequest:
    """The request for `kind` on `region` of the current Look (a shake moves the whole tray: no region)."""
    if ep.look is None:
        raise SessionError("no Look yet: step once first")
    info = None
    if kind != ManualAction.SHAKE:
        info = next((r for r in ep.obs.regions if r.id == region), None)
        if info is None:
            raise SessionError(f"no region {region} in the current Look")
    return ep.engine.manual_request(ActionKind(kind), ep.obs, info)
