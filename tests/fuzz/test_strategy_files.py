"""Fuzzing `heapseg verify` (and `heapseg run`) with strategy files (issue 12): mutated shipped strategies,
texts and bytes, the issue's cases as fixed examples. `verify` exits 0 or 1 (a check failed) for a file it
loads, 2 with a message naming the file for one it refuses; never a traceback, within time and memory."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest
from hypothesis import given, settings

from .harness import SETTINGS, Worker, check_case, worker  # noqa: F401  (the fixture)
from .scenes import SPLICES
from .strategies import MINIMAL, dump, numeric_mutants, strategy_bytes, strategy_documents, strategy_texts

ROOT = Path(__file__).resolve().parents[2]
ONE_PARCEL = (
    "format: heapseg-scene/1\nobjects:\n  - {kind: parcel, size: [0.1, 0.08, 0.05], position: [0, 0]}\n"
)
QUICK = {"documents": 50, "texts": 25, "bytes": 25, "runs": 3}
THOROUGH = {"documents": 1000, "texts": 400, "bytes": 200, "runs": 60}


@pytest.fixture(scope="module")
def folder(tmp_path_factory: pytest.TempPathFactory) -> Path:
    path = tmp_path_factory.mktemp("strategies")
    (path / "one-parcel.yaml").write_text(ONE_PARCEL)
    return path


def _write(folder: Path, content: str | bytes) -> Path:
    path = folder / "strategy.yaml"
    path.write_bytes(content.encode("utf-8", errors="surrogatepass") if isinstance(content, str) else content)
    return path


def verify(worker: Worker, folder: Path, content: str | bytes) -> dict[str, Any]:  # noqa: F811
    path = _write(folder, content)
    argv = ["verify", str(path)]
    answer = worker.run(argv)
    check_case(answer, argv, str(path), codes=(0, 1, 2), prefix=f"error: {path}")
    return answer


def run(worker: Worker, folder: Path, doc: dict[str, Any]) -> dict[str, Any]:  # noqa: F811
    path = _write(folder, dump(doc))
    argv = ["run", str(folder / "one-parcel.yaml"), "--strategy", str(path), "--max-actions", "3", "--json"]
    answer = worker.run(argv)
    check_case(answer, argv, str(path), prefix=f"heapseg run: {path}")
    return answer


ISSUE_CASES = [
    *SPLICES,
    "states:\n  1: start\n",
    "params: {shake_duration: 1000000000000}\n",
    "transitions:\n  - {from: START, action: shake, args: {duration: 1.0e12}}\n",
    "transitions:\n  - {from: START, action: shake, args: {duration: .nan}}\n",
    "transitions:\n" + "".join("  - {from: START, action: look}\n" for _ in range(1200)),
]


@pytest.mark.parametrize("splice", ISSUE_CASES, ids=range(len(ISSUE_CASES)))
def test_the_issues_cases_exit_cleanly(worker: Worker, folder: Path, splice: str) -> None:  # noqa: F811
    verify(worker, folder, "format: heapseg-strategy/1\nname: x\ninitial: START\n" + splice)


@pytest.mark.parametrize("path", sorted((ROOT / "strategies").glob("*.yaml")), ids=lambda p: p.stem)
def test_the_shipped_strategies_verify(worker: Worker, folder: Path, path: Path) -> None:  # noqa: F811
    assert verify(worker, folder, path.read_bytes())["code"] == 0


def test_a_huge_shake_in_code_ends_within_its_budget(worker: Worker, folder: Path) -> None:  # noqa: F811
    """The session-wedging shake: refused by the schema now; the run exits 2 at once."""
    doc = dict(MINIMAL, params={"shake_duration": 1e12})
    assert run(worker, folder, doc)["code"] == 2


@settings(max_examples=QUICK["documents"], **SETTINGS)
@given(doc=strategy_documents())
def test_strategy_documents(worker: Worker, folder: Path, doc: dict[str, Any]) -> None:  # noqa: F811
    verify(worker, folder, dump(doc))


@settings(max_examples=QUICK["texts"], **SETTINGS)
@given(text=strategy_texts())
def test_strategy_texts(worker: Worker, folder: Path, text: str) -> None:  # noqa: F811
    verify(worker, folder, text)


@settings(max_examples=QUICK["bytes"], **SETTINGS)
@given(raw=strategy_bytes())
def test_strategy_bytes(worker: Worker, folder: Path, raw: bytes) -> None:  # noqa: F811
    verify(worker, folder, raw)


@settings(max_examples=QUICK["runs"], **SETTINGS)
@given(doc=numeric_mutants())
def test_strategies_run(worker: Worker, folder: Path, doc: dict[str, Any]) -> None:  # noqa: F811
    run(worker, folder, doc)


@pytest.mark.fuzz
@settings(max_examples=THOROUGH["documents"], **SETTINGS)
@given(doc=strategy_documents())
def test_strategy_documents_thoroughly(worker: Worker, folder: Path, doc: dict[str, Any]) -> None:  # noqa: F811
    verify(worker, folder, dump(doc))


@pytest.mark.fuzz
@settings(max_examples=THOROUGH["texts"], **SETTINGS)
@given(text=strategy_texts())
def test_strategy_texts_thoroughly(worker: Worker, folder: Path, text: str) -> None:  # noqa: F811
    verify(worker, folder, text)


@pytest.mark.fuzz
@settings(max_examples=THOROUGH["bytes"], **SETTINGS)
@given(raw=strategy_bytes())
def test_strategy_bytes_thoroughly(worker: Worker, folder: Path, raw: bytes) -> None:  # noqa: F811
    verify(worker, folder, raw)


@pytest.mark.fuzz
@settings(max_examples=THOROUGH["runs"], **SETTINGS)
@given(doc=numeric_mutants())
def test_strategies_run_thoroughly(worker: Worker, folder: Path, doc: dict[str, Any]) -> None:  # noqa: F811
    run(worker, folder, doc)
