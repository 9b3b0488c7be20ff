"""Reading users' mesh files (OBJ, STL) for `kind: mesh` objects: vertices and faces, scaled and centred."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from numpy.typing import NDArray

SUFFIXES = (".obj", ".stl")


class MeshFileError(ValueError):
    """A mesh file is missing, of an unknown format, or holds no triangles."""


def read_mesh(
    path: str | Path,
    scale: tuple[float, float, float] = (1.0, 1.0, 1.0),
) -> tuple[NDArray[np.float64], NDArray[np.int32]]:
    """Vertices (n, 3), scaled and centred on their bounding box, and triangles (m, 3)."""
    import trimesh

    p = Path(path)
    if p.suffix.lower() not in SUFFIXES:
        raise MeshFileError(f"{p.name}: not an OBJ or STL file")
    if not p.is_file():
        raise MeshFileError(f"{p}: no such file")
    try:
        loaded = trimesh.load(str(p), force="mesh", process=False)
    except Exception as exc:  # trimesh raises many kinds on a bad file
        raise MeshFileError(f"{p.name}: cannot read the mesh ({exc})") from None
    vertices = np.asarray(getattr(loaded, "vertices", ()), dtype=np.float64)
    faces = np.asarray(getattr(loaded, "faces", ()), dtype=np.int32)
    if vertices.ndim != 2 or len(vertices) < 4 or faces.ndim != 2 or len(faces) < 4:
        raise MeshFileError(f"{p.name}: holds no solid (fewer than 4 vertices or triangles)")
    vertices = vertices * np.asarray(scale)
    lo, hi = vertices.min(axis=0), vertices.max(axis=0)
    return vertices - (lo + hi) / 2, faces


def mesh_extents(path: str | Path, scale: tuple[float, float, float]) -> tuple[float, float, float]:
    """The scaled mesh's bounding box size (x, y, z), metres."""
    vertices, _ = read_mesh(path, scale)
    size = vertices.max(axis=0) - vertices.min(axis=0)
    if np.any(size <= 0):
        raise MeshFileError(f"{Path(path).name}: the mesh is flat (zero size along an axis)")
    return (float(size[0]), float(size[1]), float(size[2]))
