"""The gate in front of every route and websocket: the Host and Origin checks, JSON-only bodies and the access
token, in one ASGI middleware, so that no route can forget them. Why each: the README's threat model.

- Host: only the names this server is served under, so a DNS-rebound page (evil.example now resolving to
  127.0.0.1, its requests carrying `Host: evil.example`) reaches nothing.
- Origin: websocket handshakes and state-changing requests (POST, PUT, PATCH, DELETE) come from the page
  this server serves, or from a configured origin. Browsers send Origin on both; a request without it
  comes from a program (curl, a bench), which the Host check and the token judge.
- Bodies of state-changing requests: JSON only (a form or a text/plain POST needs no CORS preflight; refusing
  them closes CSRF even for a browser that sends no Origin), at most `MAX_BODY` bytes, standard JSON (no
  NaN, no Infinity) within `strictjson.MAX_DEPTH` levels.
- Token (when the server has one): from the Authorization header or the cookie, never from the URL; every
  route needs it but those `is_open` names (the page's own files, /api/config, /api/auth).
"""

from __future__ import annotations

import hmac
from collections.abc import Callable
from dataclasses import dataclass
from urllib.parse import urlsplit

from starlette.datastructures import Headers
from starlette.requests import cookie_parser
from starlette.types import ASGIApp, Message, Receive, Scope, Send
from starlette.websockets import WebSocketClose

from heapseg.errors import HeapsegError
from heapseg.server import strictjson
from heapseg.server.settings import WILDCARDS, Settings, is_loopback
from heapseg.server.strictjson import SafeJSONResponse

COOKIE = "heapseg_token"
STATE_CHANGING = frozenset({"POST", "PUT", "PATCH", "DELETE"})
MAX_BODY = 2 * 1024 * 1024
"""Bytes of a request body, at most (strategy text is the largest: its YAML is limited to far less)."""
JSON_TYPE = "application/json"
DEFAULT_PORTS = {"http": 80, "https": 443, "ws": 80, "wss": 443}
CLOSE_FORBIDDEN, CLOSE_UNAUTHORIZED = 4403, 4401
"""Websocket close codes of a refused handshake (HTTP's 403 and 401, in the private range)."""


@dataclass(frozen=True)
class Authority:
    """Where a request or a page is from: scheme, host name (lower case, no brackets) and port."""

    scheme: str
    host: str
    port: int

    @classmethod
    def parse(cls, scheme: str, netloc: str) -> Authority | None:
        """`netloc` (`host[:port]`) under `scheme`; None when it is not one."""
        if not netloc or any(c in netloc for c in "/?#@\\ \t") or not netloc.isascii():
            return None
        try:
            split = urlsplit(f"//{netloc}")
            port = split.port
        except ValueError:
            return None
        if not split.hostname:
            return None
        return cls(scheme, split.hostname.rstrip("."), port or DEFAULT_PORTS.get(scheme, 0))

    @classmethod
    def origin(cls, origin: str) -> Authority | None:
        """An Origin header (`scheme://host[:port]`); None for "null" or anything malformed."""
        scheme, sep, netloc = origin.partition("://")
        scheme = scheme.lower()
        if not sep or scheme not in ("http", "https"):
            return None
        return cls.parse(scheme, netloc)


@dataclass(frozen=True)
class Policy:
    """What the gate lets through, from the settings."""

    token: str | None
    loopback: bool
    wildcard: bool
    bound: str
    hosts: frozenset[str]
    origins: frozenset[Authority]

    @classmethod
    def of(cls, settings: Settings) -> Policy:
        origins = {Authority.origin(o) for o in settings.allowed_origins}
        if None in origins:
            bad = [o for o in settings.allowed_origins if Authority.origin(o) is None]
            raise HeapsegError(f"--allow-origin: not an origin (http[s]://host[:port]): {', '.join(bad)}")
        return cls(
            token=settings.token,
            loopback=settings.loopback,
            wildcard=settings.host in WILDCARDS,
            bound=settings.host.lower().strip("[]"),
            hosts=frozenset(h.lower().rstrip(".") for h in settings.allowed_hosts),
            origins=frozenset(o for o in origins if o is not None),
        )

    def host_refusal(self, host: Authority | None) -> str | None:
        """Why a request with this Host is not served (None: it is)."""
        if host is None:
            return "a request needs a valid Host header"
        name = host.host
        if name in self.hosts or name == self.bound:
            return None
        if (self.loopback or self.wildcard) and is_loopback(name):
            return None
        if self.wildcard and not self.hosts:
            return None  # every interface, any name: the token guards (it is always set off loopback)
        return (
            f"this server does not serve the host {name[:64]!r} (heapseg serve --allow-host NAME serves it)"
        )

    def origin_refusal(self, origin: str | None, fetch_site: str | None, own: Authority) -> str | None:
        """Why a page from `origin` may not use this server (None: it may). `own`: the request's own
        authority (its scheme and Host), which the page the server serves has."""
        if origin is None:
            if fetch_site in ("cross-site", "same-site"):  # a browser that left Origin out says this
                return f"a {fetch_site} request from a page this server did not serve"
            return None
        page = Authority.origin(origin)
        if page is not None and (page == own or page in self.origins):
            return None
        shown = origin[:80]
        return f"a page from {shown!r} may not use this workbench (heapseg serve --allow-origin ORIGIN)"

    def token_ok(self, headers: Headers) -> bool:
        """Whether the request carries the token: `Authorization: Bearer TOKEN` or the cookie."""
        if self.token is None:
            return True
        given = bearer(headers.get("authorization")) or cookie(headers.get("cookie"), COOKIE)
        return given is not None and same_token(given, self.token)


def bearer(header: str | None) -> str | None:
    if header is None:
        return None
    kind, _, value = header.partition(" ")
    return value.strip() if kind.lower() == "bearer" else None


def cookie(header: str | None, name: str) -> str | None:
    return cookie_parser(header).get(name) if header else None


def same_token(given: str, token: str) -> bool:
    """Constant-time comparison; any text (a lone surrogate too) compares, none raises."""
    return hmac.compare_digest(given.encode("utf-8", "surrogatepass"), token.encode("utf-8", "surrogatepass"))


def media_type(headers: Headers) -> str | None:
    value = headers.get("content-type")
    return value.split(";", 1)[0].strip().lower() if value is not None else None


class Refused(Exception):
    """A request the gate turns away: its status and why."""

    def __init__(self, status: int, detail: str) -> None:
        super().__init__(detail)
        self.status, self.detail = status, detail


class Gate:
    """The ASGI middleware. `is_open(scope)`: whether the route the request goes to needs no token."""

    def __init__(self, app: ASGIApp, policy: Policy, is_open: Callable[[Scope], bool]) -> None:
        self.app, self.policy, self.is_open = app, policy, is_open

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] not in ("http", "websocket"):
            await self.app(scope, receive, send)
            return
        try:
            self._check(scope)
            if scope["type"] == "http" and scope["method"] in STATE_CHANGING:
                receive = await self._json_body(scope, receive)
        except Refused as refusal:
            await self._refuse(scope, receive, send, refusal)
            return
        await self.app(scope, receive, send)

    def _check(self, scope: Scope) -> None:
        headers = Headers(scope=scope)
        scheme = "https" if scope.get("scheme") in ("https", "wss") else "http"
        own = Authority.parse(scheme, headers.get("host", ""))
        why = self.policy.host_refusal(own)
        if why is not None:
            raise Refused(421, why)
        assert own is not None
        if scope["type"] == "websocket" or scope["method"] in STATE_CHANGING:
            why = self.policy.origin_refusal(headers.get("origin"), headers.get("sec-fetch-site"), own)
            if why is not None:
                raise Refused(403, why)
        if not self.is_open(scope) and not self.policy.token_ok(headers):
            raise Refused(401, "an access token is required (POST /api/auth, or Authorization: Bearer)")

    async def _json_body(self, scope: Scope, receive: Receive) -> Receive:
        """Read the body (bounded), refuse it unless it is strict JSON or empty; the app reads it again."""
        headers = Headers(scope=scope)
        declared = headers.get("content-length", "0")
        if not declared.isdigit() or int(declared) > MAX_BODY:
            raise Refused(413, f"the body is limited to {MAX_BODY} bytes")
        chunks, size = [], 0
        while True:
            message = await receive()
            if message["type"] != "http.request":
                raise Refused(400, "the client went away mid-request")
            chunk = message.get("body", b"")
            size += len(chunk)
            if size > MAX_BODY:
                raise Refused(413, f"the body is limited to {MAX_BODY} bytes")
            chunks.append(chunk)
            if not message.get("more_body", False):
                break
        body = b"".join(chunks)
        kind = media_type(headers)
        if (body and kind != JSON_TYPE) or kind not in (None, JSON_TYPE):
            raise Refused(415, f"send JSON (Content-Type: {JSON_TYPE}), not {(kind or 'untyped data')[:40]}")
        if body:
            try:
                strictjson.loads(body, MAX_BODY)
            except strictjson.JsonRefused as exc:
                raise Refused(400, f"the body is not standard JSON: {exc}") from None
        return _replay(body, receive)

    async def _refuse(self, scope: Scope, receive: Receive, send: Send, refusal: Refused) -> None:
        if scope["type"] == "websocket":
            code = CLOSE_UNAUTHORIZED if refusal.status == 401 else CLOSE_FORBIDDEN
            await WebSocketClose(code, refusal.detail[:120])(scope, receive, send)
            return
        await SafeJSONResponse({"detail": refusal.detail}, refusal.status)(scope, receive, send)


def _replay(body: bytes, receive: Receive) -> Receive:
    """A `receive` that gives the app the body read already, then whatever the client sends next."""
    sent = False

    async def replay() -> Message:
        nonlocal sent
        if not sent:
            sent = True
            return {"type": "http.request", "body": body, "more_body": False}
        return await receive()

    return replay
