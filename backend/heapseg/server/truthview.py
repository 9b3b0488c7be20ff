"""The truth beside the vision, for the page: where the last Look agrees with the simulation and where it
does not (the scene state, objects hidden from the sensor, On-Top-Of edges vision missed or invented).

Evaluation only: computed from the cell's truth (`heapseg.cell.truth`) when the page asks, never read by the
robot. Edges are compared as `heapseg.evaluation.accuracy` scores them: a missed edge is a true one that the
image could show (both objects seen, their visible parts adjacent); an invented one is no true edge at all."""

from __future__ import annotations

import numpy as np

from heapseg.cell.cell import Cell
from heapseg.cell.truth import truth
from heapseg.evaluation.matching import adjacent_objects, match_regions, object_edges
from heapseg.perception.look import LookResult
from heapseg.server.replies import Reply

VISIBLE_PIXELS = 30


class TruthEdge(Reply):
    """`above` lies over `below` (object names; the regions showing them, 0: none)."""

    above: str
    below: str
    above_region: int
    below_region: int


class TruthReport(Reply):
    """The last Look against the simulation's truth."""

    step: int
    looked: bool
    """False before the first Look (nothing to compare)."""
    vision_state: str
    truth_state: str
    agrees: bool
    hidden: list[str]
    """Objects in the tray no pixel of which the sensor sees: only contact can find them."""
    missed: list[TruthEdge]
    """True edges the image could show that vision did not find."""
    invented: list[TruthEdge]
    """Edges vision found that are not true."""
    unseen_edges: list[TruthEdge]
    """True edges onto a hidden object (vision cannot find them)."""
    regions: dict[str, str]
    """Region id -> the object it mostly shows (its name; "tray" for a phantom)."""
    note: str


def report(step: int, cell: Cell, look: LookResult | None) -> TruthReport:
    """Compare `look` with the cell as it is now (the state the Look saw: the arm parked)."""
    if look is None:
        return TruthReport(
            step=step, looked=False, vision_state="", truth_state="", agrees=True, hidden=[], missed=[],
            invented=[], unseen_edges=[], regions={}, note="no Look yet: step or run to look",
        )  # fmt: skip
    labels = cell.label_image()
    tr = truth(cell, labels)
    g = tr.graph
    matches = match_regions(np.asarray(look.labels), labels)
    region_of = {m.object: r for r, m in sorted(matches.items()) if m.object}
    name = {n: str(g.nodes[n]["name"]) for n in g.nodes}

    def edge(u: int, v: int) -> TruthEdge:
        return TruthEdge(
            above=name.get(u, f"object {u}"),
            below=name.get(v, f"object {v}"),
            above_region=region_of.get(u, 0),
            below_region=region_of.get(v, 0),
        )

    found = object_edges(look.graph, matches)
    true_edges = set(tr.over)
    visible = {n for n in g.nodes if g.nodes[n]["visible_pixels"] >= VISIBLE_PIXELS}
    adjacent = adjacent_objects(labels)
    showable = {(u, v) for u, v in true_edges if {u, v} <= visible and frozenset((u, v)) in adjacent}
    hidden = set(tr.hidden)
    agrees = look.state == tr.state
    missed = sorted(showable - found)
    invented = sorted(found - true_edges)
    notes = [f"vision says {look.state.name}, the truth is {tr.state.name}"]
    if hidden:
        notes.append(f"hidden from the sensor: {', '.join(name[n] for n in sorted(hidden))}")
    if missed or invented:
        notes.append(f"{len(missed)} edge(s) missed, {len(invented)} invented")
    return TruthReport(
        step=step,
        looked=True,
        vision_state=look.state.name,
        truth_state=tr.state.name,
        agrees=agrees,
        hidden=[name[n] for n in sorted(hidden)],
        missed=[edge(u, v) for u, v in missed],
        invented=[edge(u, v) for u, v in invented],
        unseen_edges=[edge(u, v) for u, v in sorted(true_edges) if v in hidden or u in hidden],
        regions={
            str(r): name.get(m.object, "tray") if m.object else "tray" for r, m in sorted(matches.items())
        },
        note=("vision agrees with the truth" if agrees and not (missed or invented) else "; ".join(notes)),
    )
