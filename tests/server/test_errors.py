"""One exception handler: every error of the project a route raises becomes a reply with its status and
its message (`{"detail": ...}`, as FastAPI's own errors), never a 500 with a traceback."""

from __future__ import annotations

import pytest
from fastapi import FastAPI
from fastapi.testclient import TestClient

from heapseg.errors import HeapsegError, SceneError, StrategyError
from heapseg.server import errors
from heapseg.server.bodies import BreakpointsBody, SpeedBody
from heapseg.server.replies import ValidationReport

REPORT = ValidationReport(ok=False, loaded=False, errors=[], checks=[])


@pytest.mark.parametrize(
    ("exc", "status"),
    [
        (errors.LeaseError("client c2 holds it"), 409),
        (errors.FileExistsConflict("mine.yaml is an existing file"), 409),
        (errors.FileRequestError("'../x': a name is letters"), 400),
        (errors.NotFound("no strategy 'x'"), 404),
        (errors.SessionError("step 9 is not on the timeline"), 400),
        (SceneError("scenes/x.yaml", "objects[0].kind", "unknown kind"), 400),
        (StrategyError("strategies/x.yaml", "line 3", "bad"), 400),
        (HeapsegError("anything else the project refuses"), 400),
    ],
)
def test_each_error_gets_its_status_and_its_message(exc: HeapsegError, status: int) -> None:
    app = FastAPI()
    errors.install(app)

    @app.get("/fail")
    def fail() -> None:
        raise exc

    r = TestClient(app).get("/fail")
    assert r.status_code == status
    assert r.json() == {"detail": str(exc)}


def test_an_invalid_strategy_replies_with_its_report() -> None:
    app = FastAPI()
    errors.install(app)

    @app.get("/fail")
    def fail() -> None:
        raise errors.InvalidStrategy(REPORT)

    r = TestClient(app).get("/fail")
    assert r.status_code == 422 and r.json() == {"detail": REPORT.model_dump(mode="json")}


def test_a_lease_refusal_is_a_session_refusal_with_its_own_status() -> None:
    assert isinstance(errors.LeaseError("x"), errors.SessionError)
    assert errors.status_of(errors.LeaseError("x")) != errors.status_of(errors.SessionError("x"))


def _refusing_app() -> TestClient:
    app = FastAPI()
    errors.install(app)

    @app.post("/speed")
    def speed(body: SpeedBody) -> None:
        return None

    @app.post("/breakpoints")
    def breakpoints(body: BreakpointsBody) -> None:
        return None

    return TestClient(app)


def test_a_refused_body_with_a_nan_is_a_422_not_a_500() -> None:
    """FastAPI parses NaN, pydantic refuses it, and FastAPI's own handler echoed it into JSON it could not
    render (a 500 on every endpoint with a body). The gate refuses NaN first; this holds without it."""
    json_type = {"Content-Type": "application/json"}
    r = _refusing_app().post("/speed", content=b'{"speed": NaN}', headers=json_type)
    assert r.status_code == 422
    [problem] = r.json()["detail"]
    assert problem["loc"] == ["body", "speed"] and problem["input"] is None


def test_a_refused_body_quotes_only_short_scalars_and_few_problems() -> None:
    client = _refusing_app()
    r = client.post("/speed", json={"speed": "x" * 100_000})
    assert r.status_code == 422 and len(r.content) < 1000
    assert r.json()["detail"][0]["input"].endswith("...")
    r = client.post("/speed", json={"speed": {"deep": [1, 2, 3]}})
    assert "input" not in r.json()["detail"][0]
    r = client.post("/breakpoints", json={f"field{i}": i for i in range(500)})
    assert r.status_code == 422 and len(r.json()["detail"]) == errors.MAX_PROBLEMS
