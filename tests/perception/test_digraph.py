"""On-Top-Of: who lies on whom, cycles from a pinwheel, and the states they give."""

from __future__ import annotations

from synthetic import Box, Cylinder, pinwheel, plate, render

from heapseg.perception import SceneState, Shape, perceive

NOISE = 0.0003


def test_a_plate_lying_partly_on_a_box_is_on_top_of_it() -> None:
    res = perceive(
        render(
            [Box.resting(0.05, 0, (0.1, 0.1, 0.04)), plate(-0.02, 0, (0.2, 0.08, 0.003), 0, 0.04)],
            noise=NOISE,
        )
    )
    flat = next(r.id for r in res.regions if r.shape is Shape.FLAT)
    box = next(r.id for r in res.regions if r.shape is Shape.BOX)
    assert list(res.graph.edges) == [(flat, box)]
    data = res.graph.edges[flat, box]
    assert data["fraction"] > 0.5 and 0.002 < data["step"] < 0.006 and data["border"] > 10
    assert res.state is SceneState.OVERLAPPED


def test_a_pinwheel_of_plates_is_a_directed_cycle() -> None:
    for seed in range(3):
        res = perceive(render(pinwheel(), noise=NOISE, seed=seed))
        assert len(res.regions) == 3
        assert all(r.shape is Shape.FLAT for r in res.regions)
        assert res.graph.number_of_edges() == 3
        assert res.state is SceneState.AMBIGUOUS


def test_a_tube_among_overlapped_objects_is_unstable() -> None:
    objs = [Box.resting(0.05, 0, (0.1, 0.1, 0.04)), plate(-0.02, 0, (0.2, 0.08, 0.003), 0, 0.04)]
    res = perceive(render([*objs, Cylinder.lying(-0.15, -0.15, 0.02, 0.15, 10)], noise=NOISE))
    assert any(r.shape is Shape.TUBE for r in res.regions)
    assert res.state is SceneState.UNSTABLE


def test_separate_objects_are_dispersed() -> None:
    objs = [Box.resting(-0.15, 0, (0.06, 0.05, 0.03)), plate(0.1, 0.05, (0.12, 0.1, 0.004), 30)]
    res = perceive(render(objs, noise=NOISE))
    assert len(res.regions) == 2 and res.state is SceneState.DISPERSED


def test_an_empty_tray_is_empty() -> None:
    res = perceive(render([], noise=NOISE, dropout_rate=0.002))
    assert res.state is SceneState.EMPTY and res.regions == ()


def test_vertices_carry_the_region_fields() -> None:
    res = perceive(render([Box.resting(0, 0, (0.1, 0.06, 0.04))], noise=NOISE))
    (rid,) = res.graph.nodes
    data = res.graph.nodes[rid]
    assert data["shape"] is Shape.BOX and data["region"] == res.regions[0] and data["pixels"] > 100


def test_boxes_side_by_side_with_a_visible_gap_are_not_on_top_of_each_other() -> None:
    """The tray shows between them (near the nadir, where the taller one hides no gap): a wall goes down."""
    for gap in (0.002, 0.004):
        objs = [
            Box.resting(-0.04 - gap / 2, 0, (0.08, 0.06, 0.06)),
            Box.resting(0.04 + gap / 2, 0, (0.08, 0.06, 0.03)),
        ]
        res = perceive(render(objs, noise=NOISE))
        assert len(res.regions) == 2 and res.state is SceneState.DISPERSED
