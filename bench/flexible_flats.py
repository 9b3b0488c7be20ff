"""What flexible flats cost: a flex shell against plates on hinges, and flexible against rigid flats.

    .venv/bin/python bench/flexible_flats.py [--seeds 0-2] [--scene scenes/families/mail-03.yaml]
        [--episodes/--no-episodes] [--shell/--no-shell]

1. The choice (`--shell`): a bare 15-object mail heap (8 flats, 4 parcels, 3 tubes dropped into a tray)
   settled for 3 s, its flats rigid boxes, three plates on hinges (as the cell builds them) or a 5 x 4
   `flexcomp` shell each. CPU and wall seconds, and the ratio to rigid.
2. The budget (`--episodes`): whole strategy-1 episodes on a 15-object mail heap, the same heap with its
   flats rigid and flexible, interleaved seed by seed. Target: flexible at most 1.5 times the wall time per
   episode. CPU time is printed beside wall time because the machine may be shared: the ratio of CPU times
   is the one that does not depend on what else runs.
"""

from __future__ import annotations

import argparse
import math
import time
from dataclasses import replace
from typing import Any

import numpy as np

import heapseg  # noqa: F401  (before mujoco: heapseg picks MuJoCo's EGL backend)
from heapseg.cell.build.flexible import add_plates
from heapseg.cell.config import FlexConfig
from heapseg.control.loader import load_strategy
from heapseg.episode import Episode
from heapseg.experiments import parse_seeds
from heapseg.scene import load_scene

SHELL = (5, 4)
"""Vertices of a flat's flex shell, along its length and width."""


def _heap(seed: int) -> list[tuple[str, tuple[float, ...], tuple[float, float, float], float]]:
    rng = np.random.default_rng(seed)
    kinds = ["flat"] * 8 + ["parcel"] * 4 + ["tube"] * 3
    rng.shuffle(kinds)
    out = []
    for i, kind in enumerate(kinds):
        x, y = rng.uniform(-0.08, 0.08, 2)
        if kind == "flat":
            size = (rng.uniform(0.14, 0.26), rng.uniform(0.10, 0.17), rng.uniform(0.003, 0.006))
        elif kind == "parcel":
            size = tuple(sorted((rng.uniform(0.06, 0.15), rng.uniform(0.05, 0.11), rng.uniform(0.03, 0.08))))[
                ::-1
            ]
        else:
            size = (rng.uniform(0.15, 0.3), rng.uniform(0.035, 0.07))
        out.append((kind, size, (float(x), float(y), 0.03 + 0.04 * i), float(rng.uniform(-180, 180))))
    return out


def _mini_heap(variant: str, seed: int) -> Any:
    import mujoco

    spec = mujoco.MjSpec()
    spec.option.timestep = 0.002
    spec.option.cone = mujoco.mjtCone.mjCONE_ELLIPTIC
    spec.option.impratio = 5
    spec.option.enableflags |= mujoco.mjtEnableBit.mjENBL_SLEEP
    spec.option.sleep_tolerance = 0.002
    w = spec.worldbody
    box = mujoco.mjtGeom.mjGEOM_BOX
    w.add_geom(type=box, size=[0.31, 0.235, 0.01], pos=[0, 0, -0.01])
    for pos, size in (
        ([0.305, 0, 0.02], [0.005, 0.235, 0.02]),
        ([-0.305, 0, 0.02], [0.005, 0.235, 0.02]),
        ([0, 0.23, 0.02], [0.3, 0.005, 0.02]),
        ([0, -0.23, 0.02], [0.3, 0.005, 0.02]),
    ):
        w.add_geom(type=box, size=size, pos=pos)
    shells = []
    common = dict(condim=4, friction=[0.6, 0.005, 0.0001], solref=[0.008, 1])
    flex = FlexConfig()
    for i, (kind, size, pos, yaw) in enumerate(_heap(seed)):
        half = math.radians(yaw) / 2
        quat = [math.cos(half), 0, 0, math.sin(half)]
        if kind == "flat" and variant == "shell":
            length, width, t = size
            nx, ny = SHELL
            young = flex.bending_stiffness(t) * 12 * (1 - 0.3**2) / t**3
            shells.append(
                f'<flexcomp name="f{i}" type="grid" count="{nx} {ny} 1" spacing="{length / (nx - 1)} '
                f'{width / (ny - 1)} 0.01" pos="{pos[0]} {pos[1]} {pos[2]}" axisangle="0 0 1 {yaw}" '
                f'radius="{t / 2}" dim="2" mass="{650 * length * width * t}"><edge equality="false" '
                f'damping="0.001"/><elasticity young="{young}" poisson="0.3" thickness="{t}" '
                'elastic2d="bend"/><contact condim="4" solref="0.008 1" selfcollide="none"/></flexcomp>'
            )
            continue
        body = w.add_body(name=f"o{i}", pos=list(pos), quat=quat)
        body.add_freejoint()
        if kind == "tube":
            body.add_geom(
                type=mujoco.mjtGeom.mjGEOM_CYLINDER,
                size=[size[1] / 2, size[0] / 2, 0],
                quat=[math.sqrt(0.5), 0, math.sqrt(0.5), 0],
                mass=0.05,
                **common,
            )
            continue
        mass = min((650 if kind == "flat" else 250) * size[0] * size[1] * size[2], 0.43)
        half_extents = (size[0] / 2, size[1] / 2, size[2] / 2)
        if kind == "flat" and variant == "plates":
            add_plates(body, f"o{i}", half_extents, mass, flex, dict(common))
        else:
            body.add_geom(type=box, size=list(half_extents), mass=mass, **common)
    if shells:
        child = mujoco.MjSpec.from_string("<mujoco><worldbody>" + "".join(shells) + "</worldbody></mujoco>")
        spec.attach(child, frame=spec.worldbody.add_frame(), prefix="shell")
    return spec.compile()


def shell_against_plates(seeds: tuple[int, ...]) -> None:
    import mujoco

    print("1. a bare 15-object mail heap settled for 3 s: CPU s (wall s) per variant, ratio to rigid")
    totals: dict[str, list[float]] = {v: [0.0, 0.0] for v in ("rigid", "plates", "shell")}
    for seed in seeds:
        row = []
        for variant in totals:
            m = _mini_heap(variant, seed)
            d = mujoco.MjData(m)
            w0, c0 = time.perf_counter(), time.process_time()
            for _ in range(round(3.0 / m.opt.timestep)):
                mujoco.mj_step(m, d)
            cpu, wall = time.process_time() - c0, time.perf_counter() - w0
            totals[variant][0] += cpu
            totals[variant][1] += wall
            row.append(f"{variant} {cpu:5.2f} ({wall:5.2f}, nv {m.nv})")
        print(f"   seed {seed}: " + ", ".join(row))
    base = totals["rigid"]
    print(
        "   ratio to rigid, CPU (wall): "
        + ", ".join(f"{v} {t[0] / base[0]:.2f} ({t[1] / base[1]:.2f})" for v, t in totals.items())
    )


def episodes(scene_file: str, seeds: tuple[int, ...]) -> None:
    scene = load_scene(scene_file)
    assert scene.random is not None, "a random heap is needed: its flats are made rigid and flexible"
    strategy = load_strategy("strategies/strategy-1.yaml")
    print(f"2. strategy-1 episodes on {scene.name}, its flats rigid and flexible, interleaved")
    totals = {False: [0.0, 0.0, 0], True: [0.0, 0.0, 0]}
    for seed in seeds:
        for flexible in (False, True):
            s = replace(scene, random=replace(scene.random, flexible=flexible))
            w0, c0 = time.perf_counter(), time.process_time()
            with Episode(s, strategy, seed=seed, max_actions=150) as ep:
                summary = ep.run().to_dict()
            cpu, wall = time.process_time() - c0, time.perf_counter() - w0
            totals[flexible][0] += wall
            totals[flexible][1] += cpu
            totals[flexible][2] += int(summary["steps"])
            kind = "flexible" if flexible else "rigid   "
            print(
                f"   seed {seed} {kind}: wall {wall:6.1f} s, CPU {cpu:6.1f} s, "
                f"{summary['steps']} steps, converged {summary['converged']}, removed "
                f"{summary['objects_removed']}/{summary['objects']}",
                flush=True,
            )
    (rw, rc, rn), (fw, fc, fn) = totals[False], totals[True]
    print(
        f"   flexible / rigid per episode: wall {fw / rw:.2f}, CPU {fc / rc:.2f}; "
        f"per step: wall {(fw / fn) / (rw / rn):.2f}, CPU {(fc / fn) / (rc / rn):.2f} (target: wall <= 1.5)"
    )


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--seeds", default="0-2")
    p.add_argument("--scene", default="scenes/families/mail-03.yaml")
    p.add_argument("--episodes", action=argparse.BooleanOptionalAction, default=True)
    p.add_argument("--shell", action=argparse.BooleanOptionalAction, default=True)
    a = p.parse_args()
    seeds = parse_seeds(a.seeds)
    if a.shell:
        shell_against_plates(seeds)
    if a.episodes:
        episodes(a.scene, seeds)


if __name__ == "__main__":
    main()
