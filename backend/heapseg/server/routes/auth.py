"""/api/config and /api/auth: whether the workbench needs an access token, and checking one."""

from __future__ import annotations

from fastapi import APIRouter, HTTPException, Request, Response

from heapseg import __version__
from heapseg.server.bodies import AuthBody
from heapseg.server.deps import PolicyDep
from heapseg.server.errors import refusal
from heapseg.server.gate import COOKIE, same_token
from heapseg.server.replies import AuthConfig, Authorized

router = APIRouter(prefix="/api", tags=["auth"])
COOKIE_LIFETIME = 12 * 3600
"""Seconds the token's cookie lasts (a working day): a browser left open asks again the next morning."""


@router.get("/config")
def config(request: Request, policy: PolicyDep) -> AuthConfig:
    """Whether a token is needed, and whether this browser has it."""
    return AuthConfig(
        token_required=policy.token is not None,
        authorized=policy.token_ok(request.headers),
        version=__version__,
    )


@router.post("/auth", responses=refusal(401, "Wrong token"))
def auth(body: AuthBody, request: Request, response: Response, policy: PolicyDep) -> Authorized:
    """Check the access token and keep it in a cookie (the page, its websocket and the 3D view use it). A
    server without a token (loopback) checks nothing and sets no cookie."""
    if policy.token is None:
        return Authorized(ok=True)
    if not same_token(body.token, policy.token):
        raise HTTPException(401, "wrong token")
    response.set_cookie(
        COOKIE,
        policy.token,  # the server's own: a client's text is never written into a header
        max_age=COOKIE_LIFETIME,
        httponly=True,
        samesite="strict",
        secure=request.url.scheme == "https",
    )
    return Authorized(ok=True)
