"""A shake that outlasts any test. Strategies may ask for at most 10 s of shaking (`heapseg.control.ranges`),
which a fast machine simulates in a few seconds; tests that must reset, pause, close or signal a server while
an action still runs make each physics step of the shake also sleep, so the longest shake takes minutes.

In-process: `with slow_shake(): ...`. For a `heapseg` subprocess: `SLOW_HEAPSEG + [args]`."""

from __future__ import annotations

import sys
import time
import types
from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any

import mujoco
import pytest

from heapseg.actions import shake

STEP_SLEEP = 0.02
"""Seconds each physics step of the shake also takes: 10 s simulated at 2 ms steps take 100 s more."""
LONGEST = 10.0
"""Seconds of simulated shaking: the most a strategy may ask for."""

SLOW_HEAPSEG = [
    sys.executable,
    "-c",
    "import sys; from tests._slowshake import install; install(); "
    "from heapseg.cli import main; sys.exit(main())",
]
"""`heapseg` with the slow shake installed (run it with the project root as the working directory)."""


def _slow_step(m: Any, d: Any) -> None:
    time.sleep(STEP_SLEEP)
    mujoco.mj_step(m, d)


def _slow_mujoco() -> types.SimpleNamespace:
    return types.SimpleNamespace(mj_step=_slow_step, mj_name2id=mujoco.mj_name2id, mjtObj=mujoco.mjtObj)


def install() -> None:
    """Slow the shake for the rest of this process."""
    shake.mujoco = _slow_mujoco()  # type: ignore[assignment]


@contextmanager
def slow_shake() -> Iterator[None]:
    """Slow the shake while the block runs."""
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(shake, "mujoco", _slow_mujoco())
        yield
