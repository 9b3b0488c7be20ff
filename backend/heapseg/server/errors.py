"""The server's refusals, and the one exception handler that turns the project's errors into responses.

Routes and the session raise; nothing catches in a route. Every reply to an error is `{"detail": ...}`
(FastAPI's own shape, which the page reads), with the status the error's class maps to in `STATUS`.
"""

from __future__ import annotations

from typing import Any

from fastapi import FastAPI, Request
from fastapi.responses import JSONResponse
from pydantic import BaseModel

from heapseg.errors import HeapsegError


class SessionError(HeapsegError):
    """A request the session refuses (nothing was changed)."""


class LeaseError(SessionError):
    """A control from a client that does not hold the control lease (nothing was changed)."""


class FileRequestError(HeapsegError):
    """A file name the client gave that the workbench does not accept."""


class FileExistsConflict(FileRequestError):
    """A write over an existing (or shipped) file without `overwrite`: the page asks, then confirms."""


class NotFound(HeapsegError):
    """The client named something that does not exist."""


class InvalidStrategy(HeapsegError):
    """Strategy text that does not load or does not verify; `report` says where and why."""

    def __init__(self, report: BaseModel) -> None:
        super().__init__("the strategy is not valid")
        self.report = report


STATUS: tuple[tuple[type[HeapsegError], int], ...] = (
    (LeaseError, 409),
    (FileExistsConflict, 409),
    (NotFound, 404),
    (InvalidStrategy, 422),
    (HeapsegError, 400),
)
"""The status of each kind of error, most specific first (a bad scene or strategy file is a 400)."""


class Refusal(BaseModel):
    """What an error reply carries: the message says what was wrong."""

    detail: str


Responses = dict[int | str, dict[str, Any]]


def refusal(status: int, description: str) -> Responses:
    """An error reply a route documents (for /openapi.json)."""
    return {status: {"model": Refusal, "description": description}}


REFUSED = refusal(400, "Refused: not possible now, or a bad name or file (nothing changed)")
NOT_HOLDER = refusal(409, "Refused: another client holds the control lease (nothing changed)")
EXISTS = refusal(409, "Refused: the file exists (confirm with overwrite)")
MISSING = refusal(404, "No such file")


def status_of(exc: HeapsegError) -> int:
    return next(code for kind, code in STATUS if isinstance(exc, kind))


def detail_of(exc: HeapsegError) -> Any:
    if isinstance(exc, InvalidStrategy):
        return exc.report.model_dump(mode="json")
    return str(exc)


async def _reply(_: Request, exc: Exception) -> JSONResponse:
    assert isinstance(exc, HeapsegError)  # registered for HeapsegError only
    return JSONResponse({"detail": detail_of(exc)}, status_of(exc))


def install(app: FastAPI) -> None:
    """Answer every `HeapsegError` a route (or the session under it) raises with its status and message."""
    app.add_exception_handler(HeapsegError, _reply)
