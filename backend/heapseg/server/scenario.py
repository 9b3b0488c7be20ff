"""A scenario: one file (or URL) that reopens the same moment elsewhere: the scene's text, the running
strategy's text, the seed and the step. Loading one resets the session to its scene, strategy and seed and
steps it to its step (a run is deterministic for these), so a colleague sees what the sender saw.

The file is JSON the page downloads and uploads; the texts in it are checked by the scene and strategy
loaders like any file, with errors naming the scenario's part, the line and the field. Nothing in it runs."""

from __future__ import annotations

import hashlib
import tempfile
from dataclasses import replace
from pathlib import Path
from typing import Literal

from pydantic import Field

from heapseg.control.model import Strategy
from heapseg.errors import SceneError
from heapseg.scene.loader import parse_scene
from heapseg.scene.spec import SceneSpec
from heapseg.server import files, reports
from heapseg.server import messages as M
from heapseg.server.bodies import MAX_SEED, Body
from heapseg.server.errors import InvalidStrategy, SessionError
from heapseg.server.session import Session
from heapseg.yamlfile import parse_yaml

FORMAT: Literal["heapseg-scenario/1"] = "heapseg-scenario/1"
MAX_STEP = 500
FILE_NAME = rf"^{files.NAME.pattern}(\{files.SUFFIX})?$"
"""A file name as the server takes names (no path, no dot but the suffix's): it names files here."""


class Scenario(Body):
    """A moment of a session: scene, strategy, seed and step."""

    format: Literal["heapseg-scenario/1"]
    scene_file: str = Field(max_length=200, pattern=FILE_NAME)
    """The scene's file name where it was made (shown; the text is what is loaded)."""
    scene: str = Field(max_length=2_000_000)
    """The scene file's text (heapseg-scene/1)."""
    strategy_file: str = Field(max_length=200, pattern=FILE_NAME)
    strategy: str = Field(max_length=2_000_000)
    """The running strategy's text (heapseg-strategy/1), as applied, saved or not."""
    seed: int = Field(ge=0, le=MAX_SEED)
    step: int = Field(ge=0, le=MAX_STEP)
    """The step the timeline showed."""


def current(scene_path: Path, strategy_path: Path, strategy_text: str, seed: int, step: int) -> Scenario:
    """The scenario of a session showing `step`."""
    try:
        scene_text = scene_path.read_text(encoding="utf-8")
    except OSError as exc:
        raise SessionError(f"the session's scene file {scene_path.name} cannot be read: {exc}") from None
    return Scenario(
        format=FORMAT,
        scene_file=scene_path.name,
        scene=scene_text,
        strategy_file=strategy_path.name,
        strategy=strategy_text,
        seed=seed,
        step=step,
    )


def checked(s: Scenario, scenes_dir: Path) -> tuple[SceneSpec, Strategy]:
    """The scenario's scene spec and strategy; a `SceneError` or `InvalidStrategy` naming the part, the
    line and the field when either does not load."""
    # Parsed as if it were in scenes/ (mesh files are named relative to it); errors name the scenario.
    as_file = str(scenes_dir / Path(s.scene_file).name)
    try:
        data, lines = parse_yaml(s.scene, as_file, SceneError)
        scene = parse_scene(data, as_file, lines)
    except SceneError as exc:
        raise SceneError(f"the scenario's scene ({s.scene_file})", exc.where, exc.detail) from None
    strategy, report = reports.validate(s.strategy, f"scenario strategy ({s.strategy_file})")
    if strategy is None or not report.ok:
        raise InvalidStrategy(report)
    # Loaded, it is the strategy file it came from (the page names, validates and saves it by that name).
    return scene, replace(strategy, path=f"strategies/{strategy_file(s)}")


def strategy_file(s: Scenario) -> str:
    """The scenario's strategy file name, with its suffix."""
    return s.strategy_file.removesuffix(files.SUFFIX) + files.SUFFIX


def scene_file(s: Scenario, scenes_dir: Path) -> Path:
    """A file holding the scenario's scene text: the one in `scenes_dir` when it is the same, else a copy
    in a temporary folder (so the session's scene can be shared again as it came)."""
    same = scenes_dir / Path(s.scene_file).name
    if same.is_file() and same.read_text(encoding="utf-8") == s.scene:
        return same
    digest = hashlib.sha256(s.scene.encode()).hexdigest()[:16]
    copy = Path(tempfile.gettempdir()) / "heapseg-scenarios" / digest / Path(s.scene_file).name
    copy.parent.mkdir(parents=True, exist_ok=True)
    copy.write_text(s.scene, encoding="utf-8")
    return copy


def load(session: Session, s: Scenario, scenes_dir: Path, strategies_dir: Path) -> M.Frame:
    """Reset `session` to the scenario's scene, strategy and seed and step it to the scenario's step (or
    to the run's end, if it ends before)."""
    scene, strategy = checked(s, scenes_dir)
    session.pause()
    session.scene_path = scene_file(s, scenes_dir)
    session.scene = scene
    session.strategy = strategy  # its text is the scenario's (Strategy.source)
    session.strategy_path = strategies_dir / strategy_file(s)
    frame = session.reset(s.seed)
    while frame.step < s.step and not frame.done:
        frame = session.step()
    return frame
