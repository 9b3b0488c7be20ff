"""Load and soak: websocket watchers (no browsers) on one running session, for minutes.

Each watcher opens what a tab opens: /ws (frames and range images; it acknowledges what it received, as the
page does every animation frame) and /viser (the 3D view's socket; a pose batch is a viser frame carrying
instance poses, `batched_positions`). The session runs at full speed on a 30-object heap, reset whenever
an episode ends. Measured:
- per watcher: frames, range images and pose batches per second;
- the server's CPU: cores with no watcher while running (a baseline window), then with the watchers, and
  the serving threads alone (the simulation's threads left out, as in bench/ui_rates.py);
- the server's RSS every few seconds after a warm-up, and its growth;
- a stalled client (connected to /ws and /viser, never reading) joins at half time: the others' rates in the
  half before and the half after;
- the time `heapseg serve` takes to stop on SIGTERM at the end, with every watcher connected.

Targets: >= 20 Hz poses per watcher, <= 1 extra core, RSS growth < 50 MB after warm-up, the others' rates
unchanged by the stalled client, SIGTERM within 2 s. Usage: .venv/bin/python bench/load_soak.py
[--seconds 600] [--watchers 30] [--port 8796]; the figures of a full run are in the README's threat model.
"""

from __future__ import annotations

import argparse
import asyncio
import contextlib
import json
import os
import signal
import statistics
import subprocess
import sys
import tempfile
import time
import urllib.request
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import viser
import zstandard
from websockets.asyncio.client import ClientConnection, connect

from servercpu import cpu_seconds

ROOT = Path(__file__).resolve().parents[1]
SCENE = """format: heapseg-scene/1
name: soak-30
description: 30 objects for the load and soak benchmark.
random: {count: 30, seed: 11}
"""
POSES = b"batched_positions"
WARM_UP = 30.0
"""Seconds after the watchers connect before RSS and rates count (caches fill, the first episode builds)."""
SAMPLE = 5.0
"""Seconds between RSS samples."""
ACK_EVERY = 1 / 60
"""Seconds between a watcher's acknowledgements (the page acknowledges once an animation frame)."""


def rss_mb(pid: int) -> float:
    for line in Path(f"/proc/{pid}/status").read_text().splitlines():
        if line.startswith("VmRSS:"):
            return int(line.split()[1]) / 1024
    return 0.0


class CpuWindow:
    def __init__(self, pid: int) -> None:
        self.pid, self.c0, self.t0 = pid, cpu_seconds(pid), time.monotonic()

    def cores(self) -> tuple[float, float]:
        """(whole process, serving threads) cores used since the window opened."""
        c1, dt = cpu_seconds(self.pid), time.monotonic() - self.t0
        return (c1[0] - self.c0[0]) / dt, (c1[1] - self.c0[1]) / dt


@dataclass
class Counts:
    frames: int = 0
    images: int = 0
    poses: int = 0
    errors: list[str] = field(default_factory=list)

    def snapshot(self) -> tuple[int, int, int]:
        return self.frames, self.images, self.poses


def has_poses(frame: bytes, unzstd: zstandard.ZstdDecompressor) -> bool:
    """Whether a viser frame carries instance poses (its layout: 8 bytes of size, 8 of compressed size, the
    zstd-compressed msgpack, then raw buffers)."""
    if len(frame) < 16:
        return False
    size, packed = int.from_bytes(frame[:8], "little"), int.from_bytes(frame[8:16], "little")
    return POSES in unzstd.decompress(frame[16 : 16 + packed], max_output_size=size)


async def watch_live(url: str, counts: Counts, stop: asyncio.Event) -> None:
    async with connect(url, max_size=None) as ws:
        received, acked_at = 0, 0.0
        while not stop.is_set():
            try:
                message = await asyncio.wait_for(ws.recv(), 1.0)
            except TimeoutError:
                continue
            received += 1
            if isinstance(message, bytes):
                counts.images += 1
            elif message.endswith('"type": "frame"}'):
                counts.frames += 1
            if time.monotonic() - acked_at >= ACK_EVERY:
                acked_at = time.monotonic()
                await ws.send(json.dumps({"type": "ack", "received": received}))


async def watch_viser(url: str, counts: Counts, stop: asyncio.Event) -> None:
    unzstd = zstandard.ZstdDecompressor()
    async with connect(url, subprotocols=[f"viser-v{viser.__version__}"], max_size=None) as ws:  # type: ignore[list-item]
        while not stop.is_set():
            try:
                message = await asyncio.wait_for(ws.recv(), 1.0)
            except TimeoutError:
                continue
            if isinstance(message, bytes) and has_poses(message, unzstd):
                counts.poses += 1


async def watcher(address: str, counts: Counts, stop: asyncio.Event) -> None:
    try:
        await asyncio.gather(
            watch_live(f"ws://{address}/ws", counts, stop), watch_viser(f"ws://{address}/viser", counts, stop)
        )
    except Exception as exc:
        counts.errors.append(f"{type(exc).__name__}: {exc}")


async def stalled(address: str, stop: asyncio.Event) -> list[str]:
    """Connects like a tab, then never reads: the client library stops reading its socket once its queue
    holds one message, so the server's sends to it back up."""
    notes = []
    sockets: list[ClientConnection] = []
    try:
        sockets.append(await connect(f"ws://{address}/ws", max_size=None, max_queue=1))
        proto = [f"viser-v{viser.__version__}"]
        sockets.append(await connect(f"ws://{address}/viser", subprotocols=proto, max_size=None, max_queue=1))  # type: ignore[list-item]
        await stop.wait()
    except Exception as exc:
        notes.append(f"{type(exc).__name__}: {exc}")
    for ws in sockets:
        notes.append(f"closed by the server: {ws.close_code}" if ws.close_code is not None else "still open")
        ws.transport.abort()
    return notes


def post(base: str, path: str, body: dict[str, Any] | None = None) -> dict[str, Any]:
    request = urllib.request.Request(
        base + path, json.dumps(body or {}).encode(), {"Content-Type": "application/json"}, method="POST"
    )
    reply: dict[str, Any] = json.loads(urllib.request.urlopen(request, timeout=120).read())
    return reply


def get(base: str, path: str) -> dict[str, Any]:
    reply: dict[str, Any] = json.loads(urllib.request.urlopen(base + path, timeout=30).read())
    return reply


async def keep_running(base: str, stop: asyncio.Event) -> int:
    """Run the session; reset and run again whenever an episode ends. The resets."""
    resets = 0
    while not stop.is_set():
        try:
            if not (await asyncio.to_thread(get, base, "/api/session"))["running"]:
                if (await asyncio.to_thread(get, base, "/api/session/frame"))["done"]:
                    await asyncio.to_thread(post, base, "/api/session/reset")
                    resets += 1
                await asyncio.to_thread(post, base, "/api/session/run")
        except OSError as exc:  # a refusal (HTTPError) or the server stopping: try again
            print(f"  (control: {exc})", file=sys.stderr)
        with contextlib.suppress(TimeoutError):
            await asyncio.wait_for(stop.wait(), 1.0)
    return resets


def rates(
    before: list[tuple[int, int, int]], after: list[tuple[int, int, int]], seconds: float
) -> list[list[float]]:
    return [[(a[k] - b[k]) / seconds for k in range(3)] for b, a in zip(before, after, strict=True)]


def spread(values: list[float]) -> str:
    return f"min {min(values):.1f}, median {statistics.median(values):.1f}, max {max(values):.1f}"


async def soak(args: argparse.Namespace, base: str, address: str, pid: int) -> dict[str, Any]:
    out: dict[str, Any] = {}
    stop_run = asyncio.Event()
    runner = asyncio.create_task(keep_running(base, stop_run))
    baseline_seconds = min(60.0, max(10.0, args.seconds / 10))
    await asyncio.sleep(5.0)  # running
    window = CpuWindow(pid)
    await asyncio.sleep(baseline_seconds)
    out["baseline"] = window.cores()

    stop = asyncio.Event()
    counts = [Counts() for _ in range(args.watchers)]
    tasks = [asyncio.create_task(watcher(address, c, stop)) for c in counts]
    await asyncio.sleep(WARM_UP)
    window = CpuWindow(pid)
    rss = [(0.0, rss_mb(pid))]
    t0 = time.monotonic()
    start = [c.snapshot() for c in counts]
    half = args.seconds / 2
    stall_stop = asyncio.Event()
    stall: asyncio.Task[list[str]] | None = None
    middle: list[tuple[int, int, int]] = []
    while (elapsed := time.monotonic() - t0) < args.seconds:
        if stall is None and elapsed >= half:
            middle = [c.snapshot() for c in counts]
            stall = asyncio.create_task(stalled(address, stall_stop))
        await asyncio.sleep(min(SAMPLE, args.seconds - elapsed))
        rss.append((time.monotonic() - t0, rss_mb(pid)))
    end = [c.snapshot() for c in counts]
    out["loaded"] = window.cores()
    out["rss"] = rss
    out["first_half"] = rates(start, middle, half)
    out["second_half"] = rates(middle, end, args.seconds - half)
    out["whole"] = rates(start, end, args.seconds)
    out["errors"] = [e for c in counts for e in c.errors]
    stall_stop.set()
    out["stalled"] = await stall if stall is not None else []

    # SIGTERM with every watcher connected and the session running.
    t_signal = time.monotonic()
    os.kill(pid, signal.SIGTERM)
    out["t_signal"] = t_signal
    exited = asyncio.create_task(asyncio.to_thread(exit_time, pid))
    stop.set()
    stop_run.set()
    await asyncio.gather(*tasks, return_exceptions=True)
    runner.cancel()
    out["episodes"] = await asyncio.gather(runner, return_exceptions=True)
    out["t_exit"] = await exited
    return out


def exit_time(pid: int, limit: float = 60.0) -> float:
    """When the child `pid` exited (it is a zombie until waited for): timed here, not after the watchers'
    and the control loop's own teardown, which took seconds more and was counted as the server's."""
    deadline = time.monotonic() + limit
    while time.monotonic() < deadline:
        try:
            state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
        except OSError:
            break
        if state in ("Z", "X"):
            break
        time.sleep(0.01)
    return time.monotonic()


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--seconds", type=float, default=600.0, help="the soak window (after a 30 s warm-up)")
    ap.add_argument("--watchers", type=int, default=30)
    ap.add_argument("--port", type=int, default=8796)
    args = ap.parse_args()
    address = f"127.0.0.1:{args.port}"
    base = f"http://{address}"
    with tempfile.TemporaryDirectory() as tmp:
        scene = Path(tmp) / "soak-30.yaml"
        scene.write_text(SCENE)
        log = Path(tmp) / "server.log"
        with log.open("wb") as sink:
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
                stdout=sink,
                stderr=subprocess.STDOUT,
            )
            try:
                deadline = time.monotonic() + 300
                while True:
                    if server.poll() is not None or time.monotonic() > deadline:
                        raise SystemExit(f"heapseg serve did not start:\n{log.read_text()}")
                    try:
                        urllib.request.urlopen(base + "/api/config", timeout=2)
                        break
                    except OSError:
                        time.sleep(0.2)
                post(base, "/api/session/speed", {"speed": 1000})
                out = asyncio.run(soak(args, base, address, server.pid))
                server.wait(30)
                stopped = out["t_exit"] - out["t_signal"]
            finally:
                if server.poll() is None:
                    server.kill()
                    server.wait(10)
        text = log.read_text()
        tracebacks = text.count("Traceback")
        raised = sorted(set(_raised(text)))
    report(args, out, stopped, tracebacks)
    for line in raised:  # what the server's log tracebacks ended in (the log itself goes with the folder)
        print(f"    raised: {line}")
    return 0


def _raised(log: str) -> list[str]:
    """The exception line that ends each traceback in `log`."""
    out, inside = [], False
    lines = log.splitlines()
    for i, line in enumerate(lines):
        if line.startswith("Traceback"):
            inside = True
        elif inside and line and not line.startswith((" ", "\t")) and not line.startswith("During handling"):
            out.append(line[:200])
            inside = False
        elif inside and i + 1 == len(lines):
            out.append("(cut off)")
    return out


def report(args: argparse.Namespace, out: dict[str, Any], stopped: float, tracebacks: int) -> None:
    whole = out["whole"]
    baseline, loaded = out["baseline"], out["loaded"]
    rss = out["rss"]
    grown = max(v for _, v in rss) - rss[0][1]
    print(
        f"load_soak: {args.watchers} watchers (/ws + /viser each, no browser) for {args.seconds:.0f} s "
        f"after a {WARM_UP:.0f} s warm-up; 30-object heap at full speed, {out['episodes'][0]} resets"
    )
    for i, (frames, images, pose) in enumerate(whole):
        print(f"  watcher {i + 1:2d}: frames {frames:5.2f}/s  images {images:5.1f}/s  poses {pose:5.1f}/s")
    print(f"  poses per watcher: {spread([r[2] for r in whole])} Hz (target >= 20)")
    print(f"  range images per watcher: {spread([r[1] for r in whole])} Hz")
    print(f"  frames per watcher: {spread([r[0] for r in whole])} Hz")
    extra, serving = loaded[0] - baseline[0], loaded[1] - baseline[1]
    print(
        f"  server CPU: {baseline[0]:.2f} cores running with no watcher (serving threads "
        f"{baseline[1]:.2f}), {loaded[0]:.2f} with {args.watchers} (serving {loaded[1]:.2f}): "
        f"{extra:+.2f} cores extra, serving {serving:+.2f} (target <= 1)"
    )
    samples = ", ".join(f"{v:.0f}" for _, v in rss[:: max(1, len(rss) // 12)])
    print(
        f"  server RSS after warm-up: {rss[0][1]:.0f} MB, at the end {rss[-1][1]:.0f} MB, growth at most "
        f"{grown:+.1f} MB (target < 50); samples (MB): {samples}"
    )
    median = statistics.median
    first, second = out["first_half"], out["second_half"]
    notes = "; ".join(out["stalled"]) or "no note"
    print(
        f"  a client that stops reading joins at half time ({notes}): the others' poses "
        f"{median(r[2] for r in first):.1f} -> {median(r[2] for r in second):.1f} Hz (median), images "
        f"{median(r[1] for r in first):.1f} -> {median(r[1] for r in second):.1f} Hz"
    )
    print(f"  SIGTERM with every watcher connected: stopped in {stopped:.2f} s (target <= 2)")
    errors = out["errors"]
    print(f"  watcher errors: {len(errors)} {errors[:3]}; tracebacks in the server's log: {tracebacks}")


if __name__ == "__main__":
    sys.exit(main())
