"""Reading users' mesh files (OBJ, STL) for `kind: mesh` objects: vertices and faces, scaled and centred.

A mesh file is a user's file like the scene that names it: read once within `MAX_MESH_BYTES` (a regular
file only, whatever a symlink points to), and checked before anything builds on it: at most
`MAX_MESH_FACES` triangles, finite coordinates (NaN or infinity crash the convex decomposition, which
aborts the process), and faces that refer to vertices that exist.
"""

from __future__ import annotations

import io
from functools import lru_cache
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from heapseg.scene.spec import MAX_MESH_BYTES, MAX_MESH_FACES
from heapseg.userfiles import UnreadableFileError, read_limited

SUFFIXES = (".obj", ".stl")


class MeshFileError(ValueError):
    """A mesh file is missing, of an unknown format, too large, or holds no solid."""


def _load(p: Path) -> tuple[NDArray[np.float64], NDArray[np.int64]]:
    try:
        raw = read_limited(p, MAX_MESH_BYTES)
    except UnreadableFileError as exc:
        raise MeshFileError(f"{p.name}: {exc.reason}") from None
    return _parse(raw, p.name, p.suffix.lower().lstrip("."))


@lru_cache(maxsize=4)
def _parse(raw: bytes, name: str, file_type: str) -> tuple[NDArray[np.float64], NDArray[np.int64]]:
    """The mesh in `raw`, parsed once: the loader reads it for its extents, the cell for its parts."""
    import trimesh

    try:
        loaded = trimesh.load(io.BytesIO(raw), file_type=file_type, force="mesh", process=False)
    except IndexError:  # what trimesh raises on a face beyond the vertices
        raise MeshFileError(f"{name}: a face refers to a vertex the file does not have") from None
    except Exception as exc:  # trimesh raises many kinds on a bad file
        raise MeshFileError(f"{name}: cannot read the mesh ({type(exc).__name__})") from None
    try:
        vertices = np.asarray(getattr(loaded, "vertices", ()), dtype=np.float64)
        faces = np.asarray(getattr(loaded, "faces", ()), dtype=np.int64)
    except (TypeError, ValueError, OverflowError):
        raise MeshFileError(f"{name}: cannot read the mesh (its vertices or faces are not numbers)") from None
    vertices.flags.writeable = False  # shared by every caller of the cache
    faces.flags.writeable = False
    return vertices, faces


def read_mesh(
    path: str | Path,
    scale: tuple[float, float, float] = (1.0, 1.0, 1.0),
) -> tuple[NDArray[np.float64], NDArray[np.int32]]:
    """Vertices (n, 3), scaled and centred on their bounding box, and triangles (m, 3)."""
    p = Path(path)
    if p.suffix.lower() not in SUFFIXES:
        raise MeshFileError(f"{p.name}: not an OBJ or STL file")
    vertices, faces = _load(p)
    if vertices.ndim != 2 or vertices.shape[1:] != (3,) or faces.ndim != 2 or faces.shape[1:] != (3,):
        raise MeshFileError(f"{p.name}: holds no triangle mesh")
    if len(vertices) < 4 or len(faces) < 4:
        raise MeshFileError(f"{p.name}: holds no solid (fewer than 4 vertices or triangles)")
    if len(faces) > MAX_MESH_FACES:
        raise MeshFileError(f"{p.name}: too many triangles, {len(faces)}; at most {MAX_MESH_FACES}")
    if faces.min() < 0 or faces.max() >= len(vertices):
        raise MeshFileError(f"{p.name}: a face refers to a vertex the file does not have")
    if not np.isfinite(vertices).all():
        raise MeshFileError(f"{p.name}: a vertex is not finite (NaN or infinity)")
    with np.errstate(over="ignore", invalid="ignore"):
        vertices = vertices * np.asarray(scale)
        lo, hi = vertices.min(axis=0), vertices.max(axis=0)
        centred = vertices - (lo + hi) / 2
    if not np.isfinite(centred).all():
        raise MeshFileError(f"{p.name}: the scaled mesh is too large to compute with")
    return centred, faces.astype(np.int32)


def mesh_extents(path: str | Path, scale: tuple[float, float, float]) -> tuple[float, float, float]:
    """The scaled mesh's bounding box size (x, y, z), metres."""
    vertices, _ = read_mesh(path, scale)
    size = vertices.max(axis=0) - vertices.min(axis=0)
    if np.any(size <= 0):
        raise MeshFileError(f"{Path(path).name}: the mesh is flat (zero size along an axis)")
    return (float(size[0]), float(size[1]), float(size[2]))
