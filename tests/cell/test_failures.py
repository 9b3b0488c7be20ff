"""A cell that cannot be built from a scene fails as a SceneError at the object (issue 12): MuJoCo's compile
errors, a heap that diverges, a heap over its budgets, a seed numpy refuses."""

from __future__ import annotations

import time

import mujoco
import numpy as np
import pytest

from heapseg.cell.cell import Cell
from heapseg.cell.failures import heap_failure, object_place
from heapseg.cell.heap import SimulationError, pour, settle
from heapseg.cell.physics import free_dof_adr
from heapseg.errors import HeapsegError, SceneError
from heapseg.scene.spec import ObjectSpec, RandomSpec, SceneSpec

BOX = ObjectSpec("parcel", (0.10, 0.08, 0.05), (0.0, 0.0, 0.025), name="box", line=4)


@pytest.mark.parametrize(
    ("size", "why"),
    [
        (
            (5e-324, 0.1, 0.1),
            "size 0 must be positive in geom",
        ),  # a denormal: positive for the loader, zero for MuJoCo
        ((1e-9, 1e-9, 1e-9), "mass and inertia of moving bodies must be larger than mjMINVAL"),
    ],
)
def test_mujocos_compile_error_names_the_object_and_its_line(size: tuple[float, ...], why: str) -> None:
    """Below the loader's checks (a scene built in code): MuJoCo's refusal, at the object that caused it."""
    bad = ObjectSpec("parcel", size, (0.1, 0.0), mass=1e-9, name="speck", line=7)
    scene = SceneSpec("s", objects=(BOX, bad), source="s.yaml")
    with pytest.raises(SceneError) as info:
        Cell(scene)
    assert str(info.value) == f"s.yaml: line 7, objects[1] (speck): MuJoCo cannot build it: {why}"


def test_a_poured_object_is_placed_at_the_random_block() -> None:
    scene = SceneSpec("s", objects=(BOX,), random=RandomSpec(2, seed=1, line=9), source="s.yaml")
    with Cell(scene) as cell:
        assert object_place(scene, cell.objects[0]) == "line 4, objects[0] (box)"
        assert (
            object_place(scene, cell.objects[2])
            == f"line 9, field 'random' (object {cell.objects[2].spec.name})"
        )


def test_nan_while_settling_names_the_body_mujoco_found_it_in() -> None:
    scene = SceneSpec("s", objects=(BOX,), source="s.yaml")
    with Cell(scene) as cell:
        body = cell.body_ids[0]
        cell.d.qvel[free_dof_adr(cell.m, body) + 2] = np.nan
        with pytest.raises(SimulationError) as info:
            settle(cell.m, cell.d, cell.body_ids)
        assert info.value.body == body and "unstable" in str(info.value)
        error = heap_failure(info.value, scene, cell.objects, cell.body_ids)
        assert error.path == "s.yaml" and error.where == "line 4, objects[0] (box)"
        assert "first at this object" in error.detail


def test_a_divergence_outside_the_objects_names_none() -> None:
    scene = SceneSpec("s", objects=(BOX,), source="s.yaml")
    error = heap_failure(SimulationError("unstable", body=0), scene, [], [])
    assert error.where == "" and "the heap cannot be built" in str(error)


def test_settle_stops_at_its_wall_clock_deadline() -> None:
    with Cell(SceneSpec("s", objects=(BOX,), settle=False)) as cell:
        start = cell.d.time
        with pytest.raises(SimulationError, match="wall-clock budget"):
            settle(cell.m, cell.d, cell.body_ids, min_seconds=5.0, deadline=time.perf_counter() - 1)
        assert cell.d.time - start < 0.1  # caught at the first check, not after the simulated budget


def test_pouring_stops_at_its_simulated_budget() -> None:
    scene = SceneSpec("s", random=RandomSpec(6, seed=2))
    with Cell(scene) as cell:
        m, d = cell.m, cell.d
        mujoco.mj_resetData(m, d)
        report = pour(m, d, list(cell.objects), cell.config.inner_half, 0.45, cell.rng, max_seconds=0.5)
        assert report.sim_seconds <= 0.5 + 1e-9 and not report.at_rest


@pytest.mark.parametrize("seed", [-1, 2**31, 1.5])
def test_a_seed_numpy_refuses_is_a_heapseg_error(seed: object) -> None:
    with pytest.raises(HeapsegError, match="seed must be a whole number 0 to 2147483647"):
        Cell(SceneSpec("s", objects=(BOX,)), seed=seed)  # type: ignore[arg-type]
