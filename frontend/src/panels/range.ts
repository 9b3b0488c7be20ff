// The range image: decoded and painted by a worker (range/worker.ts) into this panel's canvas, so a busy
// main thread (the 3D view without a GPU) never holds it back. Depth in Turbo (near = red) on a robust
// scale shown by a colour bar (range/scale.ts), region outlines, the selected region striped, what the robot
// is doing drawn over it; hovering shows a pixel's depth and region, a click selects the region.
import "./range.css";
import { byId, esc } from "../dom";
import type { Frame, Intent, IntentShape } from "../generated/messages";
import type { Page, Panel, PanelModule } from "../panel";
import { colourAt, labelPx, type LabelBox } from "../range/paint";
import { providePicture } from "../range/picture";
import type { FromWorker, ImageData16, ToWorker } from "../range/protocol";
import { depthAt, type Scale } from "../range/scale";

const MARKUP = `<h2>Range image <span id="range-info" class="muted"></span></h2>
  <div id="range-intent" class="intent muted"></div>
  <div class="canvas-wrap"><canvas id="range" width="320" height="240"></canvas><div id="range-tip" class="tip" hidden></div></div>
  <div class="range-scale"><span class="muted">height above the floor</span>
    <div class="bar-box"><canvas id="range-bar" width="256" height="10"></canvas><div id="range-ticks"></div></div>
    <span id="range-unit" class="muted"></span></div>`;

const TICKS = [0, 0.25, 0.5, 0.75, 1];

export class RangePanel implements Panel {
  private canvas: HTMLCanvasElement;
  private tip: HTMLElement;
  private info: HTMLElement;
  private intentLine: HTMLElement;
  private bar: HTMLCanvasElement;
  private ticks: HTMLElement;
  private unit: HTMLElement;
  private worker: Worker;
  private busy = false;
  private pending: ArrayBuffer | null = null;
  private replies = new Map<number, (m: FromWorker) => void>();
  private nextId = 1;
  private labels: Uint16Array = new Uint16Array(0);
  private w = 0;
  private h = 0;
  private live: Intent | null = null;
  private barScale = "";
  // Public: the e2e tests and bench/ui_rates.py read them (window.heapseg.range).
  depth: Uint16Array = new Uint16Array(0);
  selected = 0;
  /** Images painted. */
  frames = 0;
  lastLive = false;
  step = 0;
  /** The colour scale of the image shown (depth units of 0.1 mm), null before any. */
  scale: Scale | null = null;
  /** The intent drawn over the image (live while an action runs, else the shown step's). */
  intentShapes: IntentShape[] = [];
  private sentZoom = 0;

  constructor(root: HTMLElement, page: Page) {
    root.innerHTML = MARKUP;
    this.canvas = byId<HTMLCanvasElement>(root, "range");
    this.tip = byId(root, "range-tip");
    this.info = byId(root, "range-info");
    this.intentLine = byId(root, "range-intent");
    this.bar = byId<HTMLCanvasElement>(root, "range-bar");
    this.ticks = byId(root, "range-ticks");
    this.unit = byId(root, "range-unit");
    this.worker = new Worker(new URL("../range/worker.ts", import.meta.url), { type: "module" });
    this.worker.onmessage = (ev: MessageEvent<FromWorker>) => this.reply(ev.data);
    const offscreen = this.canvas.transferControlToOffscreen();
    this.send({ kind: "canvas", canvas: offscreen }, [offscreen]);
    providePicture(() => this.png());
    new ResizeObserver(() => this.zoom()).observe(this.canvas);
    this.canvas.addEventListener("mousemove", (e) => this.hover(e));
    this.canvas.addEventListener("mouseleave", () => { this.tip.hidden = true; });
    this.canvas.addEventListener("click", (e) => {
      const p = this.pixel(e);
      if (!p) return;
      const region = this.labels[p.v * this.w + p.u] ?? 0;
      page.select(page.state.frame?.regions.find((x) => x.id === region)?.object_id ?? 0, region);
    });
  }

  /** CSS pixels per image pixel on the screen now (0 before any image). */
  cssPerPixel(): number {
    const r = this.canvas.getBoundingClientRect();
    return this.w && this.h ? Math.min(r.width / this.w, r.height / this.h) : 0;
  }

  /** The intent labels' height on the screen, CSS pixels (the e2e tests read it). */
  intentLabelCss(): number {
    const z = this.cssPerPixel();
    return labelPx(z) * z;
  }

  /** The worker draws the intent's labels at a size that reads the same however large the image is shown. */
  private zoom(): void {
    const z = this.cssPerPixel();
    if (z > 0 && Math.abs(z - this.sentZoom) > 1e-3) {
      this.sentZoom = z;
      this.send({ kind: "zoom", cssPerPixel: z });
    }
  }

  frame(f: Frame, previous: Frame | null): void {
    // The timeline went back or was reset: the next Look image may have a lower step.
    if (previous && (f.step < previous.step || f.scene !== previous.scene || f.seed !== previous.seed)) this.send({ kind: "rewind" });
    if (!this.live) this.drawIntent(f.intent, false);
  }

  intent(i: Intent): void {
    this.live = i.action ? i : null;
    if (this.live) this.drawIntent(i, true);
  }

  selection(_objectId: number, regionId: number): void {
    this.selected = regionId;
    this.send({ kind: "selected", region: regionId });
  }

  /** A range_image message straight off the websocket: to the worker when it is free, else kept (newest
   * wins) until it is. */
  rangeBuffer(data: ArrayBuffer): void {
    if (this.busy) { this.pending = data; return; }
    this.busy = true;
    this.send({ kind: "buffer", buffer: data }, [data]);
  }

  /** Paint a decoded image (tests show made-up ones). */
  show(image: ImageData16): void {
    this.busy = true;
    this.send({ kind: "image", image });
  }

  /** The painted colours at pixels (u, v). */
  probe(points: [number, number][]): Promise<[number, number, number][]> {
    return this.ask({ kind: "probe", id: 0, points }).then((m) => (m.kind === "probe" ? m.rgb : []));
  }

  /** Where the intent's labels were drawn (image pixels), and the image's size. */
  labelBoxes(): Promise<{ boxes: LabelBox[]; width: number; height: number }> {
    return this.ask({ kind: "labels", id: 0 })
      .then((m) => (m.kind === "labels" ? m : { boxes: [], width: 0, height: 0 }));
  }

  /** The image as shown, as PNG (null before any). */
  png(): Promise<Blob | null> {
    return this.ask({ kind: "png", id: 0 }).then((m) => (m.kind === "png" ? m.blob : null));
  }

  private ask(m: Extract<ToWorker, { id: number }>): Promise<FromWorker> {
    const id = this.nextId++;
    return new Promise((resolve) => { this.replies.set(id, resolve); this.send({ ...m, id }); });
  }

  private send(m: ToWorker, transfer: Transferable[] = []): void {
    this.worker.postMessage(m, transfer);
  }

  private reply(m: FromWorker): void {
    if (m.kind === "probe" || m.kind === "png" || m.kind === "labels") {
      this.replies.get(m.id)?.(m);
      this.replies.delete(m.id);
      return;
    }
    if (m.kind === "error") { console.error("range worker:", m.message); this.idle(); return; }
    if (m.painted) {
      this.frames += 1;
      this.lastLive = m.live;
      this.step = m.step;
      this.w = m.width;
      this.h = m.height;
      this.depth = m.depth;
      this.labels = m.labels;
      this.scale = m.scale;
      this.label();
      this.colourBar();
      this.zoom();
    }
    this.idle();
  }

  private idle(): void {
    this.busy = false;
    const next = this.pending;
    this.pending = null;
    if (next) this.rangeBuffer(next);
  }

  private drawIntent(i: Intent | null | undefined, live: boolean): void {
    this.intentShapes = i?.shapes ?? [];
    this.send({ kind: "intent", shapes: this.intentShapes });
    if (!i || !i.action) { this.intentLine.textContent = ""; return; }
    const target = i.target_region ? ` region ${i.target_region}` : "";
    const dir = i.direction ? ` towards (${i.direction.map((v) => v.toFixed(2)).join(", ")})` : "";
    const notes = i.notes.length ? ` · ${i.notes.join("; ")}` : "";
    const what = i.action === "look" ? "look (the arm parks out of view)" : i.action;
    this.intentLine.innerHTML = `<b>${live ? "now" : `step ${i.step}`}:</b> ${esc(what)}${i.tool ? ` with ${esc(i.tool)}` : ""}` +
      `${esc(target)}${esc(dir)}<span class="notes">${esc(notes)}</span>`;
  }

  private label(): void {
    if (this.w === 0) {
      this.info.innerHTML = `<span class="pill look">no Look yet</span> <span class="muted">Step or Run to look</span>`;
      return;
    }
    const pill = this.lastLive
      ? `<span class="pill live">LIVE</span> mid-action · outlines from the Look of step ${this.step}`
      : `<span class="pill look">Look of step ${this.step}</span>`;
    this.info.innerHTML = `${pill} <span class="muted">${this.w}×${this.h}</span>`;
  }

  /** The colour bar: far (the tray floor) to near, ticked in millimetres above the floor. */
  private colourBar(): void {
    const s = this.scale;
    const key = s ? `${s.lo}:${s.hi}` : "";
    if (key === this.barScale) return;
    this.barScale = key;
    const g = this.bar.getContext("2d")!;
    g.clearRect(0, 0, this.bar.width, this.bar.height);
    if (!s) { this.ticks.textContent = this.unit.textContent = ""; return; }
    for (let x = 0; x < this.bar.width; x++) {
      const [r, gg, b] = colourAt(x / (this.bar.width - 1));
      g.fillStyle = `rgb(${r},${gg},${b})`;
      g.fillRect(x, 0, 1, this.bar.height);
    }
    this.ticks.innerHTML = TICKS.map((x) => `<span style="left:${x * 100}%">${((s.hi - depthAt(x, s)) / 10).toFixed(0)}</span>`).join("");
    this.unit.textContent = `mm (floor ${(s.hi / 10).toFixed(0)} mm from the sensor)`;
  }

  private pixel(e: MouseEvent): { u: number; v: number } | null {
    if (this.w === 0) return null;
    const rect = this.canvas.getBoundingClientRect();
    const scale = Math.min(rect.width / this.w, rect.height / this.h);
    const ox = (rect.width - this.w * scale) / 2, oy = (rect.height - this.h * scale) / 2;
    const u = Math.floor((e.clientX - rect.left - ox) / scale), v = Math.floor((e.clientY - rect.top - oy) / scale);
    return u >= 0 && v >= 0 && u < this.w && v < this.h ? { u, v } : null;
  }

  private hover(e: MouseEvent): void {
    const p = this.pixel(e);
    if (!p) { this.tip.hidden = true; return; }
    const i = p.v * this.w + p.u;
    const d = this.depth[i]!;
    const r = this.labels[i]!;
    const above = d && this.scale ? ` · ${((this.scale.hi - d) / 10).toFixed(1)} mm above the floor` : "";
    this.tip.hidden = false;
    this.tip.textContent = `(${p.u}, ${p.v}) depth ${d ? (d / 10).toFixed(1) + " mm" : "no return"}${above} · region ${r || "–"}`;
    const host = this.canvas.parentElement!.getBoundingClientRect();
    const x = e.clientX - host.left, y = e.clientY - host.top;
    const right = x + 12 + this.tip.offsetWidth > host.width;  // keep the tip inside the panel
    this.tip.style.left = `${right ? x - 12 - this.tip.offsetWidth : x + 12}px`;
    this.tip.style.top = `${y + 12}px`;
  }
}

export default { id: "range", place: { slot: "grid" }, mount: (root, page) => new RangePanel(root, page) } satisfies PanelModule;
