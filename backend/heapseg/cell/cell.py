"""The work cell: one MuJoCo model and its state, the heap in it, and the sensors that read it."""

from __future__ import annotations

import copy
import time
from collections.abc import Mapping
from dataclasses import dataclass, replace
from typing import Any

import mujoco
import networkx as nx
import numpy as np
from numpy.typing import NDArray

from heapseg.cell.build.convex import DecompositionError
from heapseg.cell.build.objects import ObjectEntry
from heapseg.cell.build.spec import build_spec
from heapseg.cell.config import CellConfig
from heapseg.cell.failures import compile_cell, heap_deadline, heap_failure, mesh_failure
from heapseg.cell.heap import SettleReport, SimulationError, in_tray, place, pour, settle
from heapseg.cell.objects import sample_objects
from heapseg.cell.physics import PhysicsState, object_geoms
from heapseg.cell.robot import Robot, RobotState
from heapseg.cell.sensor import RangeSensor
from heapseg.cell.stacking import stack
from heapseg.cell.support import awake_copy, support_edges
from heapseg.perception.image import RangeImage
from heapseg.scene.spec import SceneSpec, check_seed


@dataclass(frozen=True)
class ObjectState:
    """Where an object is now, from simulation truth (never shown to perception or control)."""

    id: int
    name: str
    kind: str
    position: tuple[float, float, float]
    quat: tuple[float, float, float, float]
    in_tray: bool


@dataclass(frozen=True)
class CellState:
    """A snapshot of the cell: MuJoCo's state, the robot's (with its tool rack) and the random generator's.

    The sensor and the heap keep nothing between steps outside these (the heap's sleeping bodies are
    MuJoCo's); the model is not changed once the heap is built."""

    physics: PhysicsState
    robot: RobotState
    rng: Mapping[str, Any]
    """The state of the generator behind the sensor's noise (a private copy)."""


class Cell:
    """A cell built from a scene. `seed` drives the random heap and the sensor noise."""

    def __init__(self, scene: SceneSpec, config: CellConfig | None = None, seed: int | None = None) -> None:
        base = config or CellConfig()
        self.config = replace(base, tray_size=scene.tray_size)
        self.scene = scene.with_seed(check_seed(seed, "the cell's seed"))
        self.seed = seed if seed is not None else (self.scene.random.seed if self.scene.random else 0)
        self.rng = np.random.default_rng(self.seed)
        objects = list(self.scene.objects)
        if self.scene.random is not None:
            objects += sample_objects(self.scene.random, self.scene.tray_size)
        try:
            self.spec, self.objects = build_spec(self.config, objects)
        except DecompositionError as exc:
            raise mesh_failure(exc, self.scene) from None
        self.m = compile_cell(self.spec, self.scene, self.objects)
        self.d = mujoco.MjData(self.m)
        self.body_ids = [mujoco.mj_name2id(self.m, mujoco.mjtObj.mjOBJ_BODY, e.body) for e in self.objects]
        self.geom_to_object = self._geom_to_object()
        self.robot = Robot(self.m, self.d, self.config, self.objects)
        mujoco.mj_forward(self.m, self.d)
        try:
            self.settle_report = self._build_heap(heap_deadline())
        except SimulationError as exc:
            raise heap_failure(exc, self.scene, self.objects, self.body_ids) from None
        self.sensor = RangeSensor(self.m, self.config)

    def _geom_to_object(self) -> NDArray[np.int32]:
        out = np.zeros(self.m.ngeom, dtype=np.int32)
        for entry, body in zip(self.objects, self.body_ids, strict=True):
            out[object_geoms(self.m, body)] = entry.id
        return out

    def _build_heap(self, deadline: float) -> SettleReport:
        n_declared = len(self.scene.objects)
        declared, poured = self.objects[:n_declared], self.objects[n_declared:]
        for e in declared:
            place(self.m, self.d, e)
        mujoco.mj_forward(self.m, self.d)
        report = SettleReport(0.0, 0.0, 0, 0, True)
        random = self.scene.random
        if poured and random is not None and random.layers is not None:
            report = stack(
                self.m,
                self.d,
                poured,
                self.config.inner_half,
                random.spread,
                random.layers,
                self.rng,
                self.support_graph,
                self.geom_to_object,
                deadline=deadline,
            )
        elif poured:
            spread = random.spread if random else 0.5
            report = pour(self.m, self.d, poured, self.config.inner_half, spread, self.rng, deadline=deadline)
        if self.scene.settle and declared:
            t0 = time.perf_counter()
            seconds, at_rest = settle(self.m, self.d, self.body_ids, deadline=deadline)
            report = replace(
                report,
                sim_seconds=report.sim_seconds + seconds,
                at_rest=at_rest and report.at_rest,
                wall_seconds=report.wall_seconds + time.perf_counter() - t0,
            )
        mujoco.mj_forward(self.m, self.d)
        return report

    def support_graph(self) -> nx.DiGraph:
        """Truth: u -> v where object u rests on object v, over the objects in the tray (their ids)."""
        present = {e.id for e in self.objects_in_tray()}
        roots = {b: e.id for e, b in zip(self.objects, self.body_ids, strict=True)}
        g = nx.DiGraph()
        g.add_nodes_from(sorted(present))
        g.add_edges_from(support_edges(self.m, awake_copy(self.m, self.d), roots, present))
        return g

    def close(self) -> None:
        self.sensor.close()

    def snapshot(self) -> CellState:
        return CellState(
            PhysicsState.capture(self.m, self.d),
            self.robot.snapshot(),
            copy.deepcopy(self.rng.bit_generator.state),
        )

    def restore(self, state: CellState) -> None:
        """Return to `state` exactly: stepping on from here repeats what followed the snapshot."""
        state.physics.restore_into(self.m, self.d)
        self.robot.restore(state.robot)
        self.rng.bit_generator.state = copy.deepcopy(dict(state.rng))

    def __enter__(self) -> Cell:
        return self

    def __exit__(self, *_: object) -> None:
        self.close()

    def sense(self) -> RangeImage:
        """One noisy range image of the tray."""
        return self.sensor.capture(self.d, self.rng)

    def label_image(self) -> NDArray[np.int32]:
        """Ground truth: object id per pixel (0 = tray or nothing). For evaluation only."""
        return self.sensor.labels(self.d, self.geom_to_object)

    def entry(self, object_id: int) -> ObjectEntry:
        return self.objects[object_id - 1]

    def object_states(self) -> list[ObjectState]:
        out = []
        for e, b in zip(self.objects, self.body_ids, strict=True):
            pos = self.d.xpos[b]
            q = self.d.xquat[b]
            out.append(
                ObjectState(
                    e.id,
                    e.spec.name or e.body,
                    e.spec.kind,
                    (float(pos[0]), float(pos[1]), float(pos[2])),
                    (float(q[0]), float(q[1]), float(q[2]), float(q[3])),
                    in_tray(pos, self.config.inner_half),
                )
            )
        return out

    def objects_in_tray(self) -> list[ObjectEntry]:
        return [
            e
            for e, b in zip(self.objects, self.body_ids, strict=True)
            if in_tray(self.d.xpos[b], self.config.inner_half)
        ]
