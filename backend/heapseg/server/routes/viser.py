"""/viser: the 3D view. viser's page (adapted for the iframe) and its websocket, forwarded to viser on
loopback with the link's secret, so the browser reaches everything on the workbench's own origin, through
its gate (Host, Origin, token). A browser that goes away ends the forwarding quietly."""

from __future__ import annotations

import asyncio
import contextlib

from fastapi import APIRouter, Response, WebSocket
from fastapi.responses import FileResponse, HTMLResponse, JSONResponse
from starlette.websockets import WebSocketDisconnect
from websockets.asyncio.client import ClientConnection, connect
from websockets.exceptions import ConnectionClosed

from heapseg.server.deps import ViserDep
from heapseg.server.routes.frontend import page_file
from heapseg.server.viserhost import ViserLink, embedded_viser_index, viser_root

router = APIRouter(include_in_schema=False)
INDEX = "index.html"
MAX_UP = 1024 * 1024
"""Bytes of a message from the browser's 3D view, at most (viser's client sends camera poses and clicks)."""
GONE = (WebSocketDisconnect, ConnectionClosed, OSError, RuntimeError)
"""How a side that went away shows (uvicorn's ClientDisconnected is an OSError; Starlette raises
RuntimeError when the socket is used after it closed)."""
UPSTREAM_CLOSE = 0.3
"""Seconds closing the upstream connection waits for viser's side of the handshake before dropping it.

websockets waits 10 s by default, and the handshake cannot complete while the browser stalls: the
forwarding stops reading viser (its send to the browser blocks), so the client library's queue fills, it
stops reading the socket and never sees viser's close frame. At a SIGTERM uvicorn then cancelled that
proxy after its 1 s grace (a CancelledError traceback), and viser's stop waited ~9 s for the connection."""


@router.get("/viser/{path:path}")
def viser_files(path: str) -> Response:
    root = viser_root()
    full = page_file(root, path or INDEX)
    if full is None:
        return JSONResponse({"detail": "not found"}, 404)
    if full.name == INDEX and full.parent == root.resolve():
        return HTMLResponse(embedded_viser_index(full))
    return FileResponse(full)


@router.websocket("/viser")
async def viser_proxy(ws: WebSocket, viser: ViserDep) -> None:
    """viser's client connects to the page's own origin; this forwards to viser on loopback."""
    if viser is None:
        await ws.close(code=4404)
        return
    protocols = [p.strip() for p in ws.headers.get("sec-websocket-protocol", "").split(",") if p.strip()]
    try:
        upstream = await open_upstream(viser, protocols)
    except (TimeoutError, OSError, ConnectionClosed):
        await ws.close(code=1011)
        return
    try:
        await ws.accept(subprotocol=upstream.subprotocol)
        await _forward(ws, upstream, viser)
    except GONE:
        pass
    finally:
        await upstream.close()
        with contextlib.suppress(*GONE):
            await ws.close()


async def open_upstream(viser: ViserLink, protocols: list[str]) -> ClientConnection:
    """The forwarding's connection to viser on loopback, whose closing waits at most `UPSTREAM_CLOSE`."""
    return await connect(
        f"ws://127.0.0.1:{viser.port}",
        subprotocols=protocols or None,  # type: ignore[arg-type]
        additional_headers=viser.headers,
        max_size=None,
        compression=None,
        close_timeout=UPSTREAM_CLOSE,
    )


async def _forward(ws: WebSocket, upstream: ClientConnection, viser: ViserLink) -> None:
    """Both ways until either side goes; viser's protocol is binary: text from the browser is dropped."""

    async def down() -> None:
        async for message in upstream:
            if isinstance(message, bytes):
                await ws.send_bytes(message)
            else:
                await ws.send_text(message)
            viser.frames += 1

    async def up() -> None:
        while True:
            m = await ws.receive()
            if m["type"] == "websocket.disconnect":
                return
            data = m.get("bytes")
            if data is not None and len(data) <= MAX_UP:
                await upstream.send(data)

    tasks = [asyncio.create_task(down()), asyncio.create_task(up())]
    try:
        await asyncio.wait(tasks, return_when=asyncio.FIRST_COMPLETED)
    finally:
        for t in tasks:
            t.cancel()
        for t in tasks:  # retrieve each outcome: an exception left unread is logged at exit
            with contextlib.suppress(asyncio.CancelledError, *GONE):
                await t
