"""The browser workbench's server: FastAPI (REST + one websocket + the built frontend) and viser (3D).

`create_app(settings)` in `heapseg.server.app` wires it; `heapseg serve` runs it with uvicorn.
"""

from heapseg.server.settings import Settings

__all__ = ["Settings"]
