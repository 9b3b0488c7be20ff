"""The built page (frontend/dist): its files, and index.html for every other path (the page routes
itself). Included last: it answers whatever no other route does."""

from __future__ import annotations

from pathlib import Path

from fastapi import APIRouter, Response
from fastapi.responses import FileResponse, HTMLResponse, JSONResponse

from heapseg.server.deps import SettingsDep

router = APIRouter(include_in_schema=False)
NOT_PAGES = ("api/", "ws", "viser")
"""Paths the page never has: an unknown one is a 404, not the page."""


@router.get("/{path:path}")
def frontend(path: str, settings: SettingsDep) -> Response:
    if path.startswith(NOT_PAGES):
        return JSONResponse({"detail": "not found"}, 404)
    static = settings.static_dir
    index = static / "index.html"
    if not index.is_file():
        return HTMLResponse(
            "<h1>Heapseg</h1><p>The frontend is not built: run <code>make frontend</code>.</p>", 503
        )
    full = page_file(static, path)
    return FileResponse(full if full is not None else index)


def page_file(static: Path, path: str) -> Path | None:
    """The file of `static` that `path` names, if any (never outside it; a name too long for the file
    system, or holding a NUL, names none)."""
    if not path:
        return None
    try:
        full = (static / path).resolve()
        return full if static.resolve() in full.parents and full.is_file() else None
    except (OSError, ValueError):
        return None
