"""A session wedged by an endless action (the longest shake a strategy may ask for, each physics step slowed:
`tests._slowshake`) can still be reset, paused, summarised and closed."""

from __future__ import annotations

import re
import threading
import time
from collections.abc import Iterator
from pathlib import Path

import pytest
from fastapi.testclient import TestClient
from tests._slowshake import LONGEST, slow_shake
from tests.server._client import LocalClient

from heapseg.server.app import create_app
from heapseg.server.session import PAUSE_WAIT
from heapseg.server.settings import ROOT, Settings


@pytest.fixture(scope="module")
def wedged(tmp_path_factory: pytest.TempPathFactory, folders: tuple[Path, Path]) -> Iterator[TestClient]:
    text = (ROOT / "strategies" / "strategy-1.yaml").read_text()
    text, n = re.subn(r"shake_duration: [0-9.]+", f"shake_duration: {LONGEST}", text)
    assert n == 1
    strategy = tmp_path_factory.mktemp("endless") / "endless-shake.yaml"
    strategy.write_text(text)
    scenes, strategies = folders
    settings = Settings(
        scene=scenes / "overlapped.yaml",
        strategy=strategy,
        scenes_dir=scenes,
        strategies_dir=strategies,
        viser=False,
    )
    with slow_shake(), LocalClient(create_app(settings)) as c:
        yield c


def _shake_in_background(client: TestClient) -> tuple[threading.Thread, list[int]]:
    """A manual shake (the endless one), from another thread; its status lands in the list."""
    assert client.post("/api/session/reset", json={}).status_code == 200
    assert client.post("/api/session/step", json={}).status_code == 200  # the first Look
    status: list[int] = []
    thread = threading.Thread(
        target=lambda: status.append(client.post("/api/session/manual", json={"kind": "shake"}).status_code)
    )
    thread.start()
    time.sleep(1.0)  # the shake is under way
    assert thread.is_alive(), "the shake should still be running"
    return thread, status


def test_a_reset_interrupts_the_endless_action(wedged: TestClient) -> None:
    thread, status = _shake_in_background(wedged)
    t0 = time.monotonic()
    r = wedged.post("/api/session/reset", json={})
    assert r.status_code == 200 and r.json()["step"] == 0
    thread.join(30)
    assert status == [409], "the shake was told it was interrupted"
    assert time.monotonic() - t0 < 30  # not the 120 s of a request timing out
    assert wedged.get("/api/session/summary").status_code == 200


def test_a_pause_lets_the_step_run_its_grace_then_interrupts_it(wedged: TestClient) -> None:
    thread, status = _shake_in_background(wedged)
    t0 = time.monotonic()
    r = wedged.post("/api/session/pause", json={})
    assert r.status_code == 200 and not r.json()["running"]
    waited = time.monotonic() - t0
    thread.join(30)
    assert status == [409] and PAUSE_WAIT - 1.5 <= waited < PAUSE_WAIT + 25
    log = wedged.get("/api/session/frame").json()
    assert log["step"] == 1, "back at the step before the shake"


def test_closing_the_session_stops_the_endless_action(wedged: TestClient) -> None:
    thread, status = _shake_in_background(wedged)
    session = wedged.app.state.session  # type: ignore[attr-defined]
    t0 = time.monotonic()
    session.close()
    assert time.monotonic() - t0 < 10 and not session.worker._thread.is_alive()
    thread.join(30)
    assert status and status[0] in (409, 503)
