"""The plan of an evaluation: which (strategy, scene, seed) episodes to run, checked before anything runs.

Every bad argument (an unknown file, a bad seed range, two files with the same name) is a `PlanError`
naming the argument, so the CLI prints it and exits with status 2.
"""

from __future__ import annotations

import hashlib
import re
from dataclasses import dataclass
from pathlib import Path

from heapseg.errors import HeapsegError


class PlanError(HeapsegError):
    """An argument of `heapseg evaluate` is wrong: names the argument and what is wrong with it."""


Key = tuple[str, str, int]
"""(strategy name, scene name, seed): one episode, the unit of resuming."""


@dataclass(frozen=True)
class Job:
    """One episode to run; plain data so it pickles to a worker process or a Ray task."""

    strategy: str
    """The strategy's name (from its file)."""
    scene: str
    """The scene's name (from its file)."""
    seed: int
    strategy_file: str
    scene_file: str
    strategy_sha256: str
    scene_sha256: str
    max_actions: int | None = None

    @property
    def key(self) -> Key:
        return (self.strategy, self.scene, self.seed)


def parse_seeds(text: str) -> tuple[int, ...]:
    """``"0-99"`` -> 0..99; ``"3"``; ``"0-4,10,20-22"``. Ranges are inclusive and must not run backwards."""
    seeds: list[int] = []
    for part in text.split(","):
        m = re.fullmatch(r"\s*(\d+)\s*(?:-\s*(\d+)\s*)?", part)
        if m is None:
            raise PlanError(f"--seeds: {part.strip()!r} is not a seed or a range like 0-99 (in {text!r})")
        lo = int(m.group(1))
        hi = int(m.group(2)) if m.group(2) is not None else lo
        if hi < lo:
            raise PlanError(f"--seeds: the range {lo}-{hi} runs backwards (did you mean {hi}-{lo}?)")
        seeds.extend(range(lo, hi + 1))
    if len(set(seeds)) != len(seeds):
        raise PlanError(f"--seeds: {text!r} names a seed more than once")
    return tuple(seeds)


def expand_scenes(args: list[str]) -> list[Path]:
    """Scene files, and the ``*.yaml`` files directly in each directory (sorted)."""
    out: list[Path] = []
    for arg in args:
        p = Path(arg)
        if p.is_dir():
            found = sorted(p.glob("*.yaml"))
            if not found:
                raise PlanError(f"--scenes: the directory {arg} holds no *.yaml scene file")
            out.extend(found)
        elif p.is_file():
            out.append(p)
        else:
            raise PlanError(f"--scenes: no such file or directory: {arg}")
    return out


def sha256(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def scene_class(name: str) -> str:
    """The family a scene belongs to: its name without a trailing number (``mail-03`` -> ``mail``)."""
    return re.sub(r"-\d+$", "", name)


def plan(
    strategies: list[str], scenes: list[str], seeds: tuple[int, ...], max_actions: int | None = None
) -> list[Job]:
    """Load every file once (so a bad file fails before anything runs) and list the jobs."""
    from heapseg.control.loader import load_strategy
    from heapseg.scene import load_scene

    if not strategies:
        raise PlanError("--strategies: give at least one strategy file")
    if max_actions is not None and max_actions < 1:
        raise PlanError(f"--max-actions must be at least 1, got {max_actions}")
    named_strategies: dict[str, tuple[Path, str]] = {}
    for arg in strategies:
        p = Path(arg)
        if not p.is_file():
            raise PlanError(f"--strategies: no such file: {arg}")
        name = load_strategy(p).name
        if name in named_strategies:
            raise PlanError(f"--strategies: {arg} and {named_strategies[name][0]} are both named {name!r}")
        named_strategies[name] = (p, sha256(p))
    named_scenes: dict[str, tuple[Path, str]] = {}
    for p in expand_scenes(scenes):
        name = load_scene(p).name
        if name in named_scenes:
            raise PlanError(f"--scenes: {p} and {named_scenes[name][0]} are both named {name!r}")
        named_scenes[name] = (p, sha256(p))
    return [
        Job(sname, cname, seed, str(sp), str(cp), sh, ch, max_actions)
        for sname, (sp, sh) in named_strategies.items()
        for cname, (cp, ch) in named_scenes.items()
        for seed in seeds
    ]
