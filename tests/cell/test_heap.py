"""Heaps: declared objects land where the file says, random heaps settle inside the tray and pile up."""

from __future__ import annotations

import numpy as np
import pytest

from heapseg.cell.cell import Cell
from heapseg.cell.objects import mass_of, sample_objects
from heapseg.scene.spec import MAX_MASS, ObjectSpec, RandomSpec, SceneSpec


def test_declared_object_rests_where_placed() -> None:
    box = ObjectSpec("parcel", (0.10, 0.08, 0.05), (0.05, -0.04, 0.025), name="b")
    with Cell(SceneSpec("one", objects=(box,))) as cell:
        (state,) = cell.object_states()
        assert state.in_tray
        assert np.allclose(state.position, (0.05, -0.04, 0.025), atol=0.003)


def test_dropped_object_lands_on_the_one_below() -> None:
    base = ObjectSpec("parcel", (0.12, 0.10, 0.06), (0.0, 0.0, 0.03))
    flat = ObjectSpec("flat", (0.16, 0.12, 0.004), (0.0, 0.0))
    with Cell(SceneSpec("stack", objects=(base, flat))) as cell:
        z = cell.object_states()[1].position[2]
        assert z == pytest.approx(0.062, abs=0.003)


@pytest.mark.parametrize("seed", [0, 1])
def test_random_heap_settles_in_the_tray_and_piles_up(seed: int) -> None:
    with Cell(SceneSpec("heap", random=RandomSpec(15, seed=seed))) as cell:
        report = cell.settle_report
        assert report.at_rest and report.waves >= 3 and report.sim_seconds > 0
        states = cell.object_states()
        assert len(states) == 15 and all(s.in_tray for s in states)  # re-dropped, never lost
        assert max(s.position[2] for s in states) > 0.05  # objects pile on each other


def test_random_objects_are_mail_under_one_pound() -> None:
    objs = sample_objects(RandomSpec(200, seed=3), (0.6, 0.45))
    assert {o.kind for o in objs} == {"parcel", "flat", "tube"}
    assert all(0 < mass_of(o) < MAX_MASS for o in objs)
    assert all(0.002 <= o.size[2] <= 0.006 for o in objs if o.kind == "flat")


def test_same_seed_same_heap() -> None:
    scene = SceneSpec("heap", random=RandomSpec(8, seed=5))
    with Cell(scene) as a, Cell(scene) as b:
        assert np.array_equal(a.d.qpos, b.d.qpos)
