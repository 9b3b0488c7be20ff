"""The pipeline end to end: result types, JSON, drawing, a heap of 30, and both sensor resolutions."""

from __future__ import annotations

import json

import numpy as np
from synthetic import Box, Cylinder, heap, plate, render

from heapseg.perception import LookResult, SceneState, draw_regions, perceive
from heapseg.perception.image import RangeImage

NOISE = 0.0003


def test_to_json_is_plain_and_complete() -> None:
    res = perceive(
        render(
            [Box.resting(0.05, 0, (0.1, 0.1, 0.04)), plate(-0.02, 0, (0.2, 0.08, 0.003), 0, 0.04)],
            noise=NOISE,
        )
    )
    doc = json.loads(json.dumps(res.to_json()))
    assert doc["state"] == "OVERLAPPED"
    assert {"id", "shape", "centroid", "normal", "size", "curvature", "pixels"} <= set(doc["regions"][0])
    assert len(doc["edges"]) == 1 and len(doc["edges"][0]) == 2


def test_labels_match_regions() -> None:
    res = perceive(
        render([Box.resting(-0.1, 0, (0.06, 0.05, 0.03)), Cylinder.lying(0.1, 0, 0.02, 0.2, 0)], noise=NOISE)
    )
    assert res.labels.dtype == np.int32 and res.labels.shape == (240, 320)
    ids = sorted(r.id for r in res.regions)
    assert sorted(set(np.unique(res.labels)) - {0}) == ids
    for r in res.regions:
        assert int((res.labels == r.id).sum()) == r.pixels


def test_a_heap_of_thirty_segments_without_failing() -> None:
    for seed in range(3):
        img = render(heap(30, seed=seed), noise=NOISE, seed=seed, dropout_rate=0.001)
        res = perceive(img)
        assert isinstance(res, LookResult)
        assert len(res.regions) >= 5 and res.graph.number_of_edges() >= 3
        assert res.state in (SceneState.OVERLAPPED, SceneState.AMBIGUOUS, SceneState.UNSTABLE)
        assert res.timing_ms > 0
        image = draw_regions(img, res)
        assert image.dtype == np.uint8 and image.shape == (480, 640, 3)


def test_the_same_scene_at_640x480_gives_the_same_answer() -> None:
    objs = [Box.resting(0.05, 0, (0.1, 0.1, 0.04)), plate(-0.02, 0, (0.2, 0.08, 0.003), 0, 0.04)]
    lo, hi = perceive(render(objs, noise=NOISE)), perceive(render(objs, 640, 480, noise=NOISE))
    assert lo.state is hi.state is SceneState.OVERLAPPED
    assert sorted(r.shape.value for r in lo.regions) == sorted(r.shape.value for r in hi.regions)
    for a, b in zip(
        sorted(lo.regions, key=lambda r: r.pixels), sorted(hi.regions, key=lambda r: r.pixels), strict=True
    ):
        assert np.allclose(a.centroid, b.centroid, atol=0.003)
        assert np.allclose(a.size, b.size, atol=0.004)


def test_points_agree_with_range_image_points() -> None:
    from heapseg.perception.surface import compute_surface

    img: RangeImage = render([Box.resting(0.05, 0, (0.1, 0.1, 0.04))])
    s = compute_surface(img, 1, 0.0)
    ref = img.points()
    assert np.allclose(np.stack([s.x, s.y, s.z], -1), ref, atol=1e-5)


def test_a_strip_of_floor_between_a_tube_and_the_wall_is_not_an_object() -> None:
    """A tube lying 8 mm from the -x wall: the floor between them is too narrow for the tray mask's opening
    and was left as a region 0.4 mm high, a "flat" the tube lay on (UNSTABLE, and a thing nothing can pick
    or push, which held strategy 4's pushes to it by rule 7). It lies within the tray's tolerance: tray."""
    radius = 0.0175
    tube = Cylinder.lying(-0.295 + 0.008 + radius, -0.04, radius, 0.197, yaw_deg=90.0)
    image = render([tube], noise=NOISE)
    look = perceive(image)
    assert [str(r.shape) for r in look.regions] == ["tube"]
    assert look.state == SceneState.DISPERSED
    assert set(np.unique(look.labels)) == {0, look.regions[0].id}
