"""Region measurements and shape classes, as properties over random poses."""

from __future__ import annotations

import numpy as np
from hypothesis import example, given, settings
from hypothesis import strategies as st
from synthetic import Box, Cylinder, camera, plate, render, rotation, tilted_plate

from heapseg.perception import Shape, perceive

NOISE = 0.0003
SETTINGS = settings(max_examples=25, deadline=None)


def _close(measured: float, true: float, rel: float = 0.1, abs_: float = 0.005) -> bool:
    return abs(measured - true) <= max(rel * true, abs_)


@SETTINGS
@example(
    length=0.03125, ratio=0.5, height=0.03125, yaw=82.0, pitch=0.0, roll=0.0, x=0.0625, y=0.0, seed=0
)  # a small near-square box whose yaw reads 7.9 degrees off (pixel quantisation)
@given(
    length=st.floats(0.03, 0.15),
    ratio=st.floats(0.4, 1.0),
    height=st.floats(0.02, 0.12),
    yaw=st.floats(-90, 90),
    pitch=st.floats(-5, 5),
    roll=st.floats(-5, 5),
    x=st.floats(-0.15, 0.15),
    y=st.floats(-0.1, 0.1),
    seed=st.integers(0, 1000),
)
def test_a_box_is_one_box_region_of_its_size(
    length: float,
    ratio: float,
    height: float,
    yaw: float,
    pitch: float,
    roll: float,
    x: float,
    y: float,
    seed: int,
) -> None:
    width = max(0.02, length * ratio)
    r = rotation(yaw, pitch, roll)
    half = np.array([length, width, height]) / 2
    corners = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]) * half
    cz = -float((corners @ r.T)[:, 2].min())
    box = Box.posed((x, y, cz), (length, width, height), r)
    res = perceive(render([box], noise=NOISE, seed=seed))
    assert len(res.regions) == 1
    reg = res.regions[0]
    assert reg.shape is Shape.BOX
    top = np.array([x, y, cz]) + r @ np.array([0.0, 0.0, height / 2])
    assert np.linalg.norm(np.array(reg.centroid) - top) <= 0.005
    assert _close(reg.size[0], length) and _close(reg.size[1], width)
    assert _close(reg.size[2], float(top[2]))
    assert np.degrees(np.arccos(reg.normal[2])) <= np.degrees(np.arccos(r[2, 2])) + 3.0
    if length - width > 0.01:
        # The long axis of a blob whose sides are quantised to pixels: an edge pixel at each end of the
        # length-width difference can turn it by atan(2 gsd / (L - W)); a near-square small box (3.1 x
        # 2.0 cm, 15 x 10 px) read 7.9 degrees off, while long boxes are held to about 5 degrees.
        cam = camera()
        gsd = (cam.position[2] - top[2]) / cam.fx
        tolerance = 5.0 + float(np.degrees(np.arctan2(2 * gsd, length - width)))
        assert abs((reg.yaw_deg - yaw + 90) % 180 - 90) < tolerance


@SETTINGS
@given(
    radius=st.floats(0.015, 0.04),
    length=st.floats(0.12, 0.35),
    yaw=st.floats(-90, 90),
    x=st.floats(-0.05, 0.05),
    y=st.floats(-0.05, 0.05),
    seed=st.integers(0, 1000),
)
def test_a_tube_is_one_tube_region_with_curvature_near_one_over_r(
    radius: float, length: float, yaw: float, x: float, y: float, seed: int
) -> None:
    res = perceive(render([Cylinder.lying(x, y, radius, length, yaw)], noise=NOISE, seed=seed))
    assert len(res.regions) == 1
    reg = res.regions[0]
    assert reg.shape is Shape.TUBE
    assert 0.7 / radius <= reg.curvature <= 1.6 / radius
    assert _close(reg.size[0], length)


@SETTINGS
@given(
    length=st.floats(0.08, 0.3),
    ratio=st.floats(0.3, 1.0),
    thickness=st.floats(0.002, 0.006),
    yaw=st.floats(-90, 90),
    seed=st.integers(0, 1000),
)
def test_a_thin_plate_is_flat_and_as_thick_as_it_is(
    length: float, ratio: float, thickness: float, yaw: float, seed: int
) -> None:
    width = max(0.08, length * ratio)
    res = perceive(render([plate(0.01, -0.02, (length, width, thickness), yaw)], noise=NOISE, seed=seed))
    assert len(res.regions) == 1
    reg = res.regions[0]
    assert reg.shape is Shape.FLAT
    assert abs(reg.size[2] - thickness) <= 0.0015
    assert reg.curvature < 5.0


def test_a_flat_hiding_a_smaller_box_is_seen_as_one_tall_box() -> None:
    """The paper's deliberate vision failure: only tray around the plate, so it stands as high as the box."""
    res = perceive(
        render(
            [Box.resting(0, 0, (0.08, 0.06, 0.05)), plate(0, 0, (0.2, 0.15, 0.003), 10, 0.05)], noise=NOISE
        )
    )
    assert len(res.regions) == 1
    assert res.regions[0].shape is Shape.BOX
    assert abs(res.regions[0].size[2] - 0.053) < 0.004


def test_a_flat_on_a_box_measures_its_own_thickness() -> None:
    res = perceive(
        render(
            [Box.resting(0.05, 0, (0.1, 0.1, 0.04)), plate(-0.02, 0, (0.2, 0.08, 0.003), 0, 0.04)],
            noise=NOISE,
        )
    )
    shapes = sorted(r.shape.value for r in res.regions)
    assert shapes == ["box", "flat"]
    flat = next(r for r in res.regions if r.shape is Shape.FLAT)
    assert abs(flat.size[2] - 0.003) < 0.0015


def test_a_tilted_plate_lower_than_any_box_face_of_its_tilt_is_flat() -> None:
    """Propped on a 2 cm block hidden under it and on a box's edge, it shows no step of a plate's thickness
    anywhere, but its low end hangs 1.2 cm over the tray: no box face tilted 22 degrees is that low."""
    objs = [
        Box.resting(-0.05, 0, (0.03, 0.04, 0.02)),
        Box.resting(0.08, 0, (0.06, 0.14, 0.06)),
        tilted_plate((-0.07, 0.0), (0.05, 0.0), 0.012, 0.06, 0.08, 0.004, overhang=0.01),
    ]
    res = perceive(render(objs, noise=NOISE))
    tilted = [r for r in res.regions if r.normal[2] < 0.97]
    assert len(tilted) == 1 and tilted[0].size[2] > 0.02 and tilted[0].shape is Shape.FLAT
    assert sorted(r.shape.value for r in res.regions) == ["box", "flat"]


def test_a_plate_too_large_for_a_parcel_standing_high_on_the_heap_is_flat() -> None:
    """It stands 2.4 cm above the box peeking out from under it, but no parcel face is 22 x 15 cm."""
    objs = [
        Box.resting(0, 0, (0.1, 0.08, 0.05)),
        Box.resting(0.1, 0.0, (0.08, 0.06, 0.03)),
        plate(0.0, 0, (0.22, 0.15, 0.004), 0, 0.05),
    ]
    res = perceive(render(objs, noise=NOISE))
    big = max(res.regions, key=lambda r: r.pixels)
    assert big.size[2] > 0.02 and big.shape is Shape.FLAT
    assert sorted(r.shape.value for r in res.regions) == ["box", "flat"]


def test_fragments_of_a_plate_cut_by_a_box_across_it_share_the_plate_shape() -> None:
    """Each half of the plate alone would pass for a box top 5 cm up; together they are too large for one."""
    objs = [
        Box.resting(-0.05, 0, (0.06, 0.06, 0.05)),
        Box.resting(0.05, 0.0, (0.06, 0.06, 0.05)),
        plate(0, 0, (0.2, 0.1, 0.004), 0, 0.05),
        Box.resting(0, 0, (0.04, 0.14, 0.04), 0, 0.054),
    ]
    res = perceive(render(objs, noise=NOISE))
    halves = [r for r in res.regions if abs(r.top_z - 0.054) < 0.002]
    assert len(halves) == 2
    assert all(r.size[0] < 0.12 and r.size[2] > 0.04 and r.shape is Shape.FLAT for r in halves)
    top = next(r for r in res.regions if r.top_z > 0.09)
    assert top.shape is Shape.BOX


def test_a_tube_lying_against_a_box_does_not_make_it_thin() -> None:
    """The box top is a few mm above the tube's silhouette beside it: not a plate's thickness."""
    res = perceive(
        render([Box.resting(0, 0, (0.1, 0.08, 0.04)), Cylinder.lying(0, 0.062, 0.022, 0.2)], noise=NOISE)
    )
    box = next(r for r in res.regions if r.curvature < 5.0)
    assert box.shape is Shape.BOX and abs(box.size[2] - 0.04) < 0.003


def test_a_plate_propped_on_a_box_with_its_low_edge_on_the_tray_is_flat() -> None:
    """Its border with the tray is thin only along the low edge; elsewhere it stands high over the tray."""
    objs = [
        Box.resting(0.06, 0, (0.06, 0.14, 0.05)),
        tilted_plate((-0.1, 0.0), (0.06, 0.0), 0.0, 0.05, 0.1, 0.004, overhang=0.02),
    ]
    res = perceive(render(objs, noise=NOISE))
    plate_region = max(res.regions, key=lambda r: r.pixels)
    assert plate_region.normal[2] < 0.99 and plate_region.shape is Shape.FLAT


def test_a_plate_propped_with_its_low_edge_on_a_lower_box_is_flat() -> None:
    """It lies 32 degrees steeper than the box top its low edge rests on, and touches the tray nowhere."""
    objs = [
        Box.resting(-0.08, 0, (0.06, 0.14, 0.03)),
        Box.resting(0.07, 0, (0.06, 0.14, 0.10)),
        tilted_plate((-0.07, 0.0), (0.04, 0.0), 0.03, 0.10, 0.08, 0.004, overhang=0.01),
    ]
    res = perceive(render(objs, noise=NOISE))
    tilted = [r for r in res.regions if r.normal[2] < 0.95]
    assert len(tilted) == 1 and tilted[0].shape is Shape.FLAT
    assert sorted(r.shape.value for r in res.regions) == ["box", "box", "flat"]


def test_a_tipped_box_whose_face_falls_to_a_neighbour_within_a_plate_thickness_stays_a_box() -> None:
    """Its 40 degree face ends 8 mm above the box beside it, on its low side, like a propped plate's edge;
    but the face meets the box's other face at the ridge, which no plate has."""
    tipped = Box.posed((0.0, 0.0, 0.045), (0.08, 0.08, 0.05), rotation(0, 40, 0))
    res = perceive(render([tipped, Box.resting(0.07, 0.0, (0.06, 0.12, 0.028))], noise=NOISE))
    faces = [r for r in res.regions if r.normal[2] < 0.95]
    assert len(faces) == 2
    assert all(r.shape is Shape.BOX for r in res.regions)
