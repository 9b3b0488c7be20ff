"""The server's refusals, and the exception handlers that turn them into responses.

Routes and the session raise; nothing catches in a route. Every reply to an error is `{"detail": ...}`
(FastAPI's own shape, which the page reads), with the status the error's class maps to in `STATUS`. A body
FastAPI refuses (422) is answered with its problems, each quoting the client's value only when it is a short
scalar: FastAPI's own handler echoed whatever came (a NaN it then could not render: a 500; 5 MB of it).
"""

from __future__ import annotations

from typing import Any

from fastapi import FastAPI, Request
from fastapi.exceptions import RequestValidationError
from fastapi.responses import JSONResponse
from pydantic import BaseModel

from heapseg.actions.observer import ActionAborted
from heapseg.errors import HeapsegError
from heapseg.server.strictjson import SafeJSONResponse


class SessionError(HeapsegError):
    """A request the session refuses (nothing was changed)."""


class LeaseError(SessionError):
    """A control from a client that does not hold the control lease (nothing was changed)."""


class FileRequestError(HeapsegError):
    """A file name the client gave that the workbench does not accept."""


class FileExistsConflict(FileRequestError):
    """A write over an existing (or shipped) file without `overwrite`: the page asks, then confirms."""


class Interrupted(ActionAborted, SessionError):
    """The command's action was interrupted (by a reset, a pause, the server stopping, or its own time
    running out): it was abandoned where it was, and the session is back at the step before it."""


class SessionBusy(SessionError):
    """The session's worker could not take the command in time (it was not run, or was interrupted)."""


class SessionClosed(SessionBusy):
    """The server is stopping: the session takes no more commands."""


class NotFound(HeapsegError):
    """The client named something that does not exist."""


class InvalidStrategy(HeapsegError):
    """Strategy text that does not load or does not verify; `report` says where and why."""

    def __init__(self, report: BaseModel) -> None:
        super().__init__("the strategy is not valid")
        self.report = report


STATUS: tuple[tuple[type[HeapsegError], int], ...] = (
    (SessionBusy, 503),
    (Interrupted, 409),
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


MAX_PROBLEMS = 20
"""Problems of a refused body reported, at most (a list of 10 000 bad items gives 10 000)."""
QUOTED = 80
"""Characters of a client's value (or of a field name it sent) a problem quotes, at most."""


async def _reply(_: Request, exc: Exception) -> JSONResponse:
    assert isinstance(exc, HeapsegError)  # registered for HeapsegError only
    headers = {"Retry-After": "1"} if isinstance(exc, SessionBusy) else None
    return SafeJSONResponse({"detail": detail_of(exc)}, status_of(exc), headers=headers)


def _cut(text: str) -> str:
    return text if len(text) <= QUOTED else text[:QUOTED] + "..."


def problem(error: Any) -> dict[str, Any]:
    """One of pydantic's errors as the page reads it (`loc`, `msg`, `type`, and `input` when short)."""
    out: dict[str, Any] = {
        "type": str(error.get("type", "")),
        "loc": [p if isinstance(p, int) else _cut(str(p)) for p in error.get("loc", ())],
        "msg": _cut(str(error.get("msg", ""))),
    }
    value = error.get("input")
    if isinstance(value, int) and not isinstance(value, bool) and abs(value) >= 10**15:
        out["input"] = _cut(str(value))  # beyond what a page's number holds exactly
    elif value is None or isinstance(value, bool | int | float):
        out["input"] = value  # a non-finite float becomes null when rendered
    elif isinstance(value, str):
        out["input"] = _cut(value)
    return out


async def _invalid(_: Request, exc: Exception) -> JSONResponse:
    assert isinstance(exc, RequestValidationError)
    problems = [problem(e) for e in list(exc.errors())[:MAX_PROBLEMS]]
    return SafeJSONResponse({"detail": problems}, 422)


def install(app: FastAPI) -> None:
    """Answer every `HeapsegError` a route (or the session under it) raises with its status and message,
    and every refused body with its problems."""
    app.add_exception_handler(HeapsegError, _reply)
    app.add_exception_handler(RequestValidationError, _invalid)
