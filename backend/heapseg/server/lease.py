"""The control lease: one client (a browser tab) controls the session at a time; the others watch until they
take control. A control from a client without the lease is refused, and nothing changes."""

from __future__ import annotations

import threading
from collections.abc import Callable

from heapseg.server.errors import LeaseError


class ControlLease:
    def __init__(self, announce: Callable[[str | None], None]) -> None:
        """`announce(controller)` tells every client who controls the session now (None: nobody)."""
        self._announce = announce
        self._lock = threading.Lock()  # requests run on several threads
        self.controller: str | None = None

    def acquire(self, client: str, force: bool = False) -> None:
        """Take the lease; from another client only with `force` ("Take control")."""
        with self._lock:
            if self.controller not in (None, client) and not force:
                raise LeaseError(f"client {self.controller} controls the session (take control to override)")
            self.controller = client
        self._announce(client)

    def release(self, client: str) -> None:
        with self._lock:
            if self.controller != client:
                return
            self.controller = None
        self._announce(None)

    def check(self, client: str | None) -> None:
        """Refuse a control from `client` unless it holds the lease; the first client to control takes it."""
        with self._lock:
            holder = self.controller
        if holder is None and client:
            self.acquire(client)
        elif holder is not None and client != holder:
            raise LeaseError(f"client {client} does not hold the control lease ({holder} does)")
