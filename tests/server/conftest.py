from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import pytest
from fastapi.testclient import TestClient
from tests.server._client import LocalClient
from tests.server._fuzzing import TALLY

from heapseg.server.app import create_app
from heapseg.server.settings import ROOT, Settings


@pytest.fixture(scope="module")
def folders(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Path]:
    """Copies of scenes/ and strategies/, so saving never touches the shipped files."""
    base = tmp_path_factory.mktemp("files")
    out = []
    for name in ("scenes", "strategies"):
        d = base / name
        d.mkdir()
        for p in (ROOT / name).glob("*.yaml"):
            (d / p.name).write_text(p.read_text())
        out.append(d)
    return out[0], out[1]


@pytest.fixture(scope="module")
def client(folders: tuple[Path, Path]) -> Iterator[TestClient]:
    scenes, strategies = folders
    settings = Settings(
        scene=scenes / "overlapped.yaml",
        strategy=strategies / "strategy-1.yaml",
        scenes_dir=scenes,
        strategies_dir=strategies,
        viser=False,
    )
    with LocalClient(create_app(settings)) as c:
        yield c


def pytest_terminal_summary(terminalreporter: pytest.TerminalReporter) -> None:
    """The server fuzz tests' counts (requests by status, messages, the slowest, memory growth)."""
    line = TALLY.summary()
    if line is not None:
        terminalreporter.write_line(line)
