"""The thresholds of the Look, in one frozen value.

Pixel-valued fields are given for the reference 320x240 sensor (about 2 mm per pixel) and scaled with the
image width, so the same `LookParams` works at 640x480. Metric fields (metres, degrees, 1/m) are
resolution-free.
"""

from __future__ import annotations

from dataclasses import dataclass

REFERENCE_WIDTH = 320
"""Image width the pixel-valued parameters are tuned for."""


@dataclass(frozen=True)
class LookParams:
    """Every threshold of segmentation, features, On-Top-Of and classification."""

    smooth_range_m: float = 0.0008
    """Range sigma of the bilateral pre-filter: a few times the sensor noise, well under the smallest step."""
    step_edge_m: float = 0.0009
    """A depth discontinuity: the height jump between neighbours departs this much from the local planar
    prediction (so tilted planes are not edges, while a 2 mm plate on a plate is)."""
    level_slope: float = 0.15
    """Surfaces flatter than this (dz/dx, about 8.5 deg) take their depth edges from the edge-preserving
    filter, which would terrace steeper ones."""
    crease_deg: float = 28.0
    """A crease: neighbouring normals (one scale apart on either side) differ by more than this."""
    steep_deg: float = 62.0
    """Normals steeper than this from vertical are side walls seen at grazing angles, never region pixels."""
    min_region_px: int = 20
    """Regions smaller than this (at 320x240; scaled by area) are dropped as noise: about 9 x 9 mm, enough
    points for a plane fit, and no more, or the strips of objects deep in a heap go (see TUNING.md)."""
    reclaim_px: float = 2.0
    """Edge pixels this close to a region and on its local plane are given back to it (for its true size)."""
    reclaim_tol_m: float = 0.0012
    max_gap_px: float = 16.0
    """Two surfaces meet across at most this many wall/edge/dropout pixels (a tall wall seen obliquely)."""
    extrapolate_px: float = 4.0
    """Heights are compared at the border by following each side's tangent plane at most this far."""
    on_top_step_m: float = 0.001
    """One side of a border is on top when it is higher by more than this at a border point."""
    on_top_min_fraction: float = 0.3
    """... over at least this share of the shared border's points."""
    on_top_min_px: int = 4
    """... and over at least this many border points (at 320x240; scaled with width)."""
    side_gap_m: float = 0.006
    """Between two surfaces side by side the gap shows something lower than both (the tray, or the bottom of a
    crevice) by more than this: the higher one's wall goes down past the lower surface, and at such border
    points neither is on top of the other (`BorderEvidence.above`)."""
    normal_fit_points: int = 80
    """About this many (lattice) points nearest the centroid make the plane fit of the normal."""
    max_fit_points: int = 150
    """Points per region used for the quadric (curvature) fit, a regular subsample of larger regions."""
    tube_min_curvature: float = 20.0
    """Maximum curvature (1/m) above which a region is a tube: a radius under 5 cm. Tubes are at most 7 cm
    thick (C >= 28), while a fit across a fold or a crease of a box or plate reads up to about 20."""
    tube_max_width_diameters: float = 1.6
    """... and no wider than this many diameters (2 / C): seen from above, a barrel is never wider than it is
    thick (with margin for a fit that reads a barrel cut off at `steep_deg` too curved)."""
    tube_min_width_m: float = 0.024
    tube_noise_curvature: float = 10.0
    """The curvature of a quadric fitted across a width W has a noise of about sigma / W^2, so a region
    narrower than `tube_min_width_m` must be more strongly curved still: at W the threshold is
    tube_noise_curvature * (tube_min_width_m / W)^2 when that exceeds `tube_min_curvature`."""
    tube_min_fit_width_m: float = 0.012
    """Below this width (about six pixels) curvature is never trusted."""
    flat_max_height_m: float = 0.009
    """A region standing less than this above its support is a flat."""
    flat_min_step_m: float = 0.0015
    """... but a step down to another region thinner than this is no support: it is noise between fragments
    of one top cut apart by a depth edge, and no plate measures that thin."""
    tray_thin_min_px: int = 4
    """A region is that thin where it comes down to the tray within `flat_max_height_m` over at least this
    many border points (at 320x240; scaled with width), whatever the rest of its border to the tray shows: a
    plate propped up on the heap has its low edge on the tray, while the top of a box stands at least its
    height (3 cm or more) above the tray all round."""
    rest_max_deg: float = 20.0
    """A thin step counts as a plate's thickness over a surface within this angle of parallel to it (a plate
    lying on something follows it) ..."""
    rest_edge_drop_m: float = 0.008
    """... or over any surface along the region's low edge: where the region's centroid stands more than this
    above the border (a plate propped up with its low edge on another object), unless the region meets
    another face at a crease, as a leaning box's faces do at its ridge."""
    parcel_min_size_m: float = 0.03
    box_low_margin_m: float = 0.005
    """No parcel is thinner than 3 cm on any axis, so no box face tilted by b stands lower above the tray
    than 3 cm times cos b (a box resting on one edge; anything else stands higher). Within a heap, a surface
    whose lowest part (5th percentile) is lower than that, less this margin for noise, is a flat."""
    box_max_length_m: float = 0.152
    box_max_width_m: float = 0.112
    """No face of a parcel is longer or wider than these (the mail stream's parcels are at most 15 x 11 cm
    on their largest face, plus a pixel of measurement): a planar surface seen larger is a flat, however high
    it stands."""
    end_cap_min_px: int = 12
    """A planar region meeting a tube's barrel flush (no step either way) over at least this many border
    points (at 320x240; scaled with width) ..."""
    end_cap_max_ratio: float = 1.5
    """... and no longer than this many times the barrel's diameter (2 / C) is the tube's end face: the crease
    between the disc and the barrel of one tube (a box top or a plate beside a tube always steps up or down
    to it, the barrel falling away from its top line)."""
    end_cap_barrel_elongation: float = 1.5
    """... provided the barrel region is at least this many times longer than wide."""
    coplanar_deg: float = 4.0
    coplanar_m: float = 0.003
    """Two regions under one occluder are fragments of one surface when their normals agree within
    `coplanar_deg` and each centroid lies within `coplanar_m` of the other's plane."""

    def scale(self, width: int) -> int:
        """The integer pixel scale of an image `width` wide relative to the reference sensor."""
        return max(1, round(width / REFERENCE_WIDTH))
