"""The On-Top-Of digraph of the visible regions.

u -> v (u on top of v) when, along the border they share, u's side is higher by more than the On-Top-Of step
over a meaningful share of the border points. Where the evidence points both ways each over such a share (a
plate lying on one edge of another and under its other edge), both edges are kept: that is what makes directed
cycles, and the AMBIGUOUS state.
"""

from __future__ import annotations

from dataclasses import fields

import networkx as nx

from heapseg.perception.borders import Steps
from heapseg.perception.features import Region

_FIELDS = fields(Region)


def on_top_of(regions: tuple[Region, ...], steps: Steps, pixel_m: float = 0.0) -> nx.DiGraph:
    """The digraph over region ids; vertices carry the region's fields, edges the evidence.

    Edge attributes: `border` (shared border points), `border_m` (their length, about `pixel_m` each),
    `fraction` (share of the border where the upper side is higher), `step` (median step, metres) and
    `mean_step`. Relations with the tray (or with dropped regions) are not edges.
    """
    graph = nx.DiGraph()
    for r in regions:
        graph.add_node(r.id, **{f.name: getattr(r, f.name) for f in _FIELDS}, region=r)
    for u, v, border, frac, med, mean in zip(
        steps.upper.tolist(),
        steps.lower.tolist(),
        steps.border.tolist(),
        steps.fraction.tolist(),
        steps.median_step.tolist(),
        steps.mean_step.tolist(),
        strict=True,
    ):
        if u in graph and v in graph:
            graph.add_edge(
                u, v, border=border, border_m=border * pixel_m, fraction=frac, step=med, mean_step=mean
            )
    return graph
