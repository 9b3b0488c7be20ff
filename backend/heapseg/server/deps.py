"""Dependencies of the routes, as `Annotated` aliases: what the app wired (settings, session, hub, 3D view,
shipped files, the link to viser), the caller's client id, the access token check."""

from __future__ import annotations

import hmac
from typing import Annotated

from fastapi import Depends, Header, HTTPException
from starlette.requests import HTTPConnection

from heapseg.server.files import Shipped
from heapseg.server.hub import Hub
from heapseg.server.session import Session
from heapseg.server.settings import Settings
from heapseg.server.view3d import View3D
from heapseg.server.viserhost import ViserLink

COOKIE = "heapseg_token"


def token_ok(settings: Settings, cookie: str | None, header: str | None, query: str | None) -> bool:
    if settings.token is None:
        return True
    given = header.removeprefix("Bearer ").strip() if header else (cookie or query or "")
    return hmac.compare_digest(given.encode(), settings.token.encode())


def connection_token_ok(conn: HTTPConnection) -> bool:
    """Whether a request or a websocket carries the token (header, cookie or `?token=`)."""
    return token_ok(
        get_settings(conn),
        conn.cookies.get(COOKIE),
        conn.headers.get("authorization"),
        conn.query_params.get("token"),
    )


def get_settings(conn: HTTPConnection) -> Settings:
    settings: Settings = conn.app.state.settings
    return settings


def get_session(conn: HTTPConnection) -> Session:
    session: Session = conn.app.state.session
    return session


def get_hub(conn: HTTPConnection) -> Hub:
    hub: Hub = conn.app.state.hub
    return hub


def get_viewer(conn: HTTPConnection) -> View3D | None:
    viewer: View3D | None = conn.app.state.viewer
    return viewer


def get_shipped(conn: HTTPConnection) -> Shipped:
    shipped: Shipped = conn.app.state.shipped
    return shipped


def get_viser(conn: HTTPConnection) -> ViserLink | None:
    link: ViserLink | None = conn.app.state.viser
    return link


def require_token(conn: HTTPConnection) -> None:
    if not connection_token_ok(conn):
        raise HTTPException(401, "an access token is required (POST /api/auth)")


SessionDep = Annotated[Session, Depends(get_session)]
SettingsDep = Annotated[Settings, Depends(get_settings)]
HubDep = Annotated[Hub, Depends(get_hub)]
ViewerDep = Annotated[View3D | None, Depends(get_viewer)]
ShippedDep = Annotated[Shipped, Depends(get_shipped)]
ViserDep = Annotated[ViserLink | None, Depends(get_viser)]
ClientId = Annotated[str | None, Header(alias="X-Client-Id")]
"""The tab's id, sent with every control (the control lease)."""
