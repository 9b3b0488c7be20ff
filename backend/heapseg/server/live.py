"""The one websocket for live state (/ws), and the proxy to viser's websocket (/viser)."""

from __future__ import annotations

import asyncio
import contextlib
import json
import time
from typing import Any

from fastapi import APIRouter, WebSocket, WebSocketDisconnect
from websockets.asyncio.client import connect

from heapseg import __version__
from heapseg.server import messages as M
from heapseg.server import views
from heapseg.server.deps import ws_token_ok
from heapseg.server.hub import Hub
from heapseg.server.session import Session

router = APIRouter()


@router.websocket("/ws")
async def live(ws: WebSocket) -> None:
    if not ws_token_ok(ws):
        await ws.close(code=4401, reason="access token required")
        return
    await ws.accept()
    session: Session = ws.app.state.session
    hub: Hub = ws.app.state.hub
    client = hub.add()
    settings = ws.app.state.settings
    hello = M.Hello(
        client.id, M.PROTOCOL_VERSION, __version__, session.controller, settings.token is not None, "/viser/"
    )
    await ws.send_text(views.encode(hello))
    client.sent += 1  # the page counts every message it handled, the hello too
    hub._deliver("diagram", views.encode(session.diagram_msg()), client.id)
    hub._deliver("log", views.encode(M.LogReset(session._log_entries())), client.id)
    point = session.history[session.cursor]
    hub._deliver("frame", views.encode(session.current_frame()), client.id)
    hub._deliver("range_image", point.image, client.id)
    hub._deliver("selection", views.encode(session.selection), client.id)
    sender = asyncio.create_task(_send(ws, client))
    try:
        while True:
            raw = await ws.receive_text()
            reply = _handle(session, hub, client.id, raw)
            if reply is not None:
                hub._deliver("log" if reply.type == "error" else "pong", views.encode(reply), client.id)
    except (WebSocketDisconnect, RuntimeError):
        pass
    finally:
        sender.cancel()
        hub.remove(client)
        session.release(client.id)


def _handle(session: Session, hub: Hub, client_id: str, raw: str) -> Any:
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


async def _send(ws: WebSocket, client: Any) -> None:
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


@router.websocket("/viser")
async def viser_proxy(ws: WebSocket) -> None:
    """viser's client connects to the page's own origin; this forwards to viser on loopback."""
    if not ws_token_ok(ws):
        await ws.close(code=4401)
        return
    port = ws.app.state.viser_port
    if port is None:
        await ws.close(code=4404)
        return
    protocols = [p.strip() for p in ws.headers.get("sec-websocket-protocol", "").split(",") if p.strip()]
    try:
        upstream = await connect(
            f"ws://127.0.0.1:{port}",
            subprotocols=protocols or None,  # type: ignore[arg-type]
            max_size=None,
            compression=None,
        )
    except OSError:
        await ws.close(code=1011)
        return
    await ws.accept(subprotocol=upstream.subprotocol)

    async def down() -> None:
        async for message in upstream:
            if isinstance(message, bytes):
                await ws.send_bytes(message)
            else:
                await ws.send_text(message)
            ws.app.state.viser_frames += 1

    async def up() -> None:
        while True:
            m = await ws.receive()
            if m["type"] == "websocket.disconnect":
                return
            if m.get("bytes") is not None:
                await upstream.send(m["bytes"])
            elif m.get("text") is not None:
                await upstream.send(m["text"])

    tasks = [asyncio.create_task(down()), asyncio.create_task(up())]
    try:
        await asyncio.wait(tasks, return_when=asyncio.FIRST_COMPLETED)
    finally:
        for t in tasks:
            t.cancel()
        await upstream.close()
        with contextlib.suppress(RuntimeError):
            await ws.close()
