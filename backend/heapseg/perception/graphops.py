"""Operations on On-Top-Of digraphs that segmentation strategies need.

The scene is decomposed by two actions: a pick removes one vertex (sensibly only a top-most one, with nothing
on top of it), a push breaks edges incident to the one vertex it displaces. Hence the bounds of
`action_bounds`:

* Lower bound: |V| + c, with c the number of non-trivial strongly connected components (those with a cycle).
  Every vertex leaves by exactly one pick. Picking in topological order of the condensation never needs a
  push on a DAG, but inside a non-trivial SCC no vertex ever becomes a source by picks alone (picks elsewhere
  remove no edge inside it), and one push touches edges of one vertex, so of one SCC: at least one push each.
* Upper bound: |V| + |F|, with F a feedback arc set found greedily (Eades, Lin and Smyth) inside each
  non-trivial SCC: push away one edge of F per push, then the rest is a DAG and picks in topological order
  finish it. F holds only edges inside non-trivial SCCs, so the bound never exceeds |V| + (their edge count).

Both bounds assume a push removes at least the one edge it is aimed at, and that no action adds edges; a real
push or shake can add edges, which is why strategies look again after every action.
"""

from __future__ import annotations

from collections.abc import Hashable
from itertools import islice
from typing import NamedTuple

import networkx as nx

Node = Hashable


class ActionBounds(NamedTuple):
    """Bounds on the number of pick and push actions that decompose a digraph (see the module docstring)."""

    lower: int
    """|V| picks + one push per non-trivial strongly connected component."""
    upper: int
    """|V| picks + one push per edge of the greedy feedback arc set."""
    picks: int
    """|V|: every vertex is picked exactly once."""
    min_pushes: int
    max_pushes: int
    feedback_arcs: tuple[tuple[Node, Node], ...]
    """The feedback arc set behind `upper`: pushing these leaves a DAG."""


def strong_components(graph: nx.DiGraph) -> list[frozenset[Node]]:
    """Strongly connected components in a topological order of the condensation (top-most first)."""
    cond = nx.condensation(graph)
    members = cond.graph["mapping"]
    groups: dict[int, set[Node]] = {}
    for node, comp in members.items():
        groups.setdefault(comp, set()).add(node)
    return [frozenset(groups[c]) for c in nx.lexicographical_topological_sort(cond)]


def nontrivial_components(graph: nx.DiGraph) -> list[frozenset[Node]]:
    """Strongly connected components that contain a directed cycle (more than one vertex, or a self-loop)."""
    return [c for c in strong_components(graph) if len(c) > 1 or any(graph.has_edge(v, v) for v in c)]


def top_most(graph: nx.DiGraph) -> list[Node]:
    """Vertices with nothing on top: sources, or with cycles the vertices of the source components."""
    cond = nx.condensation(graph)
    members = cond.graph["mapping"]
    sources = {c for c in cond.nodes if cond.in_degree(c) == 0}
    return sorted((v for v in graph.nodes if members[v] in sources), key=str)


def pick_order(graph: nx.DiGraph) -> list[frozenset[Node]]:
    """Groups of vertices in the order they can be picked: the topological order of the condensation."""
    return strong_components(graph)


def parts(graph: nx.DiGraph) -> list[frozenset[Node]]:
    """The disconnected parts of a partially dispersed scene (weakly connected components), largest first."""
    comps = [frozenset(c) for c in nx.weakly_connected_components(graph)]
    return sorted(comps, key=lambda c: (-len(c), sorted(map(str, c))))


def is_singulated(graph: nx.DiGraph) -> bool:
    """A null graph: vertices and no edges (totally dispersed, or singulated)."""
    return graph.number_of_nodes() > 0 and graph.number_of_edges() == 0


def cycles(graph: nx.DiGraph, limit: int = 100) -> list[list[Node]]:
    """Up to `limit` elementary directed cycles, each as its list of vertices."""
    return [list(c) for c in islice(nx.simple_cycles(graph), limit)]


def feedback_arc_set(graph: nx.DiGraph) -> list[tuple[Node, Node]]:
    """A feedback arc set by the greedy heuristic of Eades, Lin and Smyth (1993), within each non-trivial SCC.

    Vertices are ordered by repeatedly taking sinks to the back, sources to the front, and otherwise the
    vertex with the largest out-degree minus in-degree to the front; the edges pointing backwards are the
    set.
    """
    arcs: list[tuple[Node, Node]] = []
    for comp in nontrivial_components(graph):
        sub = nx.DiGraph(graph.subgraph(comp))
        arcs.extend((u, v) for u, v in sub.edges if u == v)
        sub.remove_edges_from(list(nx.selfloop_edges(sub)))
        front: list[Node] = []
        back: list[Node] = []
        while sub.number_of_nodes():
            changed = True
            while changed:
                changed = False
                for v in [v for v in sub.nodes if sub.out_degree(v) == 0]:
                    back.append(v)
                    sub.remove_node(v)
                    changed = True
                for v in [v for v in sub.nodes if sub.in_degree(v) == 0]:
                    front.append(v)
                    sub.remove_node(v)
                    changed = True
            if sub.number_of_nodes():
                v = max(sub.nodes, key=lambda n: (sub.out_degree(n) - sub.in_degree(n), str(n)))
                front.append(v)
                sub.remove_node(v)
        rank = {v: i for i, v in enumerate(front + back[::-1])}
        arcs.extend((u, v) for u, v in graph.subgraph(comp).edges if u != v and rank[u] > rank[v])
    return arcs


def action_bounds(graph: nx.DiGraph) -> ActionBounds:
    """Bounds on the picks and pushes that decompose `graph` (derived in the module docstring)."""
    n = graph.number_of_nodes()
    c = len(nontrivial_components(graph))
    fas = feedback_arc_set(graph)
    return ActionBounds(n + c, n + len(fas), n, c, len(fas), tuple(fas))
