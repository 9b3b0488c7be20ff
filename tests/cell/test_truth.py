"""Ground truth: support from contacts, 'lies over' from rays, hidden objects from the label image."""

from __future__ import annotations

from pathlib import Path

from heapseg.cell.cell import Cell
from heapseg.cell.truth import truth
from heapseg.perception.state import SceneState
from heapseg.scene import load_scene

SCENES = Path(__file__).resolve().parents[2] / "scenes"


def names(cell: Cell, edges: object) -> set[tuple[str, str]]:
    n = {e.id: e.spec.name for e in cell.objects}
    return {(n[u], n[v]) for u, v in edges}  # type: ignore[attr-defined]


def test_flat_over_box_is_overlapped_and_the_box_is_hidden() -> None:
    with Cell(load_scene(SCENES / "flat-over-box.yaml"), seed=0) as cell:
        t = truth(cell)
        assert t.state is SceneState.OVERLAPPED
        assert names(cell, t.graph.edges) == {("covering-flat", "hidden-box")}
        assert [cell.entry(i).spec.name for i in t.hidden] == ["hidden-box"]


def test_shingled_flats_make_a_true_cycle() -> None:
    with Cell(load_scene(SCENES / "ambiguous.yaml"), seed=0) as cell:
        t = truth(cell)
        assert t.state is SceneState.AMBIGUOUS
        assert names(cell, t.graph.edges) == {
            ("flat-a", "flat-b"),
            ("flat-b", "flat-c"),
            ("flat-c", "flat-a"),
        }


def test_dispersed_has_no_relations() -> None:
    with Cell(load_scene(SCENES / "dispersed.yaml"), seed=0) as cell:
        t = truth(cell)
        assert t.state is SceneState.DISPERSED and not t.over and not t.hidden


def test_lies_over_includes_support() -> None:
    with Cell(load_scene(SCENES / "overlapped.yaml"), seed=0) as cell:
        t = truth(cell)
        assert set(t.graph.edges) <= t.over
        assert ("parcel-top", "flat-base") in names(cell, t.over)
