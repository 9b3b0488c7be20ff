"""The test client of the server's tests: on an address the gate serves."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any
from urllib.parse import urljoin

from fastapi.testclient import TestClient

BASE = "http://127.0.0.1:8000"
"""The test client's address: a host the server serves (the gate refuses TestClient's own "testserver")."""


class LocalClient(TestClient):
    """A test client on `BASE`, its websockets too (TestClient puts those on ws://testserver)."""

    def __init__(self, app: Any, **kwargs: Any) -> None:
        super().__init__(app, base_url=BASE, **kwargs)

    def websocket_connect(self, url: str, subprotocols: Sequence[str] | None = None, **kwargs: Any) -> Any:
        return super().websocket_connect(urljoin(BASE.replace("http", "ws", 1), url), subprotocols, **kwargs)
