// Painting a range image into RGBA: depth through the robust scale in Turbo (near = red), region outlines
// black, the selected region striped white, no return black; the robot's intent drawn over it. Runs in the
// range worker (and anywhere a canvas context is at hand).
import { turbo } from "../colormap";
import type { IntentShape } from "../generated/messages";
import type { Scale } from "./scale";

/** Turbo as a 1024-entry RGB table (the per-pixel polynomial costs more than the image). */
const LUT_N = 1024;
const LUT = (() => {
  const t = new Uint8Array(LUT_N * 3);
  for (let i = 0; i < LUT_N; i++) t.set(turbo(i / (LUT_N - 1)), i * 3);
  return t;
})();

export function colourAt(x: number): [number, number, number] {
  const k = Math.round(Math.min(1, Math.max(0, x)) * (LUT_N - 1)) * 3;
  return [LUT[k]!, LUT[k + 1]!, LUT[k + 2]!];
}

export interface Image { width: number; height: number; depth: Uint16Array; labels: Uint16Array }

export function paint(px: Uint8ClampedArray, img: Image, s: Scale, selected: number): void {
  const { width: w, height: h, depth, labels } = img;
  // The mapping of scale.ts's `position`, inlined: this loop runs over every pixel of every image.
  const span = s.hi - s.lo;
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
      if (selected && l === selected && (u + v) % 6 < 2) { px[o] = px[o + 1] = px[o + 2] = 255; continue; }
      const t = (s.hi - d) / span;
      const k = (t <= 0 ? 0 : t >= 1 ? LUT_N - 1 : Math.round(Math.sqrt(t) * (LUT_N - 1))) * 3;
      px[o] = LUT[k]!; px[o + 1] = LUT[k + 1]!; px[o + 2] = LUT[k + 2]!;
    }
  }
}

const INTENT = "#19d47c";
const REJECTED = "#a8a8a8";

/** CSS pixels the intent's labels read at on the screen, however large the image is shown (the
 * presentation mode asks 12 of every label). */
export const LABEL_CSS_PX = 13;

/** The labels' size in image pixels when the canvas shows `cssPerPixel` CSS pixels per image pixel. */
export function labelPx(cssPerPixel: number): number {
  return cssPerPixel > 0 ? Math.max(6, Math.ceil(LABEL_CSS_PX / cssPerPixel)) : 11;
}

/** A label's box on the image: top-left corner, width and height (image pixels). */
export interface LabelBox { x: number; y: number; w: number; h: number }

const overlaps = (a: LabelBox, b: LabelBox): boolean =>
  a.x < b.x + b.w && b.x < a.x + a.w && a.y < b.y + b.h && b.y < a.y + a.h;

/** Where a `w` x `h` label of the point (u, v) goes on a `width` x `height` image: beside it (right, else
 * left; above, else below), inside the image, and moved down (then up) past the labels already `placed`
 * (with a few shapes at once they stacked on each other; overlapping only when the image has no room). */
export function placeLabel(u: number, v: number, w: number, h: number, width: number, height: number,
  placed: readonly LabelBox[]): LabelBox {
  const x = Math.max(0, Math.min(u + 8 + w > width ? u - 8 - w : u + 8, width - w));
  const y0 = Math.max(0, Math.min(v - 6 - h >= 0 ? v - 6 - h : v + 6, height - h));
  const free = (y: number): boolean => !placed.some((b) => overlaps(b, { x, y, w, h }));
  for (let y = y0; y + h <= height; y += 1) if (free(y)) return { x, y, w, h };
  for (let y = y0; y >= 0; y -= 1) if (free(y)) return { x, y, w, h };
  return { x, y: y0, w, h };
}

/** The robot's intent over the image: points as rings, paths as arrows, polygons outlined, with labels
 * `fontPx` image pixels high; returns where the labels went. */
export function drawIntent(g: OffscreenCanvasRenderingContext2D | CanvasRenderingContext2D, shapes: readonly IntentShape[],
  fontPx = 11): LabelBox[] {
  const placed: LabelBox[] = [];
  g.save();
  g.lineWidth = 2;
  g.strokeStyle = INTENT;
  g.fillStyle = INTENT;
  g.font = `bold ${fontPx}px sans-serif`;
  for (const s of shapes) {
    const p = s.pixels;
    if (!p.length) continue;
    // A planner's rejected candidate: grey and dashed, beside the chosen plan in green.
    const colour = s.chosen ? INTENT : REJECTED;
    g.strokeStyle = colour;
    g.fillStyle = colour;
    g.setLineDash(s.chosen ? [] : [4, 3]);
    g.beginPath();
    if (s.kind === "point" || s.kind === "points") {
      for (const [u, v] of p) { g.moveTo(u! + 5, v!); g.arc(u!, v!, 5, 0, Math.PI * 2); }
      g.stroke();
    } else {
      g.moveTo(p[0]![0]!, p[0]![1]!);
      for (const q of p.slice(1)) g.lineTo(q[0]!, q[1]!);
      if (s.kind === "polygon") g.closePath();
      g.stroke();
      if (s.kind === "path" && p.length >= 2) arrowHead(g, p[p.length - 2]!, p[p.length - 1]!);
    }
    // The label beside the first point.
    if (!s.label) continue;
    const [u, v] = p[0]!;
    const box = placeLabel(u!, v!, g.measureText(s.label).width, fontPx + 2, g.canvas.width, g.canvas.height, placed);
    placed.push(box);
    g.lineWidth = 3;
    g.setLineDash([]);
    g.textBaseline = "top";
    g.strokeStyle = "#000a";
    g.strokeText(s.label, box.x, box.y + 1);
    g.fillText(s.label, box.x, box.y + 1);
    g.lineWidth = 2;
  }
  g.restore();
  return placed;
}

function arrowHead(g: OffscreenCanvasRenderingContext2D | CanvasRenderingContext2D, a: number[], b: number[]): void {
  const ang = Math.atan2(b[1]! - a[1]!, b[0]! - a[0]!);
  g.beginPath();
  g.moveTo(b[0]!, b[1]!);
  g.lineTo(b[0]! - 8 * Math.cos(ang - 0.4), b[1]! - 8 * Math.sin(ang - 0.4));
  g.lineTo(b[0]! - 8 * Math.cos(ang + 0.4), b[1]! - 8 * Math.sin(ang + 0.4));
  g.closePath();
  g.fill();
}
