"""Dependencies of the routes: the session, the caller's client id, the access token check."""

from __future__ import annotations

import hmac
from typing import Annotated

from fastapi import Depends, Header, HTTPException, Request, WebSocket

from heapseg.server.session import Session
from heapseg.server.settings import Settings

COOKIE = "heapseg_token"


def token_ok(settings: Settings, cookie: str | None, header: str | None, query: str | None) -> bool:
    if settings.token is None:
        return True
    given = header.removeprefix("Bearer ").strip() if header else (cookie or query or "")
    return hmac.compare_digest(given.encode(), settings.token.encode())


def get_settings(request: Request) -> Settings:
    settings: Settings = request.app.state.settings
    return settings


def get_session(request: Request) -> Session:
    session: Session = request.app.state.session
    return session


def require_token(request: Request) -> None:
    s = get_settings(request)
    if not token_ok(
        s,
        request.cookies.get(COOKIE),
        request.headers.get("authorization"),
        request.query_params.get("token"),
    ):
        raise HTTPException(401, "an access token is required (POST /api/auth)")


def ws_token_ok(ws: WebSocket) -> bool:
    s: Settings = ws.app.state.settings
    return token_ok(s, ws.cookies.get(COOKIE), ws.headers.get("authorization"), ws.query_params.get("token"))


SessionDep = Annotated[Session, Depends(get_session)]
SettingsDep = Annotated[Settings, Depends(get_settings)]
ClientId = Annotated[str | None, Header(alias="X-Client-Id")]
