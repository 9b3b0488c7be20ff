// Used by bench/ui_rates.py: open N tabs, signal READY, then on "go" measure for D s and print DONE + JSON.
// RATES_VIEW3D=off opens them with the 3D view switched off (what the other panels get without it).
//
// What is measured, the same way for any version of the page (nothing here reads the page's own counters
// except the range view's painted-image count and the step it shows):
// - poses: batches carrying instance poses that viser's socket worker hands each tab's 3D view;
// - images: range images painted by each tab (window.heapseg.range.frames);
// - highlight: for each transition the server fired, from the server's stamp (frame.fired_at; an older
//   server's frame.server_time) to the end of the first animation frame in which the page shows that step,
//   on the server's clock: the page's clock is corrected by an offset measured with ping/pong on /ws
//   (the sample with the shortest round trip). Frames superseded before they were shown are counted apart.
import { launch } from "./harness.mjs";
import readline from "node:readline";

const [base, nStr, dStr] = process.argv.slice(2);
const view3dOff = process.env.RATES_VIEW3D === "off";
const n = Number(nStr), seconds = Number(dStr);

function probe() {
  if (location.pathname.startsWith("/viser")) {
    // viser's socket lives in a Worker: count the batches it hands the 3D view that carry instance poses.
    window.__poses = 0;
    const NativeWorker = window.Worker;
    const hasPoses = (m) => m && typeof m === "object" && ("batched_positions" in m ||
      Object.values(m).some((v) => v && typeof v === "object" && !ArrayBuffer.isView(v) && "batched_positions" in v));
    window.Worker = class extends NativeWorker {
      constructor(...args) {
        super(...args);
        this.addEventListener("message", (ev) => {
          const d = ev.data;
          if (d && d.type === "message_batch" && d.messages.some(hasPoses)) window.__poses += 1;
        });
      }
    };
    return;
  }
  const hl = { samples: [], arrivals: [], superseded: 0, offset: 0, rtt: Infinity, measuring: false, newest: 0 };
  window.__rates = hl;
  const Native = window.WebSocket;
  class Probed extends Native {
    constructor(url, protocols) {
      super(url, protocols);
      if (!new URL(String(url), location.href).pathname.endsWith("/ws")) return;
      const ping = () => { if (this.readyState === 1) this.send(JSON.stringify({ type: "ping", t: Date.now() / 1000 })); };
      this.addEventListener("open", () => { for (let i = 0; i < 8; i++) setTimeout(ping, 150 * i); setInterval(ping, 2000); });
      this.addEventListener("message", (ev) => {
        if (typeof ev.data !== "string") return;
        const m = JSON.parse(ev.data);
        if (m.type === "pong") {
          const now = Date.now() / 1000, rtt = now - m.t;
          if (typeof m.server_time === "number" && rtt < hl.rtt) { hl.rtt = rtt; hl.offset = m.server_time - (m.t + now) / 2; }
          else if (typeof m.server_time !== "number" && rtt < hl.rtt) hl.rtt = rtt;  // same host: offset 0
        }
        if (m.type !== "frame") return;
        const fired = m.fired_at ?? m.server_time;
        if (!(fired > hl.newest) || (m.fired_at !== undefined && m.fired_at === 0)) return;
        hl.newest = fired;
        if (hl.measuring) hl.arrivals.push(Date.now() / 1000 + hl.offset - fired);
        const step = String(m.step);
        const check = () => requestAnimationFrame(() => setTimeout(() => {
          if (hl.newest !== fired) { if (hl.measuring) hl.superseded += 1; return; }
          if (document.body.dataset.step === step) {
            if (hl.measuring) hl.samples.push(Date.now() / 1000 + hl.offset - fired);
          } else check();
        }, 0));
        check();
      });
    }
  }
  window.WebSocket = Probed;
}

const browser = await launch();
// Each tab in a context of its own: all are visible, as in windows side by side. (Pages of one context are
// tabs of one window, and Chromium throttles all but the front one: 1.5 range images/s behind it.)
const pages = [];
for (let i = 0; i < n; i++) {
  const page = await browser.newPage({ viewport: { width: 1400, height: 900 } });
  await page.addInitScript(probe);
  if (view3dOff) await page.addInitScript(() => localStorage.setItem("heapseg.view3d.on", "off"));
  await page.goto(base + "/");
  await page.waitForSelector("#conn.ok");
  if (!view3dOff) await page.frameLocator("#viser").locator("canvas").first().waitFor({ timeout: 30000 });
  pages.push(page);
}
const poses = () => Promise.all(pages.map((p) => p.frames().find((f) => new URL(f.url()).pathname.startsWith("/viser"))
  ?.evaluate(() => window.__poses ?? 0) ?? 0));
await new Promise((r) => setTimeout(r, 1500));
console.log("READY");
await new Promise((r) => readline.createInterface({ input: process.stdin }).once("line", r));
const images = () => Promise.all(pages.map((p) => p.evaluate(() => window.heapseg.range.frames)));
await Promise.all(pages.map((p) => p.evaluate(() => { window.__rates.measuring = true; })));
const i0 = await images();
const v0 = await poses();
const t0 = Date.now();
await new Promise((r) => setTimeout(r, seconds * 1000));
const dt = (Date.now() - t0) / 1000;
const v1 = await poses();
const i1 = await images();
const hl = await Promise.all(pages.map((p) => p.evaluate(() => {
  window.__rates.measuring = false;
  const { samples, arrivals, superseded, offset, rtt } = window.__rates;
  return { samples, arrivals, superseded, offset, rtt };
})));
const q = (xs, p) => {
  const s = [...xs].sort((a, b) => a - b);
  return s.length ? s[Math.min(s.length - 1, Math.floor(p * s.length))] * 1000 : NaN;
};
const view3d = await pages[0].evaluate(() => document.getElementById("view3d-mode")?.textContent?.trim() || "");
// What each tab's 3D view rendered (frames/s), where its page measures it (an adaptive view does).
const view3dFps = await Promise.all(pages.map((p) => p.frames().find((f) => new URL(f.url()).pathname.startsWith("/viser"))
  ?.evaluate(() => window.__view3d?.fps ?? 0) ?? 0));
console.log("DONE " + JSON.stringify({
  seconds: dt,
  view3d,
  view3d_fps: view3dFps,
  pose_hz: v1.map((v, i) => (v - v0[i]) / dt),
  image_hz: i1.map((v, i) => (v - i0[i]) / dt),
  highlight_ms: hl.map((h) => ({ median: q(h.samples, 0.5), p95: q(h.samples, 0.95), n: h.samples.length,
    arrival_median: q(h.arrivals, 0.5),
    superseded: h.superseded, offset_ms: h.offset * 1000, rtt_ms: h.rtt * 1000 })),
}));
await browser.close();
process.exit(0);
