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

Targets: poses >= 30 Hz, range images >= 10 Hz, highlight delay median <= 100 ms. Needs the built frontend
and Chromium (`make bench` sees to both). Usage: .venv/bin/python bench/ui_rates.py [--seconds 20]
[--root DIR]: DIR runs another tree's server and page (a copy of backend/, scenes/, strategies/ and
frontend/dist/), measured by this tree's bench, for before/after figures.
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
from typing import Any

ROOT = Path(__file__).resolve().parents[1]
SCENE = """format: heapseg-scene/1
name: bench-30
description: 30 objects for the UI benchmark.
random: {count: 30, seed: 7}
"""
SIM_THREADS = ("heapseg-session", "heapseg-live", "heapseg-noise", "llvmpipe")
"""Thread names (as /proc shows them) whose CPU is the simulation's, not the serving's: the session's
worker, its live pump, and the software GL threads rendering their range images."""


def _ticks(stat: Path) -> tuple[str, int]:
    text = stat.read_text()
    name = text[text.index("(") + 1 : text.rindex(")")]
    fields = text.rsplit(")", 1)[1].split()
    return name, int(fields[11]) + int(fields[12])


def cpu_seconds(pid: int) -> tuple[float, float]:
    """(whole process, serving threads only) CPU seconds so far."""
    hz = os.sysconf("SC_CLK_TCK")
    _, total = _ticks(Path(f"/proc/{pid}/stat"))
    sim = 0
    for task in Path(f"/proc/{pid}/task").iterdir():
        try:
            name, ticks = _ticks(task / "stat")
        except (FileNotFoundError, ProcessLookupError):
            continue
        if name.startswith(SIM_THREADS):
            sim += ticks
    return total / hz, (total - sim) / hz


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


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--seconds", type=float, default=20.0, help="each window (a step takes ~1-3 s here)")
    ap.add_argument("--port", type=int, default=8795)
    ap.add_argument("--root", type=Path, default=None, help="another tree's server and page to measure")
    args = ap.parse_args()
    env = dict(os.environ)
    if args.root is not None:
        env["PYTHONPATH"] = str(args.root.resolve() / "backend")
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
            cwd=args.root or ROOT,
            env=env,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
        )
        base = f"http://127.0.0.1:{args.port}"
        try:
            wait_until_serving(base, server)
            phases = {n: run_phase(base, server.pid, n, args.seconds) for n in (0, 1, 3)}
        finally:
            server.terminate()
            server.wait(10)
    one, three = phases[1], phases[3]
    pose = min(one["pose_hz"])
    image = min(one["image_hz"])
    hl = one["highlight_ms"][0]
    mode = one.get("view3d") or "full"
    print(
        f"ui_rates ({args.root or 'this tree'}; 30-object heap, Chromium headless, software WebGL; "
        f"3D view: {mode}, {args.seconds:.0f} s windows)"
    )
    print(f"  pose updates reaching the 3D view: {pose:.1f} Hz (target >= 30)")
    print(f"  range images painted per second:   {image:.1f} Hz (target >= 10)")
    print(
        f"  transition fired -> highlight painted: median {hl['median']:.0f} ms, p95 {hl['p95']:.0f} ms over "
        f"{hl['n']} steps, {hl['superseded']} superseded (target median <= 100; clock offset "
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
        f"images {[round(x, 1) for x in three['image_hz']]} Hz, "
        f"highlight medians {[round(x) for x in hl3]} ms"
    )
    ok = pose >= 30 and image >= 10 and hl["median"] <= 100
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
