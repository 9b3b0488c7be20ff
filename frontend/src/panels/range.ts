// The range image on a canvas: depth in Turbo (near = red), region outlines, the selected region striped;
// hovering shows a pixel's depth and region, a click selects the region.
import "./range.css";
import { byId } from "../dom";
import type { Frame, RangeImageMsg } from "../generated/messages";
import type { Page, Panel, PanelModule } from "../panel";
import { turbo } from "../colormap";

/** Turbo as a 1024-entry RGB table (the per-pixel polynomial costs more than the image). */
const LUT_N = 1024;
const LUT = (() => {
  const t = new Uint8Array(LUT_N * 3);
  for (let i = 0; i < LUT_N; i++) t.set(turbo(i / (LUT_N - 1)), i * 3);
  return t;
})();

const MARKUP = `<h2>Range image <span id="range-info" class="muted"></span></h2>
  <div class="canvas-wrap"><canvas id="range" width="320" height="240"></canvas><div id="range-tip" class="tip" hidden></div></div>`;

export class RangePanel implements Panel {
  private canvas: HTMLCanvasElement;
  private tip: HTMLElement;
  private info: HTMLElement;
  private ctx: CanvasRenderingContext2D;
  private img: ImageData | null = null;
  private labels = new Uint16Array(0);
  private w = 0;
  private h = 0;
  private lookStep = -1;
  // Public: the e2e tests and bench/ui_rates.py read them (window.heapseg.range).
  depth = new Uint16Array(0);
  selected = 0;
  /** Images painted. */
  frames = 0;
  lastLive = false;
  step = 0;

  constructor(root: HTMLElement, page: Page) {
    root.innerHTML = MARKUP;
    this.canvas = byId<HTMLCanvasElement>(root, "range");
    this.tip = byId(root, "range-tip");
    this.info = byId(root, "range-info");
    const ctx = this.canvas.getContext("2d");
    if (!ctx) throw new Error("no 2d context");
    this.ctx = ctx;
    this.canvas.addEventListener("mousemove", (e) => this.hover(e));
    this.canvas.addEventListener("mouseleave", () => { this.tip.hidden = true; });
    this.canvas.addEventListener("click", (e) => {
      const p = this.pixel(e);
      if (!p) return;
      const region = this.labels[p.v * this.w + p.u] ?? 0;
      page.select(page.state.frame?.regions.find((x) => x.id === region)?.object_id ?? 0, region);
    });
  }

  frame(f: Frame, previous: Frame | null): void {
    // The timeline went back or was reset: the next Look image may have a lower step.
    if (previous && (f.step < previous.step || f.scene !== previous.scene || f.seed !== previous.seed)) this.lookStep = -1;
  }

  selection(_objectId: number, regionId: number): void {
    this.selected = regionId;
    this.draw();
  }

  /** Paint `msg`; false when it is a live image older than the Look already shown (it arrived late). */
  rangeImage(msg: RangeImageMsg): boolean {
    if (msg.live && msg.step < this.lookStep) return false;
    if (!msg.live) this.lookStep = msg.step;
    this.frames += 1;
    this.lastLive = msg.live;
    this.step = msg.step;
    if (msg.width === 0) {  // no Look yet (a reset): do not leave the previous heap's image up
      this.w = this.h = 0;
      this.depth = new Uint16Array(0);
      this.labels = new Uint16Array(0);
      this.ctx.clearRect(0, 0, this.canvas.width, this.canvas.height);
      this.info.innerHTML = `<span class="pill look">no Look yet</span> <span class="muted">Step or Run to look</span>`;
      return true;
    }
    this.w = msg.width;
    this.h = msg.height;
    this.depth = new Uint16Array(msg.depth.slice().buffer);
    this.labels = new Uint16Array(msg.labels.slice().buffer);
    this.label();
    this.draw();
    return true;
  }

  private label(): void {
    const pill = this.lastLive
      ? `<span class="pill live">LIVE</span> mid-action · outlines from the Look of step ${this.step}`
      : `<span class="pill look">Look of step ${this.step}</span>`;
    this.info.innerHTML = `${pill} <span class="muted">${this.w}×${this.h}</span>`;
  }

  private draw(): void {
    const { w, h, depth, labels } = this;
    if (w === 0) return;
    if (this.canvas.width !== w || this.canvas.height !== h) {
      this.canvas.width = w;
      this.canvas.height = h;
    }
    // Colour the range from the nearest region pixel to the farthest return (the tray walls are ignored).
    let lo = 65535, hi = 0, loAny = 65535;
    for (let i = 0; i < depth.length; i++) {
      const d = depth[i]!;
      if (d > 0) { if (d > hi) hi = d; if (d < loAny) loAny = d; if (labels[i]! > 0 && d < lo) lo = d; }
    }
    if (lo === 65535) lo = Math.max(loAny, hi - 1500);
    const span = Math.max(1, hi - lo);
    if (!this.img || this.img.width !== w || this.img.height !== h) this.img = this.ctx.createImageData(w, h);
    const img = this.img;
    const px = img.data;
    for (let v = 0; v < h; v++) {
      for (let u = 0; u < w; u++) {
        const i = v * w + u;
        const d = depth[i]!;
        const o = i * 4;
        px[o + 3] = 255;
        if (d === 0) { px[o] = px[o + 1] = px[o + 2] = 0; continue; }
        const l = labels[i]!;
        const edge = (u + 1 < w && labels[i + 1] !== l) || (v + 1 < h && labels[i + w] !== l);
        if (edge) { px[o] = px[o + 1] = px[o + 2] = 0; continue; }
        // The selected region is striped white: any tint would match some colour of the map.
        if (this.selected && l === this.selected && (u + v) % 6 < 2) { px[o] = px[o + 1] = px[o + 2] = 255; continue; }
        const k = Math.min(LUT_N - 1, Math.max(0, Math.round(((hi - d) / span) * (LUT_N - 1)))) * 3;
        px[o] = LUT[k]!; px[o + 1] = LUT[k + 1]!; px[o + 2] = LUT[k + 2]!;
      }
    }
    this.ctx.putImageData(img, 0, 0);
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
    this.tip.hidden = false;
    this.tip.textContent = `(${p.u}, ${p.v}) depth ${d ? (d / 10).toFixed(1) + " mm" : "no return"} · region ${r || "–"}`;
    const host = this.canvas.parentElement!.getBoundingClientRect();
    const x = e.clientX - host.left, y = e.clientY - host.top;
    const right = x + 12 + this.tip.offsetWidth > host.width;  // keep the tip inside the panel
    this.tip.style.left = `${right ? x - 12 - this.tip.offsetWidth : x + 12}px`;
    this.tip.style.top = `${y + 12}px`;
  }
}

export default { id: "range", place: { slot: "grid" }, mount: (root, page) => new RangePanel(root, page) } satisfies PanelModule;
