"""Heaps stacked to a requested number of layers: the layer counting, the pyramid, and whole heaps."""

from __future__ import annotations

import networkx as nx
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from heapseg.cell.cell import Cell
from heapseg.cell.stacking import layer_sizes
from heapseg.cell.support import depth, levels
from heapseg.cell.truth import truth
from heapseg.scene.spec import RandomSpec, SceneSpec
from heapseg.vocabulary import MailClass

MAIL_STREAM = ((MailClass.PARCEL, 0.3), (MailClass.FLAT, 0.6), (MailClass.TUBE, 0.1))


def test_layers_count_a_chain_and_a_cycle_once() -> None:
    g = nx.DiGraph([(4, 3), (3, 2), (2, 1), (5, 1)])  # 4 on 3 on 2 on 1; 5 on 1
    assert levels(g) == {1: 1, 2: 2, 3: 3, 4: 4, 5: 2}
    ring = nx.DiGraph([(1, 2), (2, 3), (3, 1), (4, 1)])  # shingled flats on the tray, a box on one
    assert levels(ring) == {1: 1, 2: 1, 3: 1, 4: 2} and depth(ring) == 2
    assert depth(nx.DiGraph()) == 0


@given(st.integers(1, 40), st.integers(1, 12), st.integers(0, 2**32 - 1))
def test_every_layer_gets_an_object_and_the_counts_add_up(count: int, layers: int, seed: int) -> None:
    sizes = layer_sizes(count, layers, np.random.default_rng(seed))
    assert len(sizes) == min(count, layers) and sum(sizes) == count and min(sizes) >= 1


@settings(deadline=None, max_examples=20)
@given(st.lists(st.tuples(st.integers(0, 7), st.integers(0, 7)), max_size=20))
def test_a_layer_is_one_above_the_highest_below_it(edges: list[tuple[int, int]]) -> None:
    g = nx.DiGraph([(u, v) for u, v in edges if u != v])
    level = levels(g)
    parts = nx.condensation(g).graph["mapping"]
    for u, v in g.edges:
        assert level[u] == level[v] if parts[u] == parts[v] else level[u] > level[v]
    for u in g.nodes:
        together = [w for w in g.nodes if parts[w] == parts[u]]
        below = [level[v] for w in together for v in g.successors(w) if parts[v] != parts[u]]
        assert level[u] == 1 + max(below, default=0)


@pytest.mark.slow
@pytest.mark.parametrize(("count", "layers"), [(12, 3), (15, 5)])
def test_a_stacked_heap_reaches_its_requested_average_depth(count: int, layers: int) -> None:
    """Measured over seeds 0-9 with 15 objects and 5 layers: 5 every time; 12 objects and 3 layers, seeds
    0-5: 3, 4, 3, 4, 3, 3."""
    reached = []
    for seed in range(4):
        spec = RandomSpec(count, MAIL_STREAM, seed=seed, spread=0.85, flexible=True, layers=layers)
        with Cell(SceneSpec("stacked", random=spec), seed=seed) as cell:
            t = truth(cell)
            assert cell.settle_report.at_rest and len(t.graph) == count  # all in the tray, at rest
            reached.append(t.layers)
    assert abs(float(np.mean(reached)) - layers) <= 0.75, reached
    assert min(reached) >= layers - 1, reached
