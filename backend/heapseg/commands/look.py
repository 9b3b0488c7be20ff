"""`heapseg look SCENE`: one Look at a scene, with the truth beside it."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import cv2
import numpy as np

from heapseg.evaluation.look_report import LookReport
from heapseg.vocabulary import ActionKind

DEPTH_PNG_UNIT = 1e-4
"""The 16-bit range PNG stores depth in units of 0.1 mm (so up to 6.5 m); 0 = no return."""


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("scene", help="a scene file (heapseg-scene/1)")
    p.add_argument("--seed", type=int, default=None, help="seed of the random heap and the sensor noise")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument(
        "--save-image", metavar="PATH", help="write the range image (16-bit PNG) and PATH-regions.png"
    )


def run(args: argparse.Namespace) -> int:
    from heapseg.cell.cell import Cell
    from heapseg.evaluation.look_report import look_at
    from heapseg.scene import load_scene

    scene = load_scene(args.scene)
    with Cell(scene, seed=args.seed) as cell:
        report = look_at(cell)
    if args.save_image:
        save_images(report, Path(args.save_image))
    if args.json:
        print(json.dumps(report.to_json()))
    else:
        print(format_report(report))
    return 0


def save_images(report: LookReport, path: Path) -> tuple[Path, Path]:
    from heapseg.perception.draw import draw_regions

    path = path if path.suffix.lower() == ".png" else path.with_suffix(".png")
    path.parent.mkdir(parents=True, exist_ok=True)
    depth = np.clip(np.round(report.image.depth / DEPTH_PNG_UNIT), 0, 65535).astype(np.uint16)
    cv2.imwrite(str(path), depth)
    picture = path.with_name(path.stem + "-regions.png")
    cv2.imwrite(str(picture), draw_regions(report.image, report.look))
    return path, picture


def format_report(report: LookReport) -> str:
    j = report.to_json()
    lines = [f"scene {j['scene']} (seed {j['seed']}): {len(j['regions'])} regions, state {j['state']}", ""]
    lines.append(
        f"{'id':>3} {'class':<5} {'centroid x,y,z (mm)':<22} {'normal':<19} {'size L,W,H (mm)':<18} "
        f"{'C 1/m':>6} {'px':>5} {'object':>6}"
    )
    for r in j["regions"]:
        c = ",".join(f"{v * 1000:.0f}" for v in r["centroid"])
        n = ",".join(f"{v:+.2f}" for v in r["normal"])
        s = ",".join(f"{v * 1000:.0f}" for v in r["size"])
        lines.append(
            f"{r['id']:>3} {r['shape']:<5} {c:<22} {n:<19} {s:<18} {r['curvature']:>6.1f} "
            f"{r['pixels']:>5} {r['object']:>6}"
        )
    edges = ", ".join(f"{u}->{v}" for u, v in j["edges"]) or "none"
    lines += ["", f"On-Top-Of (region u on top of v): {edges}", f"state: {j['state']}", ""]
    t = j["truth"]
    names = {o["id"]: o["name"] for o in t["objects"]}
    tedges = ", ".join(f"{names[u]}->{names[v]}" for u, v in t["edges"]) or "none"
    lines.append(
        f"truth: {len(t['objects'])} objects in the tray, state {t['state']}, {t['layers']} layers "
        "(the longest chain of objects resting on one another)"
    )
    lines.append(f"truth On-Top-Of (object u rests on v): {tedges}")
    if t["hidden"]:
        lines.append("hidden from the sensor: " + ", ".join(names[i] for i in t["hidden"]))
    lines.append(("OK: " if j["vision_matches_truth"] else "DIFFERS: ") + j["note"])
    tm = j["timing_ms"]
    lines.append(
        f"timing: sense {tm['sense']:.1f} ms ({j['sensor']['backend']}), perceive {tm['perceive']:.1f} ms, "
        f"look {tm[ActionKind.LOOK]:.1f} ms; settle {j['settle']['sim_seconds']:.2f} s simulated in "
        f"{j['settle']['wall_seconds']:.2f} s"
    )
    return "\n".join(lines)
