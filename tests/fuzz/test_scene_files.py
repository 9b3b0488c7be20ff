"""Fuzzing `heapseg look` with scene files (issue 12): generated documents, texts and bytes, and the issue's
cases as fixed examples. Every case exits 0 or 2 with a message naming the file, never a traceback, within
its time and memory (see `harness`). A few hundred cases by default; thousands under ``pytest -m fuzz``."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from .harness import SETTINGS, Worker, check_case, worker  # noqa: F401  (the fixture)
from .scenes import SPLICES, document_text, mesh_folder, scene_bytes, scene_documents, scene_texts

QUICK = {"documents": 40, "texts": 40, "bytes": 40}
THOROUGH = {"documents": 1200, "texts": 600, "bytes": 400}


@pytest.fixture(scope="module")
def folder(tmp_path_factory: pytest.TempPathFactory) -> Path:
    path = tmp_path_factory.mktemp("scenes")
    mesh_folder(path)
    return path


def look(worker: Worker, folder: Path, content: str | bytes) -> dict[str, Any]:  # noqa: F811
    path = folder / "scene.yaml"
    if isinstance(content, str):
        content = content.encode("utf-8", errors="surrogatepass")  # a lone surrogate becomes bad UTF-8
    path.write_bytes(content)
    argv = ["look", str(path), "--json"]
    answer = worker.run(argv)
    check_case(answer, argv, str(path))
    return answer


ISSUE_CASES = [*SPLICES, "format: heapseg-scene/1\nrandom: {count: 40, seed: 3}\n"]


@pytest.mark.parametrize("splice", ISSUE_CASES, ids=range(len(ISSUE_CASES)))
def test_the_issues_cases_exit_cleanly(worker: Worker, folder: Path, splice: str) -> None:  # noqa: F811
    look(worker, folder, "format: heapseg-scene/1\n" + splice)


def test_a_valid_scene_is_looked_at(worker: Worker, folder: Path) -> None:  # noqa: F811
    trough = {"kind": "mesh", "file": "trough.obj", "class": "parcel", "mass": 0.3, "position": [0, 0]}
    flat = {"kind": "flat", "size": [0.2, 0.1, 0.004], "position": [0.1, 0]}
    doc = {"format": "heapseg-scene/1", "objects": [trough, flat]}
    assert look(worker, folder, document_text(doc))["code"] == 0


@pytest.mark.parametrize("seed", ["-1", str(2**31), str(10**30)])
def test_a_seed_numpy_refuses_exits_cleanly(worker: Worker, folder: Path, seed: str) -> None:  # noqa: F811
    path = folder / "seeded.yaml"
    path.write_text("format: heapseg-scene/1\nrandom: {count: 2}\n")
    argv = ["look", str(path), "--seed", seed]
    answer = worker.run(argv)
    check_case(answer, argv, str(path), prefix="heapseg look: the cell's seed must be a whole number 0 to")
    assert answer["code"] == 2


def test_a_symlink_to_dev_zero_as_the_scene(worker: Worker, folder: Path, tmp_path: Path) -> None:  # noqa: F811
    link = tmp_path / "zero.yaml"
    link.symlink_to("/dev/zero")
    argv = ["look", str(link)]
    check_case(worker.run(argv), argv, str(link))


def _documents(worker: Worker, folder: Path, doc: dict[str, Any]) -> None:  # noqa: F811
    look(worker, folder, document_text(doc))


@settings(max_examples=QUICK["documents"], **SETTINGS)
@given(doc=scene_documents())
@example(doc={"format": "heapseg-scene/1", "random": {"count": 2, "mix": {"parcel": 1e308, "flat": 1e308}}})
@example(doc={"format": "heapseg-scene/1", "objects": [{"kind": "mesh", "file": "sliver.obj", "class": "flat",
              "mass": 0.01, "position": [0, 0]}]})  # fmt: skip
def test_scene_documents(worker: Worker, folder: Path, doc: dict[str, Any]) -> None:  # noqa: F811
    _documents(worker, folder, doc)


@settings(max_examples=QUICK["texts"], **SETTINGS)
@given(text=scene_texts())
def test_scene_texts(worker: Worker, folder: Path, text: str) -> None:  # noqa: F811
    look(worker, folder, text)


@settings(max_examples=QUICK["bytes"], **SETTINGS)
@given(raw=scene_bytes())
def test_scene_bytes(worker: Worker, folder: Path, raw: bytes) -> None:  # noqa: F811
    look(worker, folder, raw)


@pytest.mark.fuzz
@settings(max_examples=THOROUGH["documents"], **SETTINGS)
@given(doc=scene_documents())
def test_scene_documents_thoroughly(worker: Worker, folder: Path, doc: dict[str, Any]) -> None:  # noqa: F811
    _documents(worker, folder, doc)


@pytest.mark.fuzz
@settings(max_examples=THOROUGH["texts"], **SETTINGS)
@given(text=scene_texts())
def test_scene_texts_thoroughly(worker: Worker, folder: Path, text: str) -> None:  # noqa: F811
    look(worker, folder, text)


@pytest.mark.fuzz
@settings(max_examples=THOROUGH["bytes"], **SETTINGS)
@given(raw=st.one_of(scene_bytes(), st.binary(max_size=4000)))
def test_scene_bytes_thoroughly(worker: Worker, folder: Path, raw: bytes) -> None:  # noqa: F811
    look(worker, folder, raw)
