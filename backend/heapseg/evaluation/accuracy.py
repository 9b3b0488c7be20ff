"""Scores of one Look against the truth, and their totals over many heaps.

- purity: the share of a region's pixels that show its majority object (mean over regions);
- over-segmentation: visible objects split into more than one region (share of visible objects);
- under-segmentation: regions whose majority object covers less than 80 % of them (share of regions);
- shape class: regions whose class is the class of their object's kind (parcel -> box, flat, tube);
- edges: perceived region edges mapped to object pairs, against the true "lies over" relation (an object
  rests on another or covers part of it from above, `Truth.over`); recall counts the true edges that are
  *visible* (both objects seen, their visible parts adjacent in the image), precision counts a perceived edge
  as right when it is any true edge;
- state: the perceived scene state equals the true one (a disagreement names the objects seen in some pixels
  that no region stands for, which is how a nearly hidden tube leaves a heap OVERLAPPED to vision, and the
  regions read as tubes that are not, or the reverse).
Regions of an object that lies on a hidden object are excluded from the shape score and listed instead: vision
alone cannot get them right (the paper's flat over a box).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import networkx as nx

from heapseg.evaluation.look_report import LookReport
from heapseg.evaluation.matching import adjacent_objects, object_edges
from heapseg.vocabulary import MailClass, Shape

UNDER_SEGMENTED_PURITY = 0.8


@dataclass(frozen=True)
class LookScore:
    regions: int
    purity_sum: float
    visible_objects: int
    over_segmented: int
    under_segmented: int
    shape_checked: int
    shape_right: int
    edges_found: int
    edges_found_right: int
    visible_true_edges: int
    visible_true_edges_found: int
    state_agrees: bool
    hidden: tuple[str, ...]
    """Objects no pixel of which is seen, and the vision state that they make wrong (if any)."""
    shape_errors: tuple[str, ...]
    unmatched: tuple[str, ...] = ()
    """Objects seen in some pixels that no region stands for (too few pixels, or only steep walls seen):
    with a tube among them, vision misses what makes the heap UNSTABLE."""


def score(report: LookReport) -> LookScore:
    truth = report.truth
    tg: nx.DiGraph = truth.graph
    matches = report.matches
    obj_labels = report.object_labels
    visible = {n for n in tg.nodes if tg.nodes[n]["visible_pixels"] >= 30}
    regions_of: dict[int, int] = {}
    for match in matches.values():
        if match.object:
            regions_of[match.object] = regions_of.get(match.object, 0) + 1
    covers_hidden = {u for u, v in tg.edges if v in truth.hidden}
    shape_checked = shape_right = 0
    shape_errors: list[str] = []
    for r in report.look.regions:
        m = matches.get(r.id)
        if m is None or not m.object or m.object not in tg.nodes or m.purity < UNDER_SEGMENTED_PURITY:
            continue
        if m.object in covers_hidden:
            continue
        want = MailClass(tg.nodes[m.object]["kind"]).shape
        shape_checked += 1
        if str(r.shape) == want:
            shape_right += 1
        else:
            shape_errors.append(f"region {r.id} ({tg.nodes[m.object]['name']}): {r.shape} for {want}")
    found = object_edges(report.look.graph, matches)
    true_edges = set(truth.over)
    adjacent = adjacent_objects(obj_labels)
    visible_edges = {
        (u, v) for u, v in true_edges if u in visible and v in visible and frozenset((u, v)) in adjacent
    }
    unmatched = tuple(
        f"{tg.nodes[n]['name']} ({tg.nodes[n]['visible_pixels']} px seen)"
        for n in sorted(tg.nodes)
        if tg.nodes[n]["visible_pixels"] > 0 and n not in regions_of
    )
    hidden = tuple(
        f"{tg.nodes[n]['name']} (seed {report.seed}: vision {report.look.state.name}, "
        f"truth {truth.state.name})"
        for n in truth.hidden
    )
    return LookScore(
        regions=len(matches),
        purity_sum=float(sum(m.purity for m in matches.values())),
        visible_objects=len(visible),
        over_segmented=sum(1 for o in visible if regions_of.get(o, 0) > 1),
        under_segmented=sum(1 for m in matches.values() if m.purity < UNDER_SEGMENTED_PURITY),
        shape_checked=shape_checked,
        shape_right=shape_right,
        edges_found=len(found),
        edges_found_right=len(found & true_edges),
        visible_true_edges=len(visible_edges),
        visible_true_edges_found=len(visible_edges & found),
        state_agrees=report.agrees,
        hidden=hidden,
        shape_errors=tuple(shape_errors),
        unmatched=unmatched,
    )


@dataclass
class Totals:
    """Sums of LookScores; the rates are computed from the sums (micro-averages)."""

    looks: int = 0
    regions: int = 0
    purity_sum: float = 0.0
    visible_objects: int = 0
    over_segmented: int = 0
    under_segmented: int = 0
    shape_checked: int = 0
    shape_right: int = 0
    edges_found: int = 0
    edges_found_right: int = 0
    visible_true_edges: int = 0
    visible_true_edges_found: int = 0
    states_agree: int = 0
    hidden: list[str] = field(default_factory=list)
    disagreements: list[str] = field(default_factory=list)

    def add(self, s: LookScore, label: str, vision: str, true_state: str) -> None:
        self.looks += 1
        for name in (
            "regions",
            "purity_sum",
            "visible_objects",
            "over_segmented",
            "under_segmented",
            "shape_checked",
            "shape_right",
            "edges_found",
            "edges_found_right",
            "visible_true_edges",
            "visible_true_edges_found",
        ):
            setattr(self, name, getattr(self, name) + getattr(s, name))
        self.states_agree += int(s.state_agrees)
        self.hidden.extend(s.hidden)
        if not s.state_agrees:
            causes = [f"no region for {', '.join(s.unmatched)}"] if s.unmatched else []
            causes += [e for e in s.shape_errors if Shape.TUBE in e]  # what makes UNSTABLE, or fails to
            why = f" ({'; '.join(causes)})" if causes else ""
            self.disagreements.append(f"{label}: vision {vision}, truth {true_state}{why}")

    def rates(self) -> dict[str, float]:
        def ratio(a: float, b: float) -> float:
            return a / b if b else float("nan")

        precision = ratio(self.edges_found_right, self.edges_found)
        recall = ratio(self.visible_true_edges_found, self.visible_true_edges)
        return {
            "region_purity": ratio(self.purity_sum, self.regions),
            "over_segmentation": ratio(self.over_segmented, self.visible_objects),
            "under_segmentation": ratio(self.under_segmented, self.regions),
            "shape_class_accuracy": ratio(self.shape_right, self.shape_checked),
            "edge_precision": precision,
            "edge_recall_visible": recall,
            "edge_f1_visible": ratio(2 * precision * recall, precision + recall),
            "state_agreement": ratio(self.states_agree, self.looks),
        }
