// Used by bench/ui_rates.py: open N tabs, wait, signal READY, run the session for D s, report rates.
import { launch } from "./harness.mjs";
import readline from "node:readline";

const [base, nStr, dStr] = process.argv.slice(2);
const n = Number(nStr), seconds = Number(dStr);
const browser = await launch();
const pages = [];
const counters = [];
for (let i = 0; i < n; i++) {
  const page = await browser.newPage({ viewport: { width: 1400, height: 900 } });
  const c = { viser: 0 };
  const cdp = await page.context().newCDPSession(page);
  await cdp.send("Network.enable");
  const viserSockets = new Set();
  cdp.on("Network.webSocketCreated", (e) => { if (e.url.includes("/viser")) viserSockets.add(e.requestId); });
  cdp.on("Network.webSocketFrameReceived", (e) => { if (viserSockets.has(e.requestId)) c.viser += 1; });
  await page.goto(base + "/");
  await page.waitForSelector("#conn.ok");
  await page.frameLocator("#viser").locator("canvas").first().waitFor({ timeout: 30000 });
  pages.push(page);
  counters.push(c);
}
await new Promise((r) => setTimeout(r, 1500));
console.log("READY");
await new Promise((r) => readline.createInterface({ input: process.stdin }).once("line", r));
const start = await Promise.all(pages.map((p) => p.evaluate(() => ({ images: window.heapseg.state.stats.images, frames: window.heapseg.state.stats.frames }))));
const proxied = () => fetch(base + "/api/debug/viewer").then((r) => r.json()).then((j) => j.proxied_frames);
const p0 = await proxied();
const v0 = counters.map((c) => c.viser);
const t0 = Date.now();
await pages[0].evaluate(() => window.heapseg.state.stats.latencies.splice(0));
await new Promise((r) => setTimeout(r, seconds * 1000));
const dt = (Date.now() - t0) / 1000;
const p1 = await proxied();
const end = await Promise.all(pages.map((p) => p.evaluate(() => ({ images: window.heapseg.state.stats.images, frames: window.heapseg.state.stats.frames, lat: window.heapseg.state.stats.latencies.slice() }))));
const lat = end[0].lat.sort((a, b) => a - b);
const q = (p) => lat.length ? lat[Math.min(lat.length - 1, Math.floor(p * lat.length))] * 1000 : NaN;
console.log("DONE " + JSON.stringify({
  seconds: dt,
  pose_hz: counters.map(() => (p1 - p0) / n / dt),
  image_hz: end.map((e, i) => (e.images - start[i].images) / dt),
  frame_hz: end.map((e, i) => (e.frames - start[i].frames) / dt),
  highlight_ms: { median: q(0.5), p95: q(0.95), n: lat.length },
}));
await browser.close();
process.exit(0);
