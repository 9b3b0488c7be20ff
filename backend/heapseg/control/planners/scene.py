"""What the planners plan in: one Look's height map and regions, built once, and the target of one plan.

Wiring: after each Look, `PlanningScene.from_look(image, look)`; then `plan_grasp(scene, region_id)`,
`plan_suction(...)`, `plan_push(...)` as often as the request builder needs (each a few milliseconds).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType

import cv2
import numpy as np
from numpy.typing import NDArray

from heapseg.control.planners.hand import DEFAULT_HAND, HandGeometry
from heapseg.control.planners.heightmap import (
    F32,
    F64,
    NO_PIXEL,
    HeightMap,
    Mask,
    build_height_map,
    tray_points,
)
from heapseg.control.planners.params import DEFAULT_PARAMS, PlannerParams
from heapseg.control.planners.plans import PlanningError
from heapseg.perception.features import Region
from heapseg.perception.image import RangeImage
from heapseg.perception.look import LookResult
from heapseg.perception.regions import Labels
from heapseg.vocabulary import Shape

MAX_EDGE_POINTS = 500
"""An object's border cells are thinned to about this many for the planners' per-candidate projections."""
BODY_GROWTH = 0.008
"""How far beyond its region an object's body may reach through unlabelled occupied cells: the band the
Look leaves unlabelled along an object's edge (1-2 pixels, a few millimetres) and its steep sides."""
SHADOW_REACH = 0.05
"""How far an object's shadow may reach from its body (a 0.15 m parcel at the tray's corner casts 5 cm)."""
SUPPORT_GROWTH = 0.006
"""How far what an object lies on is taken to reach beyond its seen cells."""
_RING = np.ones((3, 3), np.uint8)
_CROSS = cv2.getStructuringElement(cv2.MORPH_CROSS, (3, 3))


@dataclass(frozen=True, eq=False)
class Target:
    """The region a plan is for, as points and as height-map cells."""

    region: Region
    window: HeightMap
    """The part of the height map around the region the plan may reach into."""
    cells: Mask
    """Cells of `window` that are the region's surface: those its pixels top, and pixel-less cells beside."""
    body: Mask
    """Cells of `window` the sensor saw the object occupy: the region's cells and, up to `BODY_GROWTH` from
    them, the seen occupied cells no region claims that lie nearer this region than any other (the Look
    leaves the pixels along depth edges and steep sides unlabelled)."""
    shadow: Mask
    """Hidden cells of `window` (`HeightMap.hidden`) no region claims, nearer this region than any other and
    within `SHADOW_REACH` of it: where the object hides the floor behind it (or more of itself)."""
    edge: F64
    """(N, 2) plan positions of the body's border cells (thinned): every extreme of the object along a line
    or within a band lies on its border."""
    bottom_z: float
    """Height of what the object stands on: its top less its height, no lower than the tray. A tube's height
    is its diameter, which its width shows better than the Look's H (the H of a barrel seen from above falls
    short of it by a third and more; the grasp planner's depth reads a tube's width too)."""
    support: Mask
    """Cells of `window` of what the object lies on: each region it lies on (the Look's On-Top-Of edges from
    it) as the convex hull of its seen cells, grown by `SUPPORT_GROWTH` (their edges the Look leaves
    unlabelled), and the object's own cells in line with that region's outline: what lies under the object
    is hidden, and the seen part alone made the least push the one that looked most "off" (it only slid
    the object onto more of what it lay on; a tube under a flat goes on under it). Empty when it lies on
    the tray: a push that moves every part of it off these has undone the edges."""
    riders: tuple[int, ...] = ()
    """Regions lying on the object (the Look's On-Top-Of edges into it). A push carries them along: they
    rest on it by friction, and pinned by them it may not move at all."""

    @property
    def centroid_xy(self) -> F64:
        return np.array(self.region.centroid[:2], np.float64)


@dataclass(frozen=True, eq=False)
class PlanningScene:
    """One Look, ready for planning."""

    heightmap: HeightMap
    labels: Labels
    x: F32
    y: F32
    z: F32
    valid: Mask
    """Per-pixel tray-frame points and the pixels with a return (the range image's)."""
    regions: Mapping[int, Region]
    hand: HandGeometry
    params: PlannerParams
    supports: Mapping[int, frozenset[int]] = field(default_factory=lambda: MappingProxyType({}))
    """Region id -> the regions it lies on (the Look's On-Top-Of edges from it)."""
    memo: dict[tuple[object, ...], object] = field(default_factory=dict, compare=False, repr=False)
    """What the planners work out once per Look and share (targets, push paths), by what it depends on;
    its arrays are read-only."""

    @staticmethod
    def from_look(
        image: RangeImage,
        look: LookResult,
        hand: HandGeometry = DEFAULT_HAND,
        params: PlannerParams = DEFAULT_PARAMS,
    ) -> PlanningScene:
        """The planning scene of `look`, which perceived `image`."""
        supports: dict[int, set[int]] = {}
        for u, v in look.graph.edges:
            supports.setdefault(int(u), set()).add(int(v))
        return PlanningScene.from_labels(
            image, look.labels, look.regions, hand, params, {k: frozenset(v) for k, v in supports.items()}
        )

    @staticmethod
    def from_labels(
        image: RangeImage,
        labels: Labels,
        regions: tuple[Region, ...],
        hand: HandGeometry = DEFAULT_HAND,
        params: PlannerParams = DEFAULT_PARAMS,
        supports: Mapping[int, frozenset[int]] | None = None,
    ) -> PlanningScene:
        if labels.shape != image.depth.shape:
            raise PlanningError(
                f"labels are {labels.shape[1]}x{labels.shape[0]} but the range image is "
                f"{image.depth.shape[1]}x{image.depth.shape[0]}: not the Look of this image"
            )
        x, y, z, valid = points = tray_points(image)
        hm = build_height_map(image, labels, points=points)
        by_id = MappingProxyType({r.id: r for r in regions})
        below = MappingProxyType(dict(supports or {}))
        return PlanningScene(hm, labels, x, y, z, valid, by_id, hand, params, below)

    def region(self, region_id: int) -> Region:
        try:
            return self.regions[region_id]
        except KeyError:
            known = ", ".join(str(k) for k in sorted(self.regions)) or "none"
            raise PlanningError(f"region {region_id} is not in this Look (its regions: {known})") from None

    def target(self, region_id: int, reach: float) -> Target:
        """Region `region_id` as a plan's target, with the height map `reach` metres around it (made once
        per region and reach: the planners of the tools that reach as far share it)."""
        key = ("target", region_id, reach)
        if (known := self.memo.get(key)) is None:
            known = self.memo[key] = self._target(region_id, reach)
        assert isinstance(known, Target)
        return known

    def _target(self, region_id: int, reach: float) -> Target:
        region = self.region(region_id)
        c, r, w, h = region.bbox
        crop = (slice(r, r + h), slice(c, c + w))
        mask = (self.labels[crop] == region_id) & self.valid[crop]
        if not mask.any():
            raise PlanningError(f"region {region_id} has no pixels with a return in this Look's labels")
        xs, ys = self.x[crop][mask], self.y[crop][mask]
        lo = np.array([xs.min(), ys.min()], np.float64)
        hi = np.array([xs.max(), ys.max()], np.float64)
        window = self.heightmap.window(lo, hi, reach + BODY_GROWTH)
        # Everything of the object lies within SHADOW_REACH of its pixels: work on that part of the window.
        r0, c0 = window.cell_of(float(lo[0]) - SHADOW_REACH, float(lo[1]) - SHADOW_REACH)
        r1, c1 = window.cell_of(float(hi[0]) + SHADOW_REACH, float(hi[1]) + SHADOW_REACH)
        near = (slice(r0, r1 + 1), slice(c0, c1 + 1))
        labels = window.labels[near]
        own = labels == region_id
        if not own.any():  # a sliver whose every cell something else tops: the cells its pixels fall in
            pts = np.stack([xs, ys], axis=-1).astype(np.float64)
            pr, pc = window.index(pts)
            own[pr - near[0].start, pc - near[1].start] = True
        cells = own | (cv2.dilate(own.view(np.uint8), _RING).view(bool) & (labels == NO_PIXEL))
        # Unclaimed occupied cells nearer this region than any other are its object's (edges, sides, shadow).
        surface = window.workspace.surface_z + self.params.height_tolerance
        occupied = (labels <= 0) & (window.top[near] > surface)
        mine = _distance_cells(own) * window.cell
        nearer = occupied & (mine <= _distance_cells((labels > 0) & ~own) * window.cell)
        hidden = window.hidden[near]
        body = cells | (nearer & ~hidden & (mine <= BODY_GROWTH))
        shadow = nearer & hidden & (mine <= SHADOW_REACH) & ~cells
        inner = cv2.erode(body.view(np.uint8), _CROSS, borderType=cv2.BORDER_CONSTANT, borderValue=0)
        br, bc = np.nonzero(body & ~inner.view(bool))
        step = max(1, len(br) // MAX_EDGE_POINTS)
        edge = window.centres(br[::step] + near[0].start, bc[::step] + near[1].start)
        surface_z = self.heightmap.workspace.surface_z
        height = max(region.size[2], region.size[1]) if region.shape == Shape.TUBE else region.size[2]
        bottom = max(surface_z, region.top_z - height)
        full = [np.zeros(window.shape, bool) for _ in range(3)]
        for out, part in zip(full, (cells, body, shadow), strict=True):
            out[near] = part
        under = sorted(self.supports.get(region_id, ()))
        support = np.zeros(window.shape, bool)
        if under:
            grow = max(1, round(SUPPORT_GROWTH / window.cell))
            hulls = np.zeros(window.shape, np.uint8)
            hidden_support = np.zeros(window.shape, bool)
            for u in under:
                rc = np.argwhere(window.labels == u)
                if len(rc):
                    hull = cv2.convexHull(np.ascontiguousarray(rc[:, ::-1], np.int32))
                    cv2.fillConvexPoly(hulls, hull, 1)
                    tube = self.regions[u].shape == Shape.TUBE if u in self.regions else False
                    hidden_support |= _continued(rc, full[1], grow, along_only=tube)
            support = cv2.dilate(hulls, np.ones((2 * grow + 1, 2 * grow + 1), np.uint8)).view(bool)
            support = support | hidden_support
        for a in (*full, edge, support):
            a.setflags(write=False)
        riders = tuple(sorted(u for u, below in self.supports.items() if region_id in below))
        return Target(region, window, full[0], full[1], full[2], edge, float(bottom), support, riders)


def _continued(seen: NDArray[np.intp], body: Mask, grow: int, along_only: bool) -> Mask:
    """The cells of `body` a support seen at cells `seen` (K, 2: rows, cols) may reach under it: those in
    line with the support's seen outline (its least-area rectangle, grown by `grow` cells) along either of
    its axes, or only along its length for a tube (a box or flat hidden at one end goes on either way; a
    tube only along its axis)."""
    (cx, cy), (w, h), angle = cv2.minAreaRect(np.ascontiguousarray(seen[:, ::-1], np.float32))
    a = np.radians(angle)
    e1, e2 = np.array([np.cos(a), np.sin(a)]), np.array([-np.sin(a), np.cos(a)])  # along w, along h
    rows, cols = np.nonzero(body)
    rel = np.stack([cols - cx, rows - cy], axis=-1)
    in_w = np.abs(rel @ e1) <= w / 2 + grow  # within the outline's extent along e1: in line along e2
    in_h = np.abs(rel @ e2) <= h / 2 + grow  # in line along e1
    lengthwise = in_h if w >= h else in_w
    keep = lengthwise if along_only else in_w | in_h
    out = np.zeros(body.shape, bool)
    out[rows[keep], cols[keep]] = True
    return out


def _distance_cells(mask: Mask) -> F32:
    """Cells from each cell to the nearest cell of `mask` (large where `mask` is empty)."""
    if not mask.any():
        return np.full(mask.shape, np.float32(1e6))
    return np.asarray(cv2.distanceTransform((~mask).view(np.uint8), cv2.DIST_L2, cv2.DIST_MASK_5), np.float32)
