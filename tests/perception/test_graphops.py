"""Graph operations for strategies on hand-built digraphs: tops, parts, cycles, bounds."""

from __future__ import annotations

import networkx as nx
from hypothesis import given, settings
from hypothesis import strategies as st

from heapseg.perception.graphops import (
    action_bounds,
    cycles,
    feedback_arc_set,
    is_singulated,
    nontrivial_components,
    parts,
    pick_order,
    top_most,
)


def test_top_most_of_a_dag_are_its_sources() -> None:
    g = nx.DiGraph([(1, 2), (2, 3), (4, 3)])
    assert top_most(g) == [1, 4]
    order = [next(iter(c)) for c in pick_order(g)]
    assert order.index(1) < order.index(2) < order.index(3) and order.index(4) < order.index(3)


def test_top_most_with_a_cycle_is_the_source_component() -> None:
    g = nx.DiGraph([(1, 2), (2, 3), (3, 1), (3, 4), (5, 4)])
    assert top_most(g) == [1, 2, 3, 5]
    groups = pick_order(g)
    assert frozenset({1, 2, 3}) in groups and groups.index(frozenset({4})) == len(groups) - 1


def test_parts_and_singulation() -> None:
    g = nx.DiGraph([(1, 2), (3, 4), (4, 5)])
    g.add_node(6)
    assert parts(g) == [frozenset({3, 4, 5}), frozenset({1, 2}), frozenset({6})]
    assert not is_singulated(g)
    assert is_singulated(nx.empty_graph(3, create_using=nx.DiGraph))
    assert not is_singulated(nx.DiGraph())


def test_cycles_are_found() -> None:
    g = nx.DiGraph([(1, 2), (2, 3), (3, 1), (3, 4)])
    found = cycles(g)
    assert len(found) == 1 and set(found[0]) == {1, 2, 3}
    assert cycles(nx.DiGraph([(1, 2)])) == []


def test_bounds_of_a_dag_are_one_pick_per_vertex() -> None:
    g = nx.DiGraph([(1, 2), (2, 3), (1, 3)])
    b = action_bounds(g)
    assert (b.lower, b.upper, b.picks, b.min_pushes, b.max_pushes) == (3, 3, 3, 0, 0)


def test_bounds_of_two_cycles() -> None:
    # A 3-cycle and a 2-cycle joined by an edge, plus a free vertex.
    g = nx.DiGraph([(1, 2), (2, 3), (3, 1), (3, 4), (4, 5), (5, 4)])
    g.add_node(6)
    b = action_bounds(g)
    assert b.lower == 6 + 2
    assert b.upper == 6 + 2  # one back edge in each cycle
    assert len(nontrivial_components(g)) == 2


def test_bounds_of_a_complete_digraph() -> None:
    g = nx.complete_graph(4, create_using=nx.DiGraph)  # every pair both ways: 12 edges
    b = action_bounds(g)
    assert b.lower == 5
    assert b.upper == 4 + 6  # any linear order leaves exactly one edge of each pair pointing back


@settings(max_examples=25, deadline=None)
@given(st.lists(st.tuples(st.integers(0, 7), st.integers(0, 7)), max_size=25))
def test_the_feedback_arc_set_breaks_every_cycle_within_the_bounds(edges: list[tuple[int, int]]) -> None:
    g = nx.DiGraph(edges)
    fas = feedback_arc_set(g)
    rest = g.copy()
    rest.remove_edges_from(fas)
    assert nx.is_directed_acyclic_graph(rest)
    inside = sum(1 for c in nontrivial_components(g) for _ in g.subgraph(c).edges)
    b = action_bounds(g)
    assert b.picks == g.number_of_nodes()
    assert b.lower <= b.upper <= g.number_of_nodes() + inside
