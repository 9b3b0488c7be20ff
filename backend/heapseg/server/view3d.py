"""The 3D view: the cell in viser, one batched mesh per geom shape (cuboid, cylinder, sphere), instances posed
from the simulation each update. Clicking an object instance selects it. Overlays, when switched on: the
contact points (red dots) and the contact forces (orange segments, 2 cm per newton)."""

from __future__ import annotations

import threading
from collections.abc import Callable
from dataclasses import dataclass
from enum import StrEnum
from typing import Any

import mujoco
import numpy as np
import trimesh
from numpy.typing import NDArray

from heapseg.cell.build.groups import CAMERA, GROUP_FIXTURE
from heapseg.server import messages as M
from heapseg.server.intent3d import IntentDrawing
from heapseg.server.overlays import contacts

SELECTED = np.array([255, 214, 0], np.uint8)
CONTACT_COLOUR = np.array([220, 30, 30], np.uint8)
FORCE_COLOUR = np.array([255, 140, 0], np.uint8)


class Mesh(StrEnum):
    """The unit meshes the 3D view draws geoms with (geometry, not the Look's shapes of mail)."""

    CUBOID = "cuboid"
    CYLINDER = "cylinder"
    SPHERE = "sphere"


_MESHES = {
    int(mujoco.mjtGeom.mjGEOM_BOX): Mesh.CUBOID,
    int(mujoco.mjtGeom.mjGEOM_PLANE): Mesh.CUBOID,
    int(mujoco.mjtGeom.mjGEOM_CYLINDER): Mesh.CYLINDER,
    int(mujoco.mjtGeom.mjGEOM_SPHERE): Mesh.SPHERE,
    int(mujoco.mjtGeom.mjGEOM_CAPSULE): Mesh.CYLINDER,
}


def _unit_mesh(shape: Mesh) -> trimesh.Trimesh:
    """Unit meshes, scaled per instance: the cuboid and the cylinder span [-0.5, 0.5] on each axis."""
    if shape == Mesh.CUBOID:
        return trimesh.creation.box(extents=(1.0, 1.0, 1.0))
    if shape == Mesh.CYLINDER:
        return trimesh.creation.cylinder(radius=0.5, height=1.0, sections=24)
    return trimesh.creation.icosphere(subdivisions=2, radius=0.5)


def mat_to_quat(mats: NDArray[np.float64]) -> NDArray[np.float64]:
    """(N, 9) row-major rotation matrices -> (N, 4) quaternions (w, x, y, z)."""
    out = np.empty((len(mats), 4))
    for i, m9 in enumerate(mats):
        mujoco.mju_mat2Quat(out[i], m9)
    return out


@dataclass
class _Batch:
    shape: Mesh
    geoms: NDArray[np.int64]
    colours: NDArray[np.uint8]
    handle: Any


class View3D:
    """Draws the cell of the current episode in a `viser.ViserServer`."""

    def __init__(self, server: Any, on_select: Callable[[int], None]) -> None:
        self.server = server
        self.on_select = on_select
        self.batches: list[_Batch] = []
        self.geom_object: NDArray[np.int32] = np.zeros(0, np.int32)
        self.selected = 0
        self.updates = 0
        self._sent: list[tuple[NDArray[np.float32], NDArray[np.float32]]] = []
        self._lock = threading.Lock()  # the session's worker and its live pump both update
        self.m: mujoco.MjModel | None = None
        self.show_contacts = False
        self.show_forces = False
        self._overlay: dict[str, Any] = {}
        self._frustum: Any = None
        self.intent = IntentDrawing(server)
        server.scene.set_up_direction("+z")

    def build(self, m: mujoco.MjModel, d: mujoco.MjData, geom_object: NDArray[np.int32]) -> None:
        """(Re)create the batched meshes for model `m`."""
        for b in self.batches:
            b.handle.remove()
        for h in self._overlay.values():
            h.remove()
        self._overlay = {}
        self.m = m
        self.batches = []
        self._sent = []
        self.geom_object = geom_object
        keep = (m.geom_group <= GROUP_FIXTURE) & (m.geom_rgba[:, 3] > 0)
        for shape in Mesh:
            types = [t for t, s in _MESHES.items() if s == shape]
            geoms = np.flatnonzero(keep & np.isin(m.geom_type, types))
            if len(geoms) == 0:
                continue
            mesh = _unit_mesh(shape)
            colours = (np.clip(m.geom_rgba[geoms, :3], 0, 1) * 255).astype(np.uint8)
            pos, quat = self._poses(d, geoms)
            handle = self.server.scene.add_batched_meshes_simple(
                f"/cell/{shape}",
                np.asarray(mesh.vertices, np.float32),
                np.asarray(mesh.faces, np.uint32),
                batched_wxyzs=quat,
                batched_positions=pos,
                batched_scales=self._scales(m, geoms),
                batched_colors=colours,
                lod="off",
                cast_shadow=False,
                receive_shadow=False,
            )
            batch = _Batch(shape, geoms, colours, handle)
            handle.on_click(self._clicked(batch))
            self.batches.append(batch)
        self._paint()
        self._add_frustum(m, d)

    def _add_frustum(self, m: mujoco.MjModel, d: mujoco.MjData) -> None:
        """The range sensor's view volume, down to the tray floor (z = 0)."""
        if self._frustum is not None:
            self._frustum.remove()
        cam = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_CAMERA, CAMERA)
        if cam < 0:
            return
        width, height = (int(v) for v in m.cam_resolution[cam])
        # MuJoCo's camera looks along its -z with y up; viser's frustums follow OpenCV (+z ahead, y down).
        rot = d.cam_xmat[cam].reshape(3, 3) @ np.diag([1.0, -1.0, -1.0])
        quat = np.empty(4)
        mujoco.mju_mat2Quat(quat, rot.reshape(-1))
        self._frustum = self.server.scene.add_camera_frustum(
            "/sensor/view",
            fov=float(np.radians(m.cam_fovy[cam])),
            aspect=width / max(height, 1),
            scale=float(d.cam_xpos[cam][2]),
            thickness=0.002,
            color=(40, 90, 200),
            wxyz=quat,
            position=np.asarray(d.cam_xpos[cam], float),
            cast_shadow=False,
            receive_shadow=False,
        )

    @staticmethod
    def _scales(m: mujoco.MjModel, geoms: NDArray[np.int64]) -> NDArray[np.float32]:
        out = np.empty((len(geoms), 3), np.float32)
        for i, g in enumerate(geoms):
            s, t = m.geom_size[g], int(m.geom_type[g])
            if t == mujoco.mjtGeom.mjGEOM_BOX:
                out[i] = 2 * s
            elif t == mujoco.mjtGeom.mjGEOM_PLANE:
                out[i] = (2 * s[0], 2 * s[1], 0.002)
            elif t == mujoco.mjtGeom.mjGEOM_SPHERE:
                out[i] = 2 * s[0]
            elif t == mujoco.mjtGeom.mjGEOM_CAPSULE:
                out[i] = (2 * s[0], 2 * s[0], 2 * s[1] + 2 * s[0])
            else:
                out[i] = (2 * s[0], 2 * s[0], 2 * s[1])
        return out

    @staticmethod
    def _poses(d: mujoco.MjData, geoms: NDArray[np.int64]) -> tuple[NDArray[np.float32], NDArray[np.float32]]:
        pos = np.asarray(d.geom_xpos[geoms], np.float32)
        quat = mat_to_quat(np.asarray(d.geom_xmat[geoms], np.float64)).astype(np.float32)
        return pos, quat

    def _clicked(self, batch: _Batch) -> Callable[[Any], None]:
        def cb(event: Any) -> None:
            idx = getattr(event, "instance_index", None)
            if idx is None:
                return
            obj = int(self.geom_object[batch.geoms[idx]]) if len(self.geom_object) else 0
            self.on_select(obj)

        return cb

    def update(self, d: mujoco.MjData) -> bool:
        """Send every instance's pose, all batches in one atomic viser window; nothing when nothing moved
        (viser then renders nothing new). True when poses were sent."""
        with self._lock:
            return self._update(d)

    def _update(self, d: mujoco.MjData) -> bool:
        poses = [self._poses(d, b.geoms) for b in self.batches]
        if len(poses) == len(self._sent) and all(
            np.array_equal(p, q) and np.array_equal(w, x)
            for (p, w), (q, x) in zip(poses, self._sent, strict=True)
        ):
            return False
        with self.server.atomic():
            for b, (pos, quat) in zip(self.batches, poses, strict=True):
                b.handle.batched_positions = pos
                b.handle.batched_wxyzs = quat
            self._draw_overlays(d)
        self._sent = poses
        self.updates += 1
        return True

    def set_overlays(self, show_contacts: bool, show_forces: bool, d: mujoco.MjData | None = None) -> None:
        """Switch the overlays; drawn now from `d` when given (a state nobody is stepping), else at the
        next update."""
        with self._lock:
            self.show_contacts, self.show_forces = show_contacts, show_forces
            for key in [k for k, on in (("contacts", show_contacts), ("forces", show_forces)) if not on]:
                if key in self._overlay:
                    self._overlay.pop(key).remove()
            if d is not None:
                with self.server.atomic():
                    self._draw_overlays(d)

    def _draw_overlays(self, d: mujoco.MjData) -> None:
        if not (self.show_contacts or self.show_forces) or self.m is None:
            return
        c = contacts(self.m, d)
        if self.show_contacts:
            self._show("contacts", c.points, CONTACT_COLOUR)
        if self.show_forces:
            self._show("forces", c.segments, FORCE_COLOUR)

    def _show(self, key: str, items: NDArray[np.float32], colour: NDArray[np.uint8]) -> None:
        """Points (N, 3) or segments (N, 2, 3); hidden when there are none (viser wants at least one)."""
        handle = self._overlay.get(key)
        if len(items) == 0:
            if handle is not None:
                handle.visible = False
            return
        colours = np.broadcast_to(colour, (*items.shape[:-1], 3)).copy()
        if handle is None:
            if key == "contacts":
                handle = self.server.scene.add_point_cloud(
                    "/overlay/contacts", items, colours, point_size=0.01, point_shape="circle"
                )
            else:
                handle = self.server.scene.add_line_segments(
                    "/overlay/forces", items, colours, thickness=0.003
                )
            self._overlay[key] = handle
        else:
            handle.points = items
            handle.colors = colours
            handle.visible = True

    def overlay_counts(self) -> dict[str, int]:
        """How many contact points and force segments are drawn (for tests)."""
        return {k: len(h.points) if h.visible else 0 for k, h in self._overlay.items()}

    def show_intent(self, intent: M.Intent) -> None:
        """Draw what the robot is doing now (nothing when `intent.action` is "")."""
        self.intent.show(intent)

    def select(self, object_id: int) -> None:
        if object_id == self.selected:
            return
        self.selected = object_id
        self._paint()

    def _paint(self) -> None:
        for b in self.batches:
            colours = b.colours.copy()
            if self.selected:
                colours[self.geom_object[b.geoms] == self.selected] = SELECTED
            b.handle.batched_colors = colours

    def selected_instances(self) -> list[dict[str, Any]]:
        """Which instances are painted as selected (for tests)."""
        out = []
        for b in self.batches:
            for i in np.flatnonzero(self.geom_object[b.geoms] == self.selected) if self.selected else []:
                out.append({"shape": b.shape, "instance": int(i), "geom": int(b.geoms[i])})
        return out
