"""The control lease: one client (a browser tab) controls the session at a time; the others watch until they
take control. A control from a client without the lease is refused, and nothing changes.

Only a connected client holds the lease: its id is the one its websocket's hello gave, and the lease ends
with that connection (a made-up or empty id would hold it for ever, releasable only by force). A control
without an id (a program's: curl, a bench) passes while nobody holds the lease, and takes nothing."""

from __future__ import annotations

import threading
from collections.abc import Callable

from heapseg.server.errors import LeaseError, SessionError

MAX_SHOWN = 24
"""Characters of a client id a refusal quotes."""


def _shown(client: str) -> str:
    return ascii(client[:MAX_SHOWN] + ("..." if len(client) > MAX_SHOWN else ""))


class UnknownClient(SessionError):
    """A client id that no connected client has."""


class ControlLease:
    def __init__(
        self, announce: Callable[[str | None], None], connected: Callable[[str], bool] = lambda _: True
    ) -> None:
        """`announce(controller)` tells every client who controls the session now (None: nobody);
        `connected(client)`: whether a client with that id is connected now."""
        self._announce = announce
        self._connected = connected
        self._lock = threading.Lock()  # requests run on several threads
        self.controller: str | None = None

    def acquire(self, client: str, force: bool = False) -> None:
        """Take the lease; from another client only with `force` ("Take control")."""
        with self._lock:
            if not client or not self._connected(client):
                raise UnknownClient(
                    f"client {_shown(client)} is not connected: the lease is held by the id /ws's hello gives"
                )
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
        """Refuse a control from `client` unless it holds the lease; the first client to control takes it.
        No id (None or empty): passes while nobody holds the lease."""
        with self._lock:
            holder = self.controller
        if holder is None and client:
            self.acquire(client)
        elif holder is not None and client != holder:
            who = f"client {_shown(client)}" if client else "a control without a client id"
            raise LeaseError(f"{who} does not hold the control lease ({holder} does)")
