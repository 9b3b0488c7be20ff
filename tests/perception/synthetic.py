"""Synthetic range images for the perception tests: an exact numpy ray caster.

Primitives are boxes of any pose (slab test in the box frame) and cylinders of any axis (quadric plus end
caps), on the tray plane z = 0. The camera is the simulated sensor's: overhead at 1.2 m, fov_y 22.6 deg.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from heapseg.perception.image import CameraModel, RangeImage, Workspace

F64 = NDArray[np.float64]


def rotation(yaw_deg: float = 0.0, pitch_deg: float = 0.0, roll_deg: float = 0.0) -> F64:
    """R = Rz(yaw) Ry(pitch) Rx(roll): columns are the body axes in the tray frame."""
    y, p, r = np.radians([yaw_deg, pitch_deg, roll_deg])
    rz = np.array([[np.cos(y), -np.sin(y), 0], [np.sin(y), np.cos(y), 0], [0, 0, 1]])
    ry = np.array([[np.cos(p), 0, np.sin(p)], [0, 1, 0], [-np.sin(p), 0, np.cos(p)]])
    rx = np.array([[1, 0, 0], [0, np.cos(r), -np.sin(r)], [0, np.sin(r), np.cos(r)]])
    return rz @ ry @ rx


@dataclass(frozen=True)
class Box:
    """A box with half extents along its body axes, centred at `centre`, rotated by `rot` (body -> tray)."""

    centre: tuple[float, float, float]
    half: tuple[float, float, float]
    rot: tuple[tuple[float, float, float], ...] = ((1, 0, 0), (0, 1, 0), (0, 0, 1))

    @staticmethod
    def resting(
        x: float, y: float, size: tuple[float, float, float], yaw_deg: float = 0.0, z0: float = 0.0
    ) -> Box:
        """An axis-aligned-in-plan box of `size` (L, W, H) standing on height z0."""
        r = rotation(yaw_deg)
        return Box((x, y, z0 + size[2] / 2), tuple(s / 2 for s in size), tuple(map(tuple, r)))  # type: ignore[arg-type]

    @staticmethod
    def posed(centre: tuple[float, float, float], size: tuple[float, float, float], r: F64) -> Box:
        return Box(centre, tuple(s / 2 for s in size), tuple(map(tuple, r)))  # type: ignore[arg-type]

    def intersect(self, o: F64, d: F64) -> tuple[F64, F64]:
        """Ray parameter t (inf on a miss) and the unit normal at the hit, for rays o + t d (d: (N, 3))."""
        r = np.asarray(self.rot, dtype=np.float64)
        ol = (o - np.asarray(self.centre)) @ r  # (3,) in body frame
        dl = d @ r  # (N, 3)
        h = np.asarray(self.half)
        with np.errstate(divide="ignore", invalid="ignore"):
            t1 = (-h - ol) / dl
            t2 = (h - ol) / dl
        tn = np.where(np.isnan(t1), -np.inf, np.minimum(t1, t2))
        tf = np.where(np.isnan(t2), np.inf, np.maximum(t1, t2))
        # Rays parallel to a slab and outside it miss.
        outside = (dl == 0) & (np.abs(ol) > h)
        tn[outside], tf[outside] = np.inf, -np.inf
        t_near = tn.max(axis=1)
        t_far = tf.min(axis=1)
        hit = (t_near <= t_far) & (t_near > 0)
        axis = tn.argmax(axis=1)
        nl = np.zeros_like(dl)
        rows = np.arange(len(dl))
        nl[rows, axis] = -np.sign(dl[rows, axis])
        return np.where(hit, t_near, np.inf), nl @ r.T


@dataclass(frozen=True)
class Cylinder:
    """A solid cylinder of `radius` and `length` around `axis` through `centre`."""

    centre: tuple[float, float, float]
    axis: tuple[float, float, float]
    radius: float
    length: float

    @staticmethod
    def lying(
        x: float, y: float, radius: float, length: float, yaw_deg: float = 0.0, z0: float = 0.0
    ) -> Cylinder:
        """A tube lying on its side on height z0, its axis at `yaw_deg` from +x."""
        a = np.radians(yaw_deg)
        return Cylinder((x, y, z0 + radius), (float(np.cos(a)), float(np.sin(a)), 0.0), radius, length)

    def intersect(self, o: F64, d: F64) -> tuple[F64, F64]:
        a = np.asarray(self.axis, dtype=np.float64)
        a = a / np.linalg.norm(a)
        oc = o - np.asarray(self.centre)
        oa = float(oc @ a)
        da = d @ a
        op = oc - oa * a
        dp = d - da[:, None] * a
        qa = np.einsum("ij,ij->i", dp, dp)
        qb = 2 * dp @ op
        qc = float(op @ op) - self.radius**2
        disc = qb * qb - 4 * qa * qc
        with np.errstate(divide="ignore", invalid="ignore"):
            ts = (-qb - np.sqrt(np.maximum(disc, 0))) / (2 * qa)
        ok = (disc >= 0) & (qa > 1e-12) & (ts > 0) & (np.abs(oa + ts * da) <= self.length / 2)
        t_side = np.where(ok, ts, np.inf)
        best = t_side.copy()
        normal = op + ts[:, None] * dp
        normal = normal / np.maximum(np.linalg.norm(normal, axis=1, keepdims=True), 1e-12)
        for sgn in (-1.0, 1.0):
            with np.errstate(divide="ignore", invalid="ignore"):
                tc = (sgn * self.length / 2 - oa) / da
            pc = op + tc[:, None] * dp
            okc = (tc > 0) & (np.einsum("ij,ij->i", pc, pc) <= self.radius**2) & (tc < best)
            best = np.where(okc, tc, best)
            normal = np.where(okc[:, None], sgn * a, normal)
        return best, normal


Primitive = Box | Cylinder

SENSOR_Z = 1.2
SENSOR_FOV_Y = 22.6


def camera(width: int = 320, height: int = 240) -> CameraModel:
    return CameraModel.overhead(width, height, SENSOR_FOV_Y, SENSOR_Z)


def render(
    objects: list[Primitive] | tuple[Primitive, ...],
    width: int = 320,
    height: int = 240,
    noise: float = 0.0,
    seed: int = 0,
    grazing_deg: float = 75.0,
    dropout_rate: float = 0.0,
) -> RangeImage:
    """Ray-cast `objects` on the tray plane z = 0 with the overhead sensor; optional noise and dropouts."""
    cam = camera(width, height)
    d = cam.ray_directions().reshape(-1, 3)
    o = np.asarray(cam.position, dtype=np.float64)
    with np.errstate(divide="ignore"):
        t_tray = np.where(d[:, 2] < 0, -o[2] / d[:, 2], np.inf)
    best = t_tray
    normal = np.tile(np.array([0.0, 0.0, 1.0]), (len(d), 1))
    for obj in objects:
        t, n = obj.intersect(o, d)
        closer = t < best
        best = np.where(closer, t, best)
        normal = np.where(closer[:, None], n, normal)
    depth = best * (d @ cam.optical_axis())
    cos_inc = np.abs(np.einsum("ij,ij->i", normal, d))
    rng = np.random.default_rng(seed)
    if noise > 0:
        depth = depth + rng.normal(0.0, noise, depth.shape)
    drop = ~np.isfinite(depth) | (cos_inc < np.cos(np.radians(grazing_deg)))
    if dropout_rate > 0:
        drop |= rng.random(depth.shape) < dropout_rate
    depth = np.where(drop, 0.0, depth).astype(np.float32).reshape(height, width)
    return RangeImage(depth, cam, Workspace.centred(0.60, 0.45))


def plate(x: float, y: float, size: tuple[float, float, float], yaw_deg: float = 0.0, z0: float = 0.0) -> Box:
    """A thin flat lying level on height z0."""
    return Box.resting(x, y, size, yaw_deg, z0)


def heap(n: int = 30, seed: int = 0) -> list[Primitive]:
    """A random pile of mail: parcels, flats and tubes dropped one after another onto what is below them.

    Each object rests on the highest earlier object whose plan circle holds its centre, tilted a little when
    it is not on the tray (objects may interpenetrate a little: the ray caster only sees the union, which is
    fine for segmentation timing and robustness). About 30 objects give a heap of up to five layers.
    """
    rng = np.random.default_rng(seed)
    placed: list[tuple[float, float, float, float]] = []  # x, y, plan radius, top z
    out: list[Primitive] = []
    for _ in range(n):
        kind = rng.choice(["parcel", "flat", "tube"], p=[0.45, 0.4, 0.15])
        x, y = rng.uniform(-0.22, 0.22), rng.uniform(-0.16, 0.16)
        yaw = rng.uniform(-90, 90)
        if kind == "parcel":
            size = (rng.uniform(0.03, 0.15), rng.uniform(0.02, 0.12), rng.uniform(0.02, 0.12))
        elif kind == "flat":
            size = (rng.uniform(0.08, 0.3), rng.uniform(0.08, 0.2), rng.uniform(0.002, 0.006))
        else:
            r, length = rng.uniform(0.015, 0.04), rng.uniform(0.12, 0.4)
            size = (length, 2 * r, 2 * r)
        rad = 0.5 * float(np.hypot(size[0], size[1]))
        base = max((top for px, py, pr, top in placed if np.hypot(px - x, py - y) < 0.6 * pr), default=0.0)
        if kind == "tube":
            out.append(Cylinder.lying(x, y, size[1] / 2, size[0], yaw, base))
        else:
            tilt = rng.uniform(-8, 8) if base > 0 else 0.0
            r3 = rotation(yaw, tilt, rng.uniform(-5, 5) if base > 0 else 0.0)
            out.append(Box.posed((x, y, base + size[2] / 2), size, r3))
        placed.append((x, y, rad, base + size[2]))
    return out


def tilted_plate(
    start: tuple[float, float],
    end: tuple[float, float],
    z_start: float,
    z_end: float,
    width: float,
    thickness: float,
    overhang: float = 0.0,
) -> Box:
    """A plate whose centreline runs from `start` (underside at z_start) to `end` (underside at z_end),
    extended by `overhang` beyond `end`."""
    p0, p1 = np.asarray(start, float), np.asarray(end, float)
    run = float(np.linalg.norm(p1 - p0))
    u = (p1 - p0) / run
    rise = z_end - z_start
    pitch = -np.degrees(np.arctan2(rise, run))
    length = float(np.hypot(run, rise)) * (1 + overhang / run)
    centre_xy = p0 + u * (run + overhang) / 2
    z_mid = z_start + rise * ((run + overhang) / 2) / run
    r = rotation(float(np.degrees(np.arctan2(u[1], u[0]))), pitch, 0.0)
    centre = (float(centre_xy[0]), float(centre_xy[1]), z_mid + thickness / 2)
    return Box.posed(centre, (length, width, thickness), r)


def pinwheel(
    side: float = 0.2, width: float = 0.06, thickness: float = 0.003, lift: float = 0.004
) -> list[Primitive]:
    """Three plates along the sides of a triangle, each resting on the next: 0 on 1, 1 on 2, 2 on 0.

    Plate i runs from vertex i (its low end, on the tray, under plate i - 1) past vertex i + 1 (its high end,
    lifted over the low end of plate i + 1): a directed cycle of the On-Top-Of relation.
    """
    ang = np.radians([90.0, 210.0, 330.0])
    rad = side / np.sqrt(3.0)
    v = [(float(rad * np.cos(a)), float(rad * np.sin(a))) for a in ang]
    return [
        tilted_plate(v[i], v[(i + 1) % 3], 0.0, thickness + lift, width, thickness, overhang=0.55 * width)
        for i in range(3)
    ]
