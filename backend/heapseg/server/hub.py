"""Fan-out of messages to websocket clients: newest-wins slots for superseding messages, a queue for the
rest. Publishing is thread-safe (the simulation thread publishes; the event loop sends).

Flow control: a page that acknowledges what it painted (`ack`) has at most `WINDOW` messages in flight, so
the newest-wins slots also win end to end: a slow page gets the latest frame and image, never a backlog in
its socket. A client that never acknowledges is sent to as fast as its socket takes."""

from __future__ import annotations

import asyncio
import contextlib
import itertools
import threading
from collections import deque
from dataclasses import dataclass, field
from typing import Any

Payload = str | bytes

COALESCED = ("diagram", "frame", "range_image", "selection", "lease")
"""Keys whose newest message replaces any unsent older one."""

WINDOW = 6
"""Messages sent but not yet acknowledged, at most, once a client acknowledges."""
ACK_TIMEOUT = 1.0
"""Seconds to wait for an acknowledgement before sending anyway (a hidden tab paints nothing)."""


@dataclass
class Client:
    id: str
    event: asyncio.Event = field(default_factory=asyncio.Event)
    slots: dict[str, Payload] = field(default_factory=dict)
    queue: deque[Payload] = field(default_factory=lambda: deque(maxlen=2000))
    sent: int = 0
    dropped: int = 0
    acked: int = -1
    """Messages the page has acknowledged (-1: it does not acknowledge)."""
    acks: asyncio.Event = field(default_factory=asyncio.Event)

    def ack(self, received: int) -> None:
        self.acked = max(self.acked, received)
        self.acks.set()

    async def credit(self) -> None:
        """Wait until fewer than WINDOW messages are unacknowledged (or ACK_TIMEOUT passes)."""
        if self.acked < 0:
            return
        with contextlib.suppress(TimeoutError):
            async with asyncio.timeout(ACK_TIMEOUT):
                while self.sent - self.acked >= WINDOW:
                    self.acks.clear()
                    await self.acks.wait()

    def take(self) -> list[Payload]:
        out = list(self.queue)
        self.queue.clear()
        for key in COALESCED:
            if key in self.slots:
                out.append(self.slots.pop(key))
        return out


class Hub:
    def __init__(self) -> None:
        self.clients: dict[str, Client] = {}
        self._loop: asyncio.AbstractEventLoop | None = None
        self._ids = itertools.count(1)
        self._lock = threading.Lock()

    def bind(self, loop: asyncio.AbstractEventLoop) -> None:
        self._loop = loop

    def add(self) -> Client:
        self._loop = asyncio.get_running_loop()
        with self._lock:
            client = Client(f"c{next(self._ids)}")
            self.clients[client.id] = client
        return client

    def connected(self, client_id: str) -> bool:
        """Whether a client with this id is connected now."""
        return client_id in self.clients

    def remove(self, client: Client) -> None:
        with self._lock:
            self.clients.pop(client.id, None)

    def publish(self, key: str, payload: Payload, to: str | None = None) -> None:
        """Queue `payload` for every client (or one); `key` in COALESCED makes it newest-wins."""
        loop = self._loop
        if loop is None or loop.is_closed():
            return
        with contextlib.suppress(RuntimeError):
            loop.call_soon_threadsafe(self.deliver, key, payload, to)

    def deliver(self, key: str, payload: Payload, to: str | None) -> None:
        """Queue `payload` now: on the event loop's thread only (`publish` from any other)."""
        for c in list(self.clients.values()):
            if to is not None and c.id != to:
                continue
            if key in COALESCED:
                if key in c.slots:
                    c.dropped += 1
                c.slots[key] = payload
            else:
                c.queue.append(payload)
            c.event.set()

    @staticmethod
    def stats(clients: dict[str, Client]) -> dict[str, Any]:
        return {c.id: {"sent": c.sent, "dropped": c.dropped} for c in clients.values()}
