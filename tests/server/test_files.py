"""Files the client names: only plain names, only inside their folder; writes never clobber unasked."""

from __future__ import annotations

from pathlib import Path

import pytest

from heapseg.server import files
from heapseg.server.errors import FileExistsConflict, FileRequestError, NotFound


@pytest.fixture
def folder(tmp_path: Path) -> Path:
    d = tmp_path / "scenes"
    d.mkdir()
    (d / "heap.yaml").write_text("a: 1\n")
    (tmp_path / "outside.yaml").write_text("b: 2\n")
    return d


def test_a_client_names_a_file_by_name_or_by_a_path_inside_the_folder(folder: Path) -> None:
    assert files.resolve("heap", folder) == (folder / "heap.yaml").resolve()
    assert files.resolve("heap.yaml", folder) == (folder / "heap.yaml").resolve()
    assert files.resolve(str(folder / "heap.yaml"), folder) == (folder / "heap.yaml").resolve()


@pytest.mark.parametrize("name", ["../outside", "../outside.yaml", "/etc/passwd", "missing"])
def test_names_outside_the_folder_or_missing_are_refused(folder: Path, name: str) -> None:
    with pytest.raises(FileRequestError, match="scenes/"):
        files.resolve(name, folder)


@pytest.mark.parametrize("name", ["../x", "a/b", ".hidden", "", "x" * 65, "a..b"])
def test_bad_names_are_refused(name: str) -> None:
    with pytest.raises(FileRequestError, match="a name is letters"):
        files.checked_name(name)


def test_saving_over_a_file_needs_overwrite_and_names_the_file(folder: Path) -> None:
    with pytest.raises(FileExistsConflict, match=r"heap\.yaml is a shipped file"):
        files.save(folder, "heap", "c: 3\n", frozenset({"heap.yaml"}), overwrite=False)
    with pytest.raises(FileExistsConflict, match="an existing file"):
        files.save(folder, "heap", "c: 3\n", frozenset(), overwrite=False)
    assert files.save(folder, "heap", "c: 3\n", frozenset(), overwrite=True).read_text() == "c: 3\n"
    assert [e.name for e in files.listing(folder, frozenset())] == ["heap"]


def test_a_named_file_must_exist(folder: Path) -> None:
    assert files.named(folder, "heap", "scene") == folder / "heap.yaml"
    with pytest.raises(NotFound, match="no scene 'nope' in scenes/"):
        files.named(folder, "nope", "scene")
