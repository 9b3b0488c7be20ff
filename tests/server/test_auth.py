"""The access token on the workbench itself: asked for by every route but the page and the config (the API
docs too), kept in a cookie with a lifetime (Secure under TLS), never echoed; none on loopback."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import pytest
from fastapi.testclient import TestClient
from starlette.websockets import WebSocketDisconnect
from tests.server._client import LocalClient

from heapseg.server.app import create_app
from heapseg.server.routes.auth import COOKIE_LIFETIME
from heapseg.server.settings import Settings

TOKEN = "t0ken-for-tests"
BEARER = {"Authorization": f"Bearer {TOKEN}"}


@pytest.fixture(scope="module")
def guarded(folders: tuple[Path, Path]) -> Iterator[TestClient]:
    scenes, strategies = folders
    settings = Settings(
        scene=scenes / "empty.yaml",
        strategy=strategies / "strategy-1.yaml",
        scenes_dir=scenes,
        strategies_dir=strategies,
        viser=False,
        token=TOKEN,
    )
    with LocalClient(create_app(settings)) as c:
        yield c


def test_on_loopback_auth_neither_needs_nor_echoes_a_token(client: TestClient) -> None:
    r = client.post("/api/auth", json={"token": "anything-at-all"})
    assert r.status_code == 200 and r.json() == {"ok": True}
    assert "set-cookie" not in r.headers


def test_a_huge_token_is_refused_before_it_is_compared(client: TestClient) -> None:
    r = client.post("/api/auth", json={"token": "x" * 5_000_000})
    assert r.status_code == 413 and "set-cookie" not in r.headers
    r = client.post("/api/auth", json={"token": "x" * 10_000})
    assert r.status_code == 422 and "set-cookie" not in r.headers


def test_with_a_token_only_the_page_and_the_config_answer_without_it(guarded: TestClient) -> None:
    assert guarded.get("/api/config").json()["token_required"] is True
    assert guarded.get("/").status_code in (200, 503)  # the page (503: not built), which asks for the token
    for path in ("/api/session", "/api/strategies", "/docs", "/openapi.json", "/viser/"):
        assert guarded.get(path).status_code == 401, path
        assert guarded.get(path, headers=BEARER).status_code == 200, path


def test_a_wrong_token_gets_no_cookie_and_the_right_one_a_cookie_with_a_lifetime(guarded: TestClient) -> None:
    wrong = guarded.post("/api/auth", json={"token": "guess"})
    assert wrong.status_code == 401 and "set-cookie" not in wrong.headers
    right = guarded.post("/api/auth", json={"token": TOKEN})
    cookie = right.headers["set-cookie"]
    assert right.status_code == 200 and cookie.startswith(f"heapseg_token={TOKEN};")
    assert f"Max-Age={COOKIE_LIFETIME}" in cookie and "HttpOnly" in cookie and "SameSite=strict" in cookie
    assert "Secure" not in cookie  # plain HTTP: a Secure cookie would never come back
    assert guarded.get("/api/config").json()["authorized"] is True  # the client keeps the cookie
    guarded.cookies.clear()


def test_under_tls_the_cookie_is_secure(guarded: TestClient) -> None:
    tls = TestClient(guarded.app, base_url="https://127.0.0.1:8443")
    cookie = tls.post("/api/auth", json={"token": TOKEN}).headers["set-cookie"]
    assert "Secure" in cookie


def test_the_websocket_needs_the_token_from_the_cookie_or_the_header(guarded: TestClient) -> None:
    with pytest.raises(WebSocketDisconnect) as refused, guarded.websocket_connect("/ws"):
        pass
    assert refused.value.code == 4401
    with guarded.websocket_connect("/ws", headers=BEARER) as ws:
        assert ws.receive_json()["token_required"] is True
