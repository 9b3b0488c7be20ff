"""Convex parts of users' meshes. MuJoCo collides every mesh geom as its convex hull, so a concave object
(an arch, a cup, a bracket) is decomposed with CoACD first; the parts are cached on disk by content."""

from __future__ import annotations

import hashlib
import os
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from heapseg.scene.meshes import read_mesh
from heapseg.scene.spec import MeshRef

CONCAVITY = 0.04
"""CoACD's concavity threshold: lower keeps hollows more faithfully, with more parts."""
Part = tuple[NDArray[np.float64], NDArray[np.int32]]


def cache_dir() -> Path:
    root = os.environ.get("HEAPSEG_CACHE") or os.path.join(
        os.environ.get("XDG_CACHE_HOME") or os.path.expanduser("~/.cache"), "heapseg"
    )
    return Path(root) / "convex"


def convex_parts(mesh: MeshRef) -> list[Part]:
    """The mesh split into convex parts (vertices, faces), centred as `read_mesh` centres the whole."""
    vertices, faces = read_mesh(mesh.path, mesh.scale)
    digest = hashlib.sha256()
    digest.update(np.ascontiguousarray(vertices).tobytes())
    digest.update(np.ascontiguousarray(faces).tobytes())
    digest.update(f"{CONCAVITY}".encode())
    path = cache_dir() / f"{digest.hexdigest()[:24]}.npz"
    if path.is_file():
        with np.load(path) as data:
            n = int(data["count"])
            return [(data[f"v{i}"], data[f"f{i}"]) for i in range(n)]
    parts = _decompose(vertices, faces)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_suffix(f".{os.getpid()}.tmp.npz")
    arrays: dict[str, NDArray[np.float64] | NDArray[np.int32] | int] = {"count": len(parts)}
    for i, (v, f) in enumerate(parts):
        arrays[f"v{i}"], arrays[f"f{i}"] = v, f
    np.savez(tmp, **arrays)  # type: ignore[arg-type]
    os.replace(tmp, path)
    return parts


def _decompose(vertices: NDArray[np.float64], faces: NDArray[np.int32]) -> list[Part]:
    import coacd

    coacd.set_log_level("error")
    result = coacd.run_coacd(coacd.Mesh(vertices, faces), threshold=CONCAVITY, seed=0)
    return [(np.asarray(v, dtype=np.float64), np.asarray(f, dtype=np.int32)) for v, f in result]
