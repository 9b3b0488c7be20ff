"""Fixtures of the experiment tests: small plans over the shipped files, run by the synthetic episode."""

from __future__ import annotations

from pathlib import Path

import pytest

from heapseg.experiments import Job, parse_seeds, plan

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture
def jobs() -> list[Job]:
    """2 strategies x 3 scenes x 4 seeds = 24 jobs."""
    return plan(
        [str(ROOT / "strategies/strategy-1.yaml"), str(ROOT / "strategies/strategy-3.yaml")],
        [str(ROOT / f"scenes/{s}.yaml") for s in ("dispersed", "overlapped", "unstable")],
        parse_seeds("0-3"),
    )
