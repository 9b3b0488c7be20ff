"""The Dockerfile (no Docker engine here): multi-stage, consistent with the Makefile and the frontend."""

from __future__ import annotations

import re

from heapseg.server.settings import ROOT


def test_dockerfile_stages_and_command() -> None:
    text = (ROOT / "Dockerfile").read_text()
    stages = re.findall(r"^FROM\s+(\S+)\s+AS\s+(\w+)", text, re.M)
    assert [s[1] for s in stages] == ["frontend", "runtime"]
    assert stages[0][0].startswith("node:20") and stages[1][0].startswith("python:3.11")
    assert "npm ci" in text and "npm run build" in text  # as the Makefile's frontend target
    assert "COPY --from=frontend /src/frontend/dist/ frontend/dist/" in text
    cmd = re.search(r"^CMD (.+)$", text, re.M)
    assert cmd and "heapseg serve --host 0.0.0.0" in cmd.group(1) and "--token" in cmd.group(1)
    makefile = (ROOT / "Makefile").read_text()
    assert "npm ci" in makefile and "npm run build" in makefile
    ignored = (ROOT / ".dockerignore").read_text().split()
    assert "frontend/node_modules/" in ignored and ".venv/" in ignored


def test_token_required_beyond_loopback() -> None:
    from heapseg.server.settings import Settings

    assert Settings(host="127.0.0.1").secured().token is None
    assert Settings(host="0.0.0.0").secured().token
    assert Settings(host="0.0.0.0", token="abc").secured().token == "abc"
