"""The browser workbench's rates in Chromium with a 30-object heap: pose updates per second reaching the 3D
view (frames on viser's websocket), range images per second, delay from a server step to the highlight on
the page (frame made on the server -> automaton highlight applied), and server CPU per connected client.

Targets: poses >= 30 Hz, range images >= 10 Hz, highlight delay <= 100 ms. Needs the built frontend and
Chromium (`make bench` sees to both). Usage: .venv/bin/python bench/ui_rates.py [--seconds 8]
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
import urllib.request
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SCENE = """format: heapseg-scene/1
name: bench-30
description: 30 objects for the UI benchmark.
random: {count: 30, seed: 7}
"""


def cpu_seconds(pid: int) -> float:
    fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def post(base: str, path: str, body: dict[str, object] | None = None) -> None:
    req = urllib.request.Request(
        base + path,
        data=json.dumps(body or {}).encode(),
        method="POST",
        headers={"Content-Type": "application/json", "X-Client-Id": "bench"},
    )
    urllib.request.urlopen(req, timeout=120).read()


def run_phase(base: str, pid: int, clients: int, seconds: float) -> dict[str, object]:
    post(base, "/api/session/lease", {"client_id": "bench", "force": True})
    post(base, "/api/session/reset", {})
    post(base, "/api/session/speed", {"speed": 1000})
    result: dict[str, object] = {"clients": clients}
    if clients == 0:
        c0, t0 = cpu_seconds(pid), time.monotonic()
        post(base, "/api/session/run")
        time.sleep(seconds)
        result["cpu"] = (cpu_seconds(pid) - c0) / (time.monotonic() - t0)
    else:
        node = subprocess.Popen(
            ["node", str(ROOT / "frontend" / "e2e" / "rates.mjs"), base, str(clients), str(seconds)],
            cwd=ROOT / "frontend",
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            text=True,
        )
        assert node.stdout is not None and node.stdin is not None
        for line in node.stdout:
            if line.startswith("READY"):
                break
        c0, t0 = cpu_seconds(pid), time.monotonic()
        post(base, "/api/session/run")
        node.stdin.write("go\n")
        node.stdin.flush()
        for line in node.stdout:
            if line.startswith("DONE "):
                result.update(json.loads(line[5:]))
                break
        result["cpu"] = (cpu_seconds(pid) - c0) / (time.monotonic() - t0)
        node.stdin.close()
        node.wait(60)
    post(base, "/api/session/pause")
    return result


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--seconds", type=float, default=8.0)
    ap.add_argument("--port", type=int, default=8795)
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        scene = Path(tmp) / "bench-30.yaml"
        scene.write_text(SCENE)
        server = subprocess.Popen(
            [
                str(ROOT / ".venv" / "bin" / "heapseg"),
                "serve",
                "--port",
                str(args.port),
                "--scene",
                str(scene),
            ],
            cwd=ROOT,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
        )
        base = f"http://127.0.0.1:{args.port}"
        try:
            for _ in range(300):
                try:
                    urllib.request.urlopen(base + "/api/config", timeout=1).read()
                    break
                except OSError:
                    time.sleep(0.1)
            idle = run_phase(base, server.pid, 0, args.seconds)
            one = run_phase(base, server.pid, 1, args.seconds)
            three = run_phase(base, server.pid, 3, args.seconds)
        finally:
            server.terminate()
            server.wait(10)
    pose = min(one["pose_hz"])  # type: ignore[type-var]
    image = min(one["image_hz"])  # type: ignore[type-var]
    hl = one["highlight_ms"]
    per_client_1 = float(one["cpu"]) - float(idle["cpu"])  # type: ignore[arg-type]
    per_client_3 = (float(three["cpu"]) - float(idle["cpu"])) / 3  # type: ignore[arg-type]
    print("ui_rates (30-object heap, Chromium headless, software WebGL)")
    print(f"  pose updates reaching the 3D view: {pose:.1f} Hz (target >= 30)")
    print(f"  range images per second:           {image:.1f} Hz (target >= 10)")
    print(
        f"  step -> highlight delay:           median {hl['median']:.1f} ms, p95 {hl['p95']:.1f} ms "  # type: ignore[index]
        f"over {hl['n']} steps (target <= 100)"
    )  # type: ignore[index]
    print(
        f"  server CPU: {idle['cpu']:.2f} cores running with no client; +{per_client_1:.2f} cores with one "
        f"client; +{per_client_3:.2f} cores per client with three"
    )
    print(
        f"  three clients: poses {[round(x, 1) for x in three['pose_hz']]} Hz, "  # type: ignore[attr-defined]
        f"images {[round(x, 1) for x in three['image_hz']]} Hz"
    )  # type: ignore[attr-defined]
    ok = pose >= 30 and image >= 10 and hl["median"] <= 100  # type: ignore[index]
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
