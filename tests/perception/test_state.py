"""The five scene states on hand-built digraphs (region or object level: only `shape` is read)."""

from __future__ import annotations

import networkx as nx

from heapseg.perception import SceneState, Shape, scene_state


def _graph(nodes: dict[int, str], edges: list[tuple[int, int]]) -> nx.DiGraph:
    g = nx.DiGraph()
    for n, shape in nodes.items():
        g.add_node(n, shape=shape)
    g.add_edges_from(edges)
    return g


def test_states() -> None:
    assert scene_state(nx.DiGraph()) is SceneState.EMPTY
    assert scene_state(_graph({1: "box", 2: "flat"}, [])) is SceneState.DISPERSED
    assert scene_state(_graph({1: "box", 2: "flat", 3: "box"}, [(2, 1), (1, 3)])) is SceneState.OVERLAPPED
    assert scene_state(_graph({1: "flat", 2: "flat"}, [(1, 2), (2, 1)])) is SceneState.AMBIGUOUS


def test_a_tube_makes_overlapped_or_ambiguous_unstable_but_not_dispersed() -> None:
    assert scene_state(_graph({1: "tube", 2: "box"}, [])) is SceneState.DISPERSED
    assert scene_state(_graph({1: "tube", 2: "box"}, [(1, 2)])) is SceneState.UNSTABLE
    assert scene_state(_graph({1: Shape.TUBE, 2: "flat", 3: "flat"}, [(2, 3), (3, 2)])) is SceneState.UNSTABLE


def test_state_values_are_strings() -> None:
    assert SceneState.AMBIGUOUS == "AMBIGUOUS" and SceneState("EMPTY") is SceneState.EMPTY
