"""Convex parts of users' meshes. MuJoCo collides every mesh geom as its convex hull, so a concave object
(an arch, a cup, a bracket) is decomposed with CoACD first; the parts are cached on disk by content.

CoACD runs in a child process under a wall-clock budget: on some meshes (a soup of disconnected triangles)
it never returns, and a C loop cannot be interrupted in the process that called it."""

from __future__ import annotations

import hashlib
import multiprocessing
import os
from multiprocessing.connection import Connection
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from heapseg.scene.meshes import MeshFileError, read_mesh
from heapseg.scene.spec import MeshRef

CONCAVITY = 0.04
"""CoACD's concavity threshold: lower keeps hollows more faithfully, with more parts."""
DECOMPOSE_SECONDS = 20.0
"""Wall-clock seconds CoACD may take on one mesh: the shipped trough takes 0.6 s here, the fuzzer's
triangle soup never ends."""
Part = tuple[NDArray[np.float64], NDArray[np.int32]]


class DecompositionError(MeshFileError):
    """CoACD did not split a mesh within `DECOMPOSE_SECONDS`, or died trying."""

    def __init__(self, path: str, reason: str) -> None:
        super().__init__(f"{Path(path).name}: {reason}")
        self.path = path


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
    parts = _decompose(vertices, faces, mesh.path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_suffix(f".{os.getpid()}.tmp.npz")
    arrays: dict[str, NDArray[np.float64] | NDArray[np.int32] | int] = {"count": len(parts)}
    for i, (v, f) in enumerate(parts):
        arrays[f"v{i}"], arrays[f"f{i}"] = v, f
    np.savez(tmp, **arrays)  # type: ignore[arg-type]
    os.replace(tmp, path)
    return parts


def _decompose(vertices: NDArray[np.float64], faces: NDArray[np.int32], source: str) -> list[Part]:
    """CoACD's parts, from a child process that is killed past `DECOMPOSE_SECONDS`."""
    context = multiprocessing.get_context("spawn")  # a fork would copy the server's threads and GL state
    receive, send = context.Pipe(duplex=False)
    child = context.Process(target=_decompose_in_child, args=(vertices, faces, send), name="coacd")
    child.start()
    send.close()
    try:
        if not receive.poll(DECOMPOSE_SECONDS):
            raise DecompositionError(
                source, f"its convex decomposition took longer than {DECOMPOSE_SECONDS:g} s (CoACD)"
            )
        try:
            parts: list[Part] = receive.recv()
        except EOFError:
            raise DecompositionError(source, "its convex decomposition failed (CoACD stopped)") from None
    finally:
        receive.close()
        if child.is_alive():
            child.kill()
        child.join(5)
    return parts


def _decompose_in_child(vertices: NDArray[np.float64], faces: NDArray[np.int32], send: Connection) -> None:
    import coacd

    coacd.set_log_level("error")
    result = coacd.run_coacd(coacd.Mesh(vertices, faces), threshold=CONCAVITY, seed=0)
    send.send([(np.asarray(v, dtype=np.float64), np.asarray(f, dtype=np.int32)) for v, f in result])
    send.close()
