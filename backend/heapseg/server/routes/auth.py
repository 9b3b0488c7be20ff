"""/api/config and /api/auth: whether the workbench needs an access token, and checking one."""

from __future__ import annotations

from fastapi import APIRouter, HTTPException, Request, Response

from heapseg import __version__
from heapseg.server.bodies import AuthBody
from heapseg.server.deps import COOKIE, SettingsDep, token_ok
from heapseg.server.errors import refusal
from heapseg.server.replies import AuthConfig, Authorized

router = APIRouter(prefix="/api", tags=["auth"])


@router.get("/config")
def config(request: Request, settings: SettingsDep) -> AuthConfig:
    """Whether a token is needed, and whether this browser has it."""
    ok = token_ok(settings, request.cookies.get(COOKIE), request.headers.get("authorization"), None)
    return AuthConfig(token_required=settings.token is not None, authorized=ok, version=__version__)


@router.post("/auth", responses=refusal(401, "Wrong token"))
def auth(body: AuthBody, response: Response, settings: SettingsDep) -> Authorized:
    """Check the access token and keep it in a cookie (the page, its websocket and the 3D view use it)."""
    if not token_ok(settings, None, f"Bearer {body.token}", None):
        raise HTTPException(401, "wrong token")
    response.set_cookie(COOKIE, body.token, httponly=True, samesite="strict")
    return Authorized(ok=True)
