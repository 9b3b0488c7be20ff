"""The shape rules: which of the paper's generic shapes (flat, box, tube) a measured region is.

`SHAPE_RULES` is tried in order and the first rule that holds decides. Rule 1 reads the region's own fit;
the flat rules read the whole surface the region is a fragment of (`Evidence.surface_*`: coplanar regions
cut apart by an object lying across them share one extent, thinnest step and lowest point). Each threshold
is a `LookParams` field, whose docstring says what it is; `TUNING.md` beside this module tells how they
were measured.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray

from heapseg.perception.params import LookParams
from heapseg.vocabulary import Shape


class Evidence(NamedTuple):
    """What the shape rules read of one region."""

    curvature: float
    """C of the region's own quadric fit, 1/m."""
    width: float
    """W of the region itself, m."""
    surface_length: float = 0.0
    """L of the surface it is a fragment of, m."""
    surface_width: float = 0.0
    """W of that surface, m."""
    surface_height: float = np.inf
    """H of that surface: the thinnest step down of its fragments (`support.support_heights`), m."""
    surface_low: float = np.inf
    """Height above the tray of that surface's lowest part (5th percentile), m."""
    in_heap: bool = False
    """Some fragment is on top of, or under, another visible region."""
    cos_tilt: float = 1.0
    """The z component of the region's normal."""
    end_cap: bool = False
    """It meets a tube's barrel flush and is no longer than its diameter (`end_caps`)."""


def is_barrel(curvature: float, width: float, params: LookParams) -> bool:
    """Rule 1: strongly curved for its width (the fit's noise grows as 1 / W^2, see `tube_min_width_m`),
    no wider than the barrel it would be (`tube_max_width_diameters`), and wide enough to fit at all."""
    if width >= params.tube_min_fit_width_m:
        needed = max(
            params.tube_min_curvature, params.tube_noise_curvature * (params.tube_min_width_m / width) ** 2
        )
        return curvature >= needed and width * curvature <= 2.0 * params.tube_max_width_diameters
    return False


def _thin(e: Evidence, p: LookParams) -> bool:
    return e.surface_height < p.flat_max_height_m


def _larger_than_a_parcel(e: Evidence, p: LookParams) -> bool:
    return e.in_heap and (e.surface_length > p.box_max_length_m or e.surface_width > p.box_max_width_m)


def _lower_than_a_box_face(e: Evidence, p: LookParams) -> bool:
    return e.in_heap and e.surface_low < p.parcel_min_size_m * e.cos_tilt - p.box_low_margin_m


@dataclass(frozen=True)
class ShapeRule:
    """One numbered rule: the shape it gives, why, and when it holds."""

    number: int
    shape: Shape
    why: str
    holds: Callable[[Evidence, LookParams], bool]


SHAPE_RULES: tuple[ShapeRule, ...] = (
    ShapeRule(
        1,
        Shape.TUBE,
        "a barrel: its fit reads C about 1/r, and seen from above it is never wider than it is thick",
        lambda e, p: is_barrel(e.curvature, e.width, p),
    ),
    ShapeRule(
        2,
        Shape.TUBE,
        "a tilted tube's end disc: planar, flush with its barrel at a crease, no longer than its diameter",
        lambda e, p: e.end_cap,
    ),
    ShapeRule(
        3,
        Shape.FLAT,
        "it stands less than a plate's thickness above its support: a plate lying on something",
        _thin,
    ),
    ShapeRule(
        4,
        Shape.FLAT,
        "in a heap and larger than any parcel face: a plate lying high on the heap (H is the step beside it)",
        _larger_than_a_parcel,
    ),
    ShapeRule(
        5,
        Shape.FLAT,
        "in a heap and lower than any box face of its tilt: a plate deep in the heap (H is its edge's drop)",
        _lower_than_a_box_face,
    ),
    ShapeRule(
        6,
        Shape.BOX,
        "anything else is the top of an object as tall as it stands (so a plate hiding a box reads as a box)",
        lambda e, p: True,
    ),
)


def shape_rule(evidence: Evidence, params: LookParams) -> ShapeRule:
    """The first rule that holds for `evidence` (the last always does)."""
    return next(rule for rule in SHAPE_RULES if rule.holds(evidence, params))


def classify(evidence: Evidence, params: LookParams) -> Shape:
    """The paper's generic shape of a region, by `SHAPE_RULES`."""
    return shape_rule(evidence, params).shape


def end_caps(
    ids: list[int],
    barrels: list[bool],
    length: list[float],
    width: list[float],
    curvature: NDArray[np.float64],
    flush: tuple[NDArray[np.int64], NDArray[np.int64]],
    params: LookParams,
) -> set[int]:
    """Regions (indices into `ids`) that are the end face of a barrel they meet flush (rule 2's evidence).

    `flush` are the pairs of regions meeting at a crease, over `end_cap_min_px` border points. The barrel
    must look like one: curved enough (`barrels`) and longer than wide by `end_cap_barrel_elongation` (the
    mail stream's tubes are several diameters long), so a box face that only fits as curved does not turn
    its neighbouring faces into tubes. The face is no longer than `end_cap_max_ratio` diameters (2 / C).
    """
    index = {rid: k for k, rid in enumerate(ids)}
    out: set[int] = set()
    for a, b in zip(flush[0].tolist(), flush[1].tolist(), strict=True):
        if a not in index or b not in index:
            continue
        for cap, tube in ((index[a], index[b]), (index[b], index[a])):
            if barrels[cap] or not barrels[tube]:
                continue
            if length[tube] < params.end_cap_barrel_elongation * width[tube]:
                continue
            if length[cap] <= params.end_cap_max_ratio * 2.0 / max(float(curvature[tube]), 1e-9):
                out.add(cap)
    return out
