"""Stepping one primitive: the action is held between primitives without changing what it does."""

from __future__ import annotations

import time
from typing import Any

from fastapi.testclient import TestClient

H: dict[str, str] = {}
"""A program's controls: no client id (no tab holds the lease)."""


def _post(client: TestClient, path: str, body: dict[str, Any] | None = None) -> dict[str, Any]:
    r = client.post(f"/api/session/{path}", json=body or {}, headers=H)
    assert r.status_code == 200, r.text
    out: dict[str, Any] = r.json()
    return out


def _outcome(f: dict[str, Any]) -> tuple[Any, ...]:
    return f["step"], f["automaton_state"], f["scene_state"], round(f["sim_time"], 6), f["held"]


def _plain_steps(client: TestClient, n: int) -> list[tuple[Any, ...]]:
    _post(client, "reset", {"seed": 0})
    return [_outcome(_post(client, "step")) for _ in range(n)]


def test_held_primitives_then_step_give_the_same_run(client: TestClient) -> None:
    plain = _plain_steps(client, 3)
    _post(client, "reset", {"seed": 0})
    first = _post(client, "step")
    held = _post(client, "step_primitive")
    assert held["step"] == first["step"] and held["history"] == first["history"]  # nothing recorded yet
    h1 = held["held"]
    assert h1 is not None and h1["primitive"] and h1["action"]
    h2 = _post(client, "step_primitive")["held"]
    if h2 is not None:  # the action went on by one primitive
        assert h2["sim_time"] > h1["sim_time"]
    status = client.get("/api/session").json()
    assert status["step"] == first["step"]
    after = [first, _post(client, "step"), _post(client, "step")]
    assert after[1]["held"] is None
    assert [_outcome(f) for f in after] == plain


def test_anything_else_abandons_the_held_action(client: TestClient) -> None:
    plain = _plain_steps(client, 2)
    _post(client, "reset", {"seed": 0})
    first = _post(client, "step")
    assert _post(client, "step_primitive")["held"] is not None
    _post(client, "step_primitive")
    back = _post(client, "seek", {"step": first["step"]})
    assert back["held"] is None and back["history"] == first["history"]
    assert _outcome(_post(client, "step")) == plain[1]  # the abandoned action left no trace


def test_run_goes_on_from_a_held_action(client: TestClient) -> None:
    _post(client, "reset", {"seed": 0})
    _post(client, "step")
    assert _post(client, "step_primitive")["held"] is not None
    _post(client, "run")
    for _ in range(200):
        s = client.get("/api/session").json()
        if s["history"] >= 4 or not s["running"]:
            break
        time.sleep(0.05)
    _post(client, "pause")
    s = client.get("/api/session").json()
    assert s["history"] >= 3 and not s["running"]
