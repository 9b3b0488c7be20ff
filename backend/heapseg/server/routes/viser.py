"""/viser: the 3D view. viser's page (adapted for the iframe) and its websocket, forwarded to viser on
loopback, so the browser reaches everything on the workbench's own origin and token."""

from __future__ import annotations

import asyncio
import contextlib

from fastapi import APIRouter, Request, Response, WebSocket
from fastapi.responses import FileResponse, HTMLResponse, JSONResponse
from websockets.asyncio.client import connect

from heapseg.server.deps import ViserDep, connection_token_ok
from heapseg.server.viserhost import embedded_viser_index, viser_root

router = APIRouter(include_in_schema=False)
INDEX = "index.html"


@router.get("/viser/{path:path}")
def viser_files(path: str, request: Request) -> Response:
    if not connection_token_ok(request):
        return HTMLResponse("access token required", 401)
    root = viser_root()
    rel = path or INDEX
    full = (root / rel).resolve()
    if root.resolve() not in full.parents or not full.is_file():
        return JSONResponse({"detail": "not found"}, 404)
    if rel == INDEX:
        return HTMLResponse(embedded_viser_index(full))
    return FileResponse(full)


@router.websocket("/viser")
async def viser_proxy(ws: WebSocket, viser: ViserDep) -> None:
    """viser's client connects to the page's own origin; this forwards to viser on loopback."""
    if not connection_token_ok(ws):
        await ws.close(code=4401)
        return
    if viser is None:
        await ws.close(code=4404)
        return
    protocols = [p.strip() for p in ws.headers.get("sec-websocket-protocol", "").split(",") if p.strip()]
    try:
        upstream = await connect(
            f"ws://127.0.0.1:{viser.port}",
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
            viser.frames += 1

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
