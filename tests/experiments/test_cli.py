"""`heapseg evaluate` refuses bad arguments with a clear message and exit status 2, running nothing."""

from __future__ import annotations

from pathlib import Path

import pytest

from heapseg.cli import main
from heapseg.experiments import PlanError, parse_seeds

from .conftest import ROOT

STRATEGY = str(ROOT / "strategies/strategy-1.yaml")
SCENE = str(ROOT / "scenes/dispersed.yaml")


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--strategies", "no-such.yaml", "--scenes", SCENE], "no such file: no-such.yaml"),
        (["--strategies", STRATEGY, "--scenes", "no-such-dir"], "no such file or directory: no-such-dir"),
        (["--strategies", STRATEGY, "--scenes", SCENE, "--seeds", "5-2"], "runs backwards"),
        (["--strategies", STRATEGY, "--scenes", SCENE, "--seeds", "x"], "'x' is not a seed"),
        (["--strategies", STRATEGY, "--scenes", SCENE, "--workers", "0"], "--workers must be at least 1"),
        (["--strategies", STRATEGY, "--scenes", SCENE, "--backend", "slurm"], "unknown backend 'slurm'"),
        (
            ["--strategies", STRATEGY, "--scenes", SCENE, "--max-actions", "0"],
            "--max-actions must be at least 1",
        ),
        (["--strategies", STRATEGY, STRATEGY, "--scenes", SCENE], "are both named 'strategy-1'"),
        (["--strategies", str(ROOT / "pyproject.toml"), "--scenes", SCENE], "pyproject.toml"),
    ],
)
def test_bad_argument_exits_2(
    args: list[str], message: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["evaluate", *args, "--out", str(tmp_path / "out"), "--no-progress"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("heapseg evaluate: ") and message in err, err
    assert not (tmp_path / "out").exists()


def test_seed_ranges() -> None:
    assert parse_seeds("0-99") == tuple(range(100))
    assert parse_seeds("3") == (3,)
    assert parse_seeds("0-2,10, 20-21") == (0, 1, 2, 10, 20, 21)
    for bad in ("", "-1", "1-", "a-b", "1.5", "0-3,2"):
        with pytest.raises(PlanError):
            parse_seeds(bad)


def test_the_paper_family_is_the_default_scene(tmp_path: Path) -> None:
    """Without --scenes an evaluation runs the paper's heaps."""
    from heapseg.cli import parser

    args = parser().parse_args(["evaluate", "--strategies", STRATEGY, "--out", str(tmp_path)])
    assert [Path(s) for s in args.scenes] == [ROOT / "scenes/families/paper.yaml"]
