"""Graph operations on hand-built digraphs: the top-most vertices and the cycles."""

from __future__ import annotations

import networkx as nx
from hypothesis import given, settings
from hypothesis import strategies as st

from heapseg.perception.graphops import cycles, top_most


def test_top_most_of_a_dag_are_its_sources() -> None:
    g = nx.DiGraph([(1, 2), (2, 3), (4, 3)])
    assert top_most(g) == [1, 4]


def test_top_most_with_a_cycle_is_the_source_component() -> None:
    g = nx.DiGraph([(1, 2), (2, 3), (3, 1), (3, 4), (5, 4)])
    assert top_most(g) == [1, 2, 3, 5]


def test_a_lone_vertex_is_top_most() -> None:
    g = nx.DiGraph([(1, 2)])
    g.add_node(3)
    assert top_most(g) == [1, 3]
    assert top_most(nx.DiGraph()) == []


def test_cycles_are_found() -> None:
    g = nx.DiGraph([(1, 2), (2, 3), (3, 1), (3, 4)])
    found = cycles(g)
    assert len(found) == 1 and set(found[0]) == {1, 2, 3}
    assert cycles(nx.DiGraph([(1, 2)])) == []
    assert len(cycles(nx.complete_graph(5, create_using=nx.DiGraph), limit=7)) == 7


@settings(max_examples=40, deadline=None)
@given(st.lists(st.tuples(st.integers(0, 7), st.integers(0, 7)), max_size=25))
def test_nothing_is_on_top_of_a_top_most_vertex_but_its_own_cycle(edges: list[tuple[int, int]]) -> None:
    g = nx.DiGraph(edges)
    top = set(top_most(g))
    assert top or g.number_of_nodes() == 0
    for v in top:
        assert all(nx.has_path(g, v, u) for u in g.predecessors(v))  # whatever is on it, it is on too
    for v in set(g.nodes) - top:
        assert any(not nx.has_path(g, v, u) for u in nx.ancestors(g, v))
