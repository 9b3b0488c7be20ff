"""The On-Top-Of digraph of the visible regions.

u -> v (u on top of v) when, along the border they share, u's side is higher by more than the On-Top-Of step
over a meaningful share of the border points. Where the evidence points both ways each over such a share (a
plate lying on one edge of another and under its other edge), both edges are kept: that is what makes directed
cycles, and the AMBIGUOUS state.
"""

from __future__ import annotations

import networkx as nx

from heapseg.perception.borders import Steps
from heapseg.perception.region import Region


def on_top_of(regions: tuple[Region, ...], steps: Steps, pixel_m: float = 0.0) -> nx.DiGraph:
    """The digraph over region ids; vertices carry the region's fields, edges the evidence.

    Edge attributes: `border` (shared border points), `border_m` (their length, about `pixel_m` each),
    `fraction` (share of the border where the upper side is higher), `step` (median step, metres) and
    `mean_step`. Relations with the tray (or with dropped regions) are not edges.
    """
    graph = nx.DiGraph()
    # In bulk, and the fields straight from each (frozen, slot-less) dataclass's instance dict.
    graph.add_nodes_from((r.id, {**vars(r), "region": r}) for r in regions)
    graph.add_edges_from(
        (
            u,
            v,
            {
                "border": border,
                "border_m": border * pixel_m,
                "fraction": frac,
                "step": med,
                "mean_step": mean,
            },
        )
        for u, v, border, frac, med, mean in zip(
            steps.upper.tolist(),
            steps.lower.tolist(),
            steps.border.tolist(),
            steps.fraction.tolist(),
            steps.median_step.tolist(),
            steps.mean_step.tolist(),
            strict=True,
        )
        if u in graph and v in graph
    )
    return graph
