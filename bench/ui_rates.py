"""The browser workbench's rates in Chromium with a 30-object heap, and the server's CPU per client.

Measured (see frontend/e2e/rates.mjs for the page side), over a fixed window while the session runs at full
speed:
- poses: batches of instance poses handed to each tab's 3D view (by viser's socket worker in the iframe);
- range images painted per second by each tab;
- highlight delay: from the server firing a transition (stamped with the server clock) to the end of the
  first animation frame that shows its step, on the server's clock (offset measured by ping/pong);
- server CPU: the process's CPU time (/proc) over the same window with 0, 1 and 3 tabs connected, idle
  (paused) and running; "serving" leaves out the session's simulation and live-image threads, whose work
  does not depend on the tabs, so what a client costs is not lost in the simulation's noise.

Targets: one tab: poses >= 30 Hz, range images >= 10 Hz, highlight delay median <= 100 ms; three tabs: range
images >= 5 Hz and highlight median <= 300 ms in each. `--busy` measures with another process keeping one core
busy the whole time (a machine that is not idle); `--view3d-off` with every tab's 3D view switched off. The
highlight delay is also split: "arriving after" is when the frame reached the page (the server's share).
Needs the built frontend and Chromium (`make bench` sees to both). Usage:
.venv/bin/python bench/ui_rates.py [--seconds 20] [--busy] [--view3d-off] [--root DIR] [--baseline DIR]:
`--root DIR` runs another tree's server and page (a copy of backend/, scenes/, strategies/ and
frontend/dist/), measured by this tree's bench; `--baseline DIR` measures DIR and then this tree in the same
run and prints the ratios (the machine's load changes less within one run than between runs).
"""

from __future__ import annotations

import argparse
import contextlib
import json
import os
import subprocess
import sys
import tempfile
import time
import urllib.request
from collections.abc import Iterator
from pathlib import Path
from typing import Any

from servercpu import cpu_seconds

ROOT = Path(__file__).resolve().parents[1]
SCENE = """format: heapseg-scene/1
name: bench-30
description: 30 objects for the UI benchmark.
random: {count: 30, seed: 7}
"""


class Window:
    """CPU cores the server used between `__init__` and `stop()`."""

    def __init__(self, pid: int) -> None:
        self.pid = pid
        self.c0, self.t0 = cpu_seconds(pid), time.monotonic()

    def stop(self) -> dict[str, float]:
        c1, dt = cpu_seconds(self.pid), time.monotonic() - self.t0
        return {"total": (c1[0] - self.c0[0]) / dt, "serving": (c1[1] - self.c0[1]) / dt}


def post(base: str, path: str, body: dict[str, object] | None = None) -> None:
    req = urllib.request.Request(
        base + path,
        data=json.dumps(body or {}).encode(),
        method="POST",
        headers={"Content-Type": "application/json"},  # no client id: a program's control
    )
    urllib.request.urlopen(req, timeout=120).read()


def wait_until_serving(base: str, server: subprocess.Popen[bytes], seconds: float = 180.0) -> None:
    """Until the server answers (building a 30-object heap takes a while on a loaded machine)."""
    deadline = time.monotonic() + seconds
    while time.monotonic() < deadline:
        if server.poll() is not None:
            raise SystemExit(f"heapseg serve exited with status {server.returncode} before serving")
        try:
            urllib.request.urlopen(base + "/api/config", timeout=2).read()
            return
        except OSError:
            time.sleep(0.2)
    raise SystemExit(f"heapseg serve did not answer on {base} within {seconds:.0f} s")


def run_phase(base: str, pid: int, clients: int, seconds: float) -> dict[str, Any]:
    """`clients` tabs: CPU while idle, then rates and CPU while running."""
    post(base, "/api/session/reset", {})
    post(base, "/api/session/speed", {"speed": 1000})
    result: dict[str, Any] = {"clients": clients}
    node = None
    if clients:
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
    time.sleep(1.0)
    idle = Window(pid)
    time.sleep(seconds)
    result["cpu_idle"] = idle.stop()
    running = Window(pid)
    post(base, "/api/session/run")
    if node is not None:
        assert node.stdout is not None and node.stdin is not None
        node.stdin.write("go\n")
        node.stdin.flush()
        for line in node.stdout:
            if line.startswith("DONE "):
                result.update(json.loads(line[5:]))
                break
    else:
        time.sleep(seconds)
    result["cpu_running"] = running.stop()
    post(base, "/api/session/pause")
    if node is not None:
        assert node.stdin is not None
        node.stdin.close()
        node.wait(60)
    return result


def per_client(phases: dict[int, dict[str, Any]], mode: str, kind: str, n: int) -> float:
    return (phases[n][mode][kind] - phases[0][mode][kind]) / n


BUSY_LOOP = "while True: pass"
"""The other process of `--busy`: one core kept busy in plain Python."""


@contextlib.contextmanager
def busy_core(on: bool) -> Iterator[None]:
    """Another process keeping one core busy while the block runs (nothing when not `on`)."""
    if not on:
        yield
        return
    hog = subprocess.Popen([sys.executable, "-c", BUSY_LOOP])
    try:
        yield
    finally:
        hog.kill()
        hog.wait(10)


def measure(root: Path | None, port: int, seconds: float) -> dict[int, dict[str, Any]]:
    """The phases (0, 1 and 3 tabs) with `root`'s server and page (None: this tree's)."""
    env = dict(os.environ)
    if root is not None:
        env["PYTHONPATH"] = str(root.resolve() / "backend")
    with tempfile.TemporaryDirectory() as tmp:
        scene = Path(tmp) / "bench-30.yaml"
        scene.write_text(SCENE)
        server = subprocess.Popen(
            [
                str(ROOT / ".venv" / "bin" / "heapseg"),
                "serve",
                "--port",
                str(port),
                "--scene",
                str(scene),
            ],
            cwd=root or ROOT,
            env=env,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
        )
        base = f"http://127.0.0.1:{port}"
        try:
            wait_until_serving(base, server)
            return {n: run_phase(base, server.pid, n, seconds) for n in (0, 1, 3)}
        finally:
            server.terminate()
            server.wait(10)


def report(phases: dict[int, dict[str, Any]], label: str, seconds: float) -> dict[str, float]:
    """Print one tree's figures; the headline figures, for ratios."""
    one, three = phases[1], phases[3]
    pose = min(one["pose_hz"])
    image = min(one["image_hz"])
    hl = one["highlight_ms"][0]
    mode = one.get("view3d") or "full"
    print(
        f"ui_rates ({label}; 30-object heap, Chromium headless, software WebGL; "
        f"3D view: {mode}, {seconds:.0f} s windows)"
    )
    print(f"  pose updates reaching the 3D view: {pose:.1f} Hz (target >= 30)")
    print(f"  range images painted per second:   {image:.1f} Hz (target >= 10)")
    print(
        f"  transition fired -> highlight painted: median {hl['median']:.0f} ms, p95 {hl['p95']:.0f} ms over "
        f"{hl['n']} steps, {hl['superseded']} superseded, arriving after {hl['arrival_median']:.0f} ms "
        f"(target median <= 100; clock offset "
        f"{hl['offset_ms']:.1f} ms, ping rtt {hl['rtt_ms']:.1f} ms)"
    )
    for mode in ("cpu_idle", "cpu_running"):
        base_cpu = phases[0][mode]
        print(
            f"  server CPU {mode[4:]:7s}: {base_cpu['total']:.2f} cores with no tab "
            f"(serving {base_cpu['serving']:.3f}); per tab, serving: "
            f"+{per_client(phases, mode, 'serving', 1):.3f} with one, "
            f"+{per_client(phases, mode, 'serving', 3):.3f} each with three; whole process: "
            f"{per_client(phases, mode, 'total', 1):+.2f} / {per_client(phases, mode, 'total', 3):+.2f}"
        )
    hl3 = [h["median"] for h in three["highlight_ms"]]
    print(
        f"  three tabs: poses {[round(x, 1) for x in three['pose_hz']]} Hz, "
        f"images {[round(x, 1) for x in three['image_hz']]} Hz (target >= 5), "
        f"highlight medians {[round(x) for x in hl3]} ms (target <= 300), arriving after "
        f"{[round(h['arrival_median']) for h in three['highlight_ms']]} ms"
    )
    if any(one["view3d_fps"]):  # measured where the page adapts its 3D view (light mode)
        print(
            f"  3D view rendered {one['view3d_fps'][0]:.1f} frames/s with one tab, "
            f"{[round(x, 1) for x in three['view3d_fps']]} with three (light mode adapts to the frame time)"
        )
    return {
        "pose_hz": pose,
        "image_hz": image,
        "highlight_ms": hl["median"],
        "three_image_hz": min(three["image_hz"]),
        "three_highlight_ms": max(hl3),
    }


def meets_targets(r: dict[str, float]) -> bool:
    return (
        r["pose_hz"] >= 30
        and r["image_hz"] >= 10
        and r["highlight_ms"] <= 100
        and r["three_image_hz"] >= 5
        and r["three_highlight_ms"] <= 300
    )


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--seconds", type=float, default=20.0, help="each window (a step takes ~1-3 s here)")
    ap.add_argument("--port", type=int, default=8795)
    ap.add_argument("--root", type=Path, default=None, help="another tree's server and page to measure")
    ap.add_argument("--baseline", type=Path, default=None, help="a tree to measure first, for ratios")
    ap.add_argument("--busy", action="store_true", help="another process keeps one core busy throughout")
    ap.add_argument("--view3d-off", action="store_true", help="the tabs with their 3D view switched off")
    args = ap.parse_args()
    if args.view3d_off:
        os.environ["RATES_VIEW3D"] = "off"  # read by rates.mjs
    load = "one core kept busy by another process" if args.busy else "no other load started"
    with busy_core(args.busy):
        before = None
        if args.baseline is not None:
            before = report(
                measure(args.baseline, args.port, args.seconds), f"{args.baseline}; {load}", args.seconds
            )
        after = report(
            measure(args.root, args.port, args.seconds), f"{args.root or 'this tree'}; {load}", args.seconds
        )
    if before is not None:
        ratios = ", ".join(f"{k} x{after[k] / before[k]:.2f}" for k in after if before[k])
        print(f"  after / before (same run): {ratios}")
    return 0 if meets_targets(after) else 1


if __name__ == "__main__":
    sys.exit(main())
