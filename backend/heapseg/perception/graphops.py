"""Operations on On-Top-Of digraphs that the workbench and the episode need: the tops and the cycles."""

from __future__ import annotations

from collections.abc import Hashable
from itertools import islice

import networkx as nx

Node = Hashable


def top_most(graph: nx.DiGraph) -> list[Node]:
    """Vertices with nothing on top: sources, or with cycles the vertices of the source components."""
    cond = nx.condensation(graph)
    members = cond.graph["mapping"]
    sources = {c for c in cond.nodes if cond.in_degree(c) == 0}
    return sorted((v for v in graph.nodes if members[v] in sources), key=str)


def cycles(graph: nx.DiGraph, limit: int = 100) -> list[list[Node]]:
    """Up to `limit` elementary directed cycles, each as its list of vertices."""
    return [list(c) for c in islice(nx.simple_cycles(graph), limit)]
