"""The jobs behind the paper's findings: an episode with the trail of what each action did, and one shake.

`episode_trail` runs an episode step by step and keeps, beside its summary, for every Look the perceived and
the true scene state, and for every manipulation the Look before it and after it, the truth's cycles before
and after (which objects rest on one another in a ring), the object it aimed at and whether it lost a tool or
an object. `shake_trial` builds a heap, shakes it once with the stage given other limits, and keeps what
the shake did to the truth and to the Look. The truth is read for evaluation only: the robot never sees it.
"""

from __future__ import annotations

from dataclasses import replace
from typing import Any

import mujoco
import networkx as nx
import numpy as np

from heapseg.cell.build.groups import GROUP_OBJECT
from heapseg.cell.cell import Cell
from heapseg.cell.config import CellConfig
from heapseg.cell.truth import true_graph
from heapseg.experiments.plan import Job
from heapseg.perception.state import scene_state
from heapseg.vocabulary import ActionKind, MailClass, Pathological

LOSSES = frozenset(
    {
        Pathological.LOST_TOOL,
        Pathological.TOOL_AND_OBJECT_LOST,
        Pathological.LOST_OBJECT_ABOVE_WORKSPACE,
        Pathological.LOST_OBJECT_AWAY_FROM_WORKSPACE,
    }
)
"""The paper's "tool and object losses"."""
MANIPULATIONS = frozenset({ActionKind.PICK, ActionKind.PUSH, ActionKind.SHAKE})


def truth_view(cell: Cell) -> dict[str, Any]:
    """The true scene state, and the rings: the objects of each cycle of the support graph (a strongly
    connected part of more than one object), with whether all of them are flats."""
    g = true_graph(cell)
    rings = [sorted(int(n) for n in part) for part in nx.strongly_connected_components(g) if len(part) > 1]
    flats = [all(cell.entry(n).spec.mail_class is MailClass.FLAT for n in ring) for ring in rings]
    return {"state": str(scene_state(g)), "rings": rings, "flat_rings": flats}


def aimed_object(cell: Cell, point: tuple[float, float, float]) -> dict[str, Any] | None:
    """The object straight under a point (a region's centroid: the object vision meant), its mail class and
    whether it is flexible; None if the point is over no object."""
    groups = np.zeros(6, dtype=np.uint8)
    groups[GROUP_OBJECT] = 1
    gid = np.zeros(1, dtype=np.int32)
    start = np.array([point[0], point[1], 2.0])
    mujoco.mj_ray(cell.m, cell.d, start, np.array([0.0, 0.0, -1.0]), groups, 1, -1, gid)
    obj = int(cell.geom_to_object[gid[0]]) if gid[0] >= 0 else 0
    if obj <= 0:
        return None
    spec = cell.entry(obj).spec
    return {"id": obj, "kind": str(spec.mail_class), "flexible": bool(spec.flexible)}


def in_ring(view: dict[str, Any], obj: int) -> bool:
    return any(obj in ring for ring in view["rings"])


def episode_trail(job: Job) -> dict[str, Any]:
    """The episode's summary and its trail (``looks``: [perceived, true] per Look; ``acts``: one record per
    manipulation)."""
    from heapseg.experiments.jobs import job_episode

    looks: list[list[str]] = []
    acts: list[dict[str, Any]] = []
    with job_episode(job) as ep:
        cell = ep.cell
        while not ep.done:
            before_look = ep.look
            before = truth_view(cell)
            # What each region of the Look is (the object under its centroid), read before the action moves
            # anything: a pick aims at its target region's centroid.
            under = {r.id: aimed_object(cell, r.centroid) for r in before_look.regions} if before_look else {}
            rec = ep.step()
            if rec.look is None:
                continue
            after = truth_view(cell)
            looks.append([rec.look.state.value, after["state"]])
            if rec.request.kind not in MANIPULATIONS or before_look is None:
                continue
            region = rec.request.target_region
            target = under.get(region) if rec.request.kind == ActionKind.PICK and region is not None else None
            ringed = [set(r) for r in before["rings"]]
            acts.append(
                {
                    "kind": str(rec.request.kind),
                    "look_before": before_look.state.value,
                    "look_after": rec.look.state.value,
                    "truth_before": before["state"],
                    "truth_after": after["state"],
                    "rings_before": len(ringed),
                    "flat_ring_before": any(before["flat_rings"]),
                    "rings_broken": sum(1 for r in ringed if not any(r <= set(a) for a in after["rings"])),
                    "target": target,
                    "target_in_ring": bool(target and in_ring(before, target["id"])),
                    "event": rec.outcome.event if rec.outcome is not None else None,
                    "pathological": rec.pathological,
                    "loss": rec.pathological in LOSSES,
                }
            )
        return {**ep.summary().to_dict(), "looks": looks, "acts": acts}


def shake_trial(job: Job, accel: float, speed: float | None = None) -> dict[str, Any]:
    """Build the job's heap, shake it once (the strategy's shake, the stage given `accel` m/s^2 and `speed`
    m/s), and keep the truth and the Look before and after."""
    from heapseg.actions import ActionExecutor
    from heapseg.actions.params import ActionParams
    from heapseg.control.loader import load_strategy
    from heapseg.control.model import ActionRequest
    from heapseg.perception.look import perceive
    from heapseg.scene import load_scene

    strategy = load_strategy(job.strategy_file)
    base = CellConfig()
    config = replace(base, stage_max_accel=accel, stage_max_speed=speed or base.stage_max_speed)
    with Cell(load_scene(job.scene_file), config, seed=job.seed) as cell:
        before, look_before = truth_view(cell), perceive(cell.sense()).state.value
        edges = set(true_graph(cell).edges)
        params = ActionParams.from_params(strategy.params)
        out = ActionExecutor(cell, params).execute(
            ActionRequest(ActionKind.SHAKE, duration=params.shake_duration)
        )
        after, look_after = truth_view(cell), perceive(cell.sense()).state.value
        ringed = [set(r) for r in before["rings"]]
        return {
            "accel": accel,
            "speed": config.stage_max_speed,
            "event": out.event,
            "look_before": look_before,
            "look_after": look_after,
            "truth_before": before["state"],
            "truth_after": after["state"],
            "rings_before": len(ringed),
            "flat_ring_before": any(before["flat_rings"]),
            "rings_broken": sum(1 for r in ringed if not any(r <= set(a) for a in after["rings"])),
            "support_changed": edges != set(true_graph(cell).edges),
        }
