// Starts `heapseg serve` and headless Chromium (Debian's, through playwright-core) for the e2e tests.
import { spawn } from "node:child_process";
import { mkdirSync } from "node:fs";
import { createServer } from "node:net";
import { dirname, join } from "node:path";
import { fileURLToPath } from "node:url";
import { chromium } from "playwright-core";

export const ROOT = join(dirname(fileURLToPath(import.meta.url)), "..", "..");
export const ARTIFACTS = join(ROOT, "artifacts");
export const CHROMIUM_ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
  "--disable-component-update", "--disable-sync", "--no-first-run"];

/** A TCP port nobody listens on now (the OS picks it). */
function freePort() {
  return new Promise((resolve, reject) => {
    const probe = createServer().once("error", reject).listen(0, "127.0.0.1", () => {
      const { port } = probe.address();
      probe.close(() => resolve(port));
    });
  });
}

/** `heapseg serve` on `port` (0: a free one). Several trees' suites run on one machine: a port that already
 * answers is refused, else the tests would drive another tree's server and page. */
export async function startServer(port = 0, scene = "scenes/overlapped.yaml", extra = []) {
  port ||= await freePort();
  if (await fetch(`http://127.0.0.1:${port}/api/config`).then(() => true, () => false)) {
    throw new Error(`port ${port} already answers (another heapseg serve?): choose another with E2E_PORT / E2E_TOKEN_PORT`);
  }
  const proc = spawn(join(ROOT, ".venv", "bin", "heapseg"),
    ["serve", "--port", String(port), "--scene", scene, "--strategy", "strategies/strategy-1.yaml", ...extra],
    { cwd: ROOT, stdio: ["ignore", "pipe", "pipe"] });
  let log = "";
  proc.stdout.on("data", (d) => { log += d; });
  proc.stderr.on("data", (d) => { log += d; });
  const base = `http://127.0.0.1:${port}`;
  for (let i = 0; i < 200; i++) {
    if (proc.exitCode !== null) break;
    try {
      const r = await fetch(`${base}/api/config`);
      if (r.ok) return { proc, base, log: () => log };
    } catch { /* not up yet */ }
    await new Promise((r) => setTimeout(r, 100));
  }
  proc.kill();
  throw new Error(`heapseg serve did not start:\n${log}`);
}

export async function launch() {
  mkdirSync(ARTIFACTS, { recursive: true });
  return chromium.launch({ executablePath: process.env.CHROMIUM ?? "/usr/bin/chromium", args: CHROMIUM_ARGS });
}

export async function waitFor(fn, timeout = 20000, what = "condition") {
  const t0 = Date.now();
  for (;;) {
    const v = await fn();
    if (v) return v;
    if (Date.now() - t0 > timeout) throw new Error(`timed out waiting for ${what}`);
    await new Promise((r) => setTimeout(r, 50));
  }
}

/** `fn()` once `ok` holds of it, or its last value after `timeout` ms (for the caller's assert to show):
 * for what a busy page draws a frame or a layout later than a fixed wait expects. */
export async function settled(fn, ok, timeout = 5000) {
  const t0 = Date.now();
  for (;;) {
    const v = await fn();
    if (ok(v) || Date.now() - t0 > timeout) return v;
    await new Promise((r) => setTimeout(r, 100));
  }
}

export function shot(page, name) {
  return page.screenshot({ path: join(ARTIFACTS, `${name}.png`) });
}
