"""/ws: the one websocket for live state. On connect: a hello, then what the session shows now; then the
hub's messages (flow-controlled by the page's acks) one way, and selections, pings and acks the other.

Whatever a client sends, the connection lives: a binary, oversized, too deeply nested or malformed message,
or one past the client's message budget, gets an error reply (at most one a second for the budget) and
changes nothing. A client that goes away is dropped quietly, and its control lease with it."""

from __future__ import annotations

import asyncio
import contextlib
import time
from collections.abc import Mapping
from typing import Any

from fastapi import APIRouter, WebSocket
from starlette.websockets import WebSocketDisconnect

from heapseg import __version__
from heapseg.server import messages as M
from heapseg.server import strictjson, views
from heapseg.server.bodies import MAX_INDEX
from heapseg.server.deps import HubDep, SessionDep, SettingsDep
from heapseg.server.hub import Client, Hub
from heapseg.server.session import Session

router = APIRouter()
VISER_PATH = "/viser/"
"""Where the page finds the 3D view (see `routes.viser`)."""
MAX_MESSAGE = 64 * 1024
"""Characters of a client message, at most (the page's are under 200)."""
MAX_DEPTH = 4
"""Nesting of a client message, at most (the page's are flat objects)."""
RATE, BURST = 200.0, 400.0
"""Messages a second a client may send, on average and in a burst (the page sends a few a second)."""
MAX_TIME = 1e15
"""A ping's `t`, at most in size (the page's clock in seconds is about 2e9)."""
MAX_REPLY = 300
"""Characters of an error reply's message, at most (it may quote what the client sent)."""
GONE = (WebSocketDisconnect, OSError, RuntimeError)
"""How a client that went away shows (uvicorn's ClientDisconnected is an OSError; Starlette raises
RuntimeError when the socket is used after it closed)."""


def greeting(session: Session) -> list[tuple[str, str | bytes]]:
    """What a newly connected client is sent after the hello, by hub key."""
    return [
        ("diagram", views.encode(session.diagram_msg())),
        ("log", views.encode(M.LogReset(session.timeline.entries()))),
        ("frame", views.encode(session.current_frame())),
        ("range_image", session.timeline.current.image),
        ("selection", views.encode(session.selection)),
    ]


class Budget:
    """A token bucket: `RATE` messages a second, `BURST` at once; counts what it refused."""

    def __init__(self, rate: float = RATE, burst: float = BURST) -> None:
        self.rate, self.burst = rate, burst
        self.tokens, self.at = burst, time.monotonic()
        self.refused = 0
        self._told = 0.0

    def take(self) -> bool:
        now = time.monotonic()
        self.tokens = min(self.burst, self.tokens + (now - self.at) * self.rate)
        self.at = now
        if self.tokens >= 1.0:
            self.tokens -= 1.0
            return True
        self.refused += 1
        return False

    def tell(self) -> bool:
        """Whether to tell the client about refused messages now (at most once a second)."""
        now = time.monotonic()
        if now - self._told < 1.0:
            return False
        self._told = now
        return True


@router.websocket("/ws")
async def live(ws: WebSocket, session: SessionDep, hub: HubDep, settings: SettingsDep) -> None:
    await ws.accept()
    client = hub.add()
    sender: asyncio.Task[None] | None = None
    try:
        hello = M.Hello(
            client.id,
            M.PROTOCOL_VERSION,
            __version__,
            session.lease.controller,
            settings.token is not None,
            VISER_PATH,
        )
        await ws.send_text(views.encode(hello))
        client.sent += 1  # the page counts every message it handled, the hello too
        for key, payload in greeting(session):
            hub.deliver(key, payload, client.id)
        sender = asyncio.create_task(_send(ws, client))
        budget = Budget()
        while True:
            message = await ws.receive()
            if message["type"] == "websocket.disconnect":
                break
            reply = _answer(session, hub, client.id, message, budget)
            if reply is not None:
                key = "log" if isinstance(reply, M.ErrorMsg) else "pong"
                hub.deliver(key, strictjson.dumps(M.to_dict(reply)), client.id)
    except GONE:
        pass
    finally:
        if sender is not None:
            sender.cancel()
            with contextlib.suppress(asyncio.CancelledError):
                await sender
        hub.remove(client)
        session.lease.release(client.id)


def _error(text: str) -> M.ErrorMsg:
    return M.ErrorMsg(text if len(text) <= MAX_REPLY else text[:MAX_REPLY] + "...")


def _answer(
    session: Session, hub: Hub, client_id: str, message: Mapping[str, Any], budget: Budget
) -> M.ErrorMsg | M.Pong | None:
    """The reply to a client's websocket message, if it has one."""
    if not budget.take():
        return (
            _error(f"too many messages: {budget.refused} dropped (at most {RATE:g} a second)")
            if budget.tell()
            else None
        )
    text = message.get("text")
    if text is None:
        return _error("binary messages are not accepted: a message is JSON text")
    try:
        msg = M.parse_client(strictjson.loads(text, MAX_MESSAGE, MAX_DEPTH))
    except ValueError as exc:  # strictjson.JsonRefused, M.MessageError
        return _error(f"malformed message: {exc}")
    return _handle(session, hub, client_id, msg)


def _handle(session: Session, hub: Hub, client_id: str, msg: Any) -> M.ErrorMsg | M.Pong | None:
    """A well-formed client message: its reply, if it has one."""
    if isinstance(msg, M.ClientHello):
        if msg.protocol != M.PROTOCOL_VERSION:
            return _error(f"protocol {msg.protocol} is not the server's {M.PROTOCOL_VERSION}: reload")
        return None
    if isinstance(msg, M.Ping):
        if abs(msg.t) > MAX_TIME:
            return _error(f"ping: t must be a time in seconds (at most {MAX_TIME:g})")
        return M.Pong(msg.t, time.time())
    if isinstance(msg, M.Ack):
        client = hub.clients.get(client_id)
        if client is not None:
            client.ack(msg.received)
        return None
    if isinstance(msg, M.Selection):
        if not (0 <= msg.object_id <= MAX_INDEX and 0 <= msg.region_id <= MAX_INDEX):
            return _error(f"selection: object_id and region_id are from 0 to {MAX_INDEX}")
        session.select(M.Selection(msg.object_id, msg.region_id, client_id))
    return None


async def _send(ws: WebSocket, client: Client) -> None:
    with contextlib.suppress(*GONE):
        while True:
            await client.event.wait()
            await client.credit()
            client.event.clear()
            for payload in client.take():
                if isinstance(payload, bytes):
                    await ws.send_bytes(payload)
                else:
                    await ws.send_text(payload)
                client.sent += 1
