"""/ws: the one websocket for live state. On connect: a hello, then what the session shows now; then the
hub's messages (flow-controlled by the page's acks) one way, and selections, pings and acks the other."""

from __future__ import annotations

import asyncio
import json
import time

from fastapi import APIRouter, WebSocket, WebSocketDisconnect

from heapseg import __version__
from heapseg.server import messages as M
from heapseg.server import views
from heapseg.server.deps import HubDep, SessionDep, SettingsDep, connection_token_ok
from heapseg.server.hub import Client, Hub
from heapseg.server.session import Session

router = APIRouter()
VISER_PATH = "/viser/"
"""Where the page finds the 3D view (see `routes.viser`)."""


def greeting(session: Session) -> list[tuple[str, str | bytes]]:
    """What a newly connected client is sent after the hello, by hub key."""
    return [
        ("diagram", views.encode(session.diagram_msg())),
        ("log", views.encode(M.LogReset(session.timeline.entries()))),
        ("frame", views.encode(session.current_frame())),
        ("range_image", session.timeline.current.image),
        ("selection", views.encode(session.selection)),
    ]


@router.websocket("/ws")
async def live(ws: WebSocket, session: SessionDep, hub: HubDep, settings: SettingsDep) -> None:
    if not connection_token_ok(ws):
        await ws.close(code=4401, reason="access token required")
        return
    await ws.accept()
    client = hub.add()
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
    try:
        while True:
            raw = await ws.receive_text()
            reply = _handle(session, hub, client.id, raw)
            if reply is not None:
                key = "log" if isinstance(reply, M.ErrorMsg) else "pong"
                hub.deliver(key, views.encode(reply), client.id)
    except (WebSocketDisconnect, RuntimeError):
        pass
    finally:
        sender.cancel()
        hub.remove(client)
        session.lease.release(client.id)


def _handle(session: Session, hub: Hub, client_id: str, raw: str) -> M.ErrorMsg | M.Pong | None:
    """A client's message: its reply, if it has one."""
    try:
        msg = M.parse_client(json.loads(raw))
    except (ValueError, M.MessageError) as exc:
        return M.ErrorMsg(f"malformed message: {exc}")
    if isinstance(msg, M.ClientHello):
        if msg.protocol != M.PROTOCOL_VERSION:
            return M.ErrorMsg(f"protocol {msg.protocol} is not the server's {M.PROTOCOL_VERSION}: reload")
        return None
    if isinstance(msg, M.Ping):
        return M.Pong(msg.t, time.time())
    if isinstance(msg, M.Ack):
        client = hub.clients.get(client_id)
        if client is not None:
            client.ack(msg.received)
        return None
    if isinstance(msg, M.Selection):
        session.select(M.Selection(msg.object_id, msg.region_id, client_id))
    return None


async def _send(ws: WebSocket, client: Client) -> None:
    try:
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
    except (WebSocketDisconnect, RuntimeError, asyncio.CancelledError):
        pass
