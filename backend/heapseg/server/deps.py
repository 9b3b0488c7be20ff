"""Dependencies of the routes, as `Annotated` aliases: what the app wired (settings, session, hub, 3D view,
shipped files, the link to viser) and the caller's client id. The access token, the Host and the Origin
are checked before any route, by `gate.Gate`."""

from __future__ import annotations

from typing import Annotated

from fastapi import Depends, Header
from starlette.requests import HTTPConnection

from heapseg.server.files import Shipped
from heapseg.server.gate import Policy
from heapseg.server.hub import Hub
from heapseg.server.session import Session
from heapseg.server.settings import Settings
from heapseg.server.view3d import View3D
from heapseg.server.viserhost import ViserLink


def get_settings(conn: HTTPConnection) -> Settings:
    settings: Settings = conn.app.state.settings
    return settings


def get_policy(conn: HTTPConnection) -> Policy:
    policy: Policy = conn.app.state.policy
    return policy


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


SessionDep = Annotated[Session, Depends(get_session)]
SettingsDep = Annotated[Settings, Depends(get_settings)]
PolicyDep = Annotated[Policy, Depends(get_policy)]
HubDep = Annotated[Hub, Depends(get_hub)]
ViewerDep = Annotated[View3D | None, Depends(get_viewer)]
ShippedDep = Annotated[Shipped, Depends(get_shipped)]
ViserDep = Annotated[ViserLink | None, Depends(get_viser)]
ClientId = Annotated[str | None, Header(alias="X-Client-Id", max_length=64)]
"""The tab's id (the one its websocket's hello gave), sent with every control (the control lease); none or
empty: a program's control, which passes only while no client holds the lease."""
