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


def test_a_client_names_a_file_by_its_name_with_or_without_the_suffix(folder: Path) -> None:
    assert files.resolve("heap", folder) == folder / "heap.yaml"
    assert files.resolve("heap.yaml", folder) == folder / "heap.yaml"


def test_a_missing_file_is_refused_naming_the_folder(folder: Path) -> None:
    with pytest.raises(FileRequestError, match="no such file in scenes/"):
        files.resolve("missing", folder)


@pytest.mark.parametrize(
    "name", ["../outside", "../outside.yaml", "/etc/passwd", str(Path("scenes") / "heap.yaml"), "a\\b"]
)
def test_a_path_is_not_a_name(folder: Path, name: str) -> None:
    with pytest.raises(FileRequestError, match="a name, not a path"):
        files.resolve(name, folder)


@pytest.mark.parametrize(
    ("name", "why"),
    [
        ("", "empty"),
        (".yaml", "empty"),
        (".", "no leading dot"),
        (".hidden", "no leading dot"),
        ("x" * 65, "too long"),
        ("a..b", "no dot but"),
        ("name.yaml.yaml", "no dot but"),  # the suffix comes off once: scenes/ and strategies/ agree
        ("x\n", "outside the rule"),  # a `$` let this through: a file named x<newline>.yaml
        ("a\x00b", "outside the rule"),
        ("caf\u00e9", "outside the rule"),
        ("\ud800", "outside the rule"),
        ("a b", "outside the rule"),
        ("-x", "outside the rule"),
    ],
)
def test_bad_names_are_refused_saying_why(name: str, why: str) -> None:
    with pytest.raises(FileRequestError, match="a name is letters") as refused:
        files.checked_name(name)
    assert why in str(refused.value)
    assert "\n" not in str(refused.value) and "\x00" not in str(refused.value)  # quoted escaped


@pytest.mark.parametrize("name", ["heap", "heap.yaml", "a-b_c", "A1", "x" * 64])
def test_good_names_pass_without_their_suffix(name: str) -> None:
    assert files.checked_name(name) == name.removesuffix(".yaml")


def test_temporary_files_of_a_killed_save_are_removed_and_nothing_else(folder: Path) -> None:
    left = folder / ".heap.yaml.k3j_x9ab.tmp"
    left.write_text("half a file")
    keep = [folder / ".hidden.tmp", folder / "notes.tmp", folder / ".heap.yaml"]
    for p in keep:
        p.write_text("mine")
    assert files.clean_temporary(folder) == [left.name]
    assert not left.exists() and all(p.exists() for p in keep)
    assert (folder / "heap.yaml").exists()


def test_a_save_leaves_no_temporary_file_and_lists_only_nameable_files(folder: Path) -> None:
    files.save(folder, "mine", "a: 1\n", frozenset(), overwrite=False)
    assert sorted(p.name for p in folder.iterdir()) == ["heap.yaml", "mine.yaml"]
    (folder / "x\n.yaml").write_text("left by an older server")
    assert [e.name for e in files.listing(folder, frozenset())] == ["heap", "mine"]


def test_reading_a_file_is_bounded(folder: Path, tmp_path: Path) -> None:
    (folder / "big.yaml").write_text("x" * 100)
    with pytest.raises(FileRequestError, match="at most 10 bytes"):
        files.read_text(folder / "big.yaml", limit=10)
    (folder / "zero.yaml").symlink_to("/dev/zero")
    with pytest.raises(FileRequestError, match="not a regular file"):
        files.read_text(folder / "zero.yaml")
    assert files.read_text(folder / "heap.yaml") == "a: 1\n"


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
