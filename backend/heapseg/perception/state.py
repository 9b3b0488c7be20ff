"""The environment states of the paper, computed from any On-Top-Of digraph.

EMPTY: no vertices. DISPERSED: vertices and no edges (a null graph). OVERLAPPED: edges and no directed cycle.
AMBIGUOUS: a directed cycle. UNSTABLE: overlapped or ambiguous, and a vertex labelled tube (a roll may move).
Works on region graphs from the Look and on object graphs from ground truth alike: it reads only the vertex
attribute `shape`.
"""

from __future__ import annotations

import networkx as nx

from heapseg.vocabulary import SceneState, Shape

__all__ = ["SceneState", "has_tube", "scene_state"]


def has_tube(graph: nx.DiGraph) -> bool:
    """Whether some vertex has `shape` tube (a `Shape`, or the string "tube")."""
    return any(shape == Shape.TUBE for _, shape in graph.nodes(data="shape"))


def scene_state(graph: nx.DiGraph) -> SceneState:
    """The state of the scene whose On-Top-Of digraph is `graph`."""
    if graph.number_of_nodes() == 0:
        return SceneState.EMPTY
    if graph.number_of_edges() == 0:
        return SceneState.DISPERSED
    if has_tube(graph):
        return SceneState.UNSTABLE
    return SceneState.OVERLAPPED if nx.is_directed_acyclic_graph(graph) else SceneState.AMBIGUOUS
