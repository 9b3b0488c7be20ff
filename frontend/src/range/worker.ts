// The range image's worker: inflates and decodes each range_image message (zlib-compressed msgpack: the
// server compresses it once for every tab, the websocket does not) and paints it into the panel's
// canvas, transferred here as an OffscreenCanvas, so neither waits on the page's main thread. It answers
// each image with its scale and pixels (the panel's hover and click read them).
import { decode } from "@msgpack/msgpack";
import type { IntentShape } from "../generated/messages";
import { drawIntent, labelPx, paint, type Image, type LabelBox } from "./paint";
import type { FromWorker, ImageData16, ToWorker } from "./protocol";
import { scaleOf, type Scale } from "./scale";

let canvas: OffscreenCanvas | null = null;
let g: OffscreenCanvasRenderingContext2D | null = null;
let image: Image | null = null;
let scale: Scale | null = null;
let selected = 0;
let intent: IntentShape[] = [];
let fontPx = 11;
let labelled: LabelBox[] = [];
let lookStep = -1;
let rgba: ImageData | null = null;

const post = (m: FromWorker, transfer: Transferable[] = []): void => (self as unknown as Worker).postMessage(m, transfer);

function u16(b: Uint8Array): Uint16Array {
  // Copy when not aligned (msgpack's bytes may start at any offset).
  return b.byteOffset % 2 === 0 ? new Uint16Array(b.buffer, b.byteOffset, b.byteLength / 2) : new Uint16Array(b.slice().buffer);
}

function show(m: ImageData16): void {
  if (m.live && m.step < lookStep) {
    post({ kind: "painted", painted: false, step: m.step, live: m.live, width: 0, height: 0, scale: null,
      depth: new Uint16Array(0), labels: new Uint16Array(0) });
    return;
  }
  if (!m.live) lookStep = m.step;
  image = m.width ? { width: m.width, height: m.height, depth: u16(m.depth), labels: u16(m.labels) } : null;
  scale = image ? scaleOf(image.depth, image.labels) : null;
  draw();
  const depth = image ? image.depth.slice() : new Uint16Array(0), labels = image ? image.labels.slice() : new Uint16Array(0);
  post({ kind: "painted", painted: true, step: m.step, live: m.live, width: m.width, height: m.height, scale, depth, labels },
    [depth.buffer, labels.buffer]);
}

function draw(): void {
  if (!canvas || !g) return;
  labelled = [];
  if (!image || !scale) {
    g.clearRect(0, 0, canvas.width, canvas.height);
    return;
  }
  if (canvas.width !== image.width || canvas.height !== image.height) {
    canvas.width = image.width;
    canvas.height = image.height;
  }
  if (!rgba || rgba.width !== image.width || rgba.height !== image.height) rgba = new ImageData(image.width, image.height);
  paint(rgba.data, image, scale, selected);
  g.putImageData(rgba, 0, 0);
  if (intent.length) labelled = drawIntent(g, intent, fontPx);
}

function probe(points: [number, number][]): [number, number, number][] {
  if (!g || !canvas) return points.map(() => [0, 0, 0]);
  const px = g.getImageData(0, 0, canvas.width, canvas.height).data;
  return points.map(([u, v]) => {
    const o = (v * canvas!.width + u) * 4;
    return [px[o]!, px[o + 1]!, px[o + 2]!];
  });
}

/** A binary message's msgpack bytes: it travels zlib-compressed (RFC 1950, DecompressionStream's "deflate"). */
async function inflate(buffer: ArrayBuffer): Promise<Uint8Array> {
  const stream = new Blob([buffer]).stream().pipeThrough(new DecompressionStream("deflate"));
  return new Uint8Array(await new Response(stream).arrayBuffer());
}

async function handle(m: ToWorker): Promise<void> {
  try {
    switch (m.kind) {
      case "canvas": canvas = m.canvas; g = canvas.getContext("2d"); break;
      case "buffer": show(decode(await inflate(m.buffer)) as ImageData16); break;
      case "image": show(m.image); break;
      case "selected": selected = m.region; draw(); break;
      case "intent": intent = m.shapes; draw(); break;
      case "zoom": { const px = labelPx(m.cssPerPixel); if (px !== fontPx) { fontPx = px; draw(); } break; }
      case "rewind": lookStep = -1; break;
      case "probe": post({ kind: "probe", id: m.id, rgb: probe(m.points) }); break;
      case "labels": post({ kind: "labels", id: m.id, boxes: labelled, width: canvas?.width ?? 0, height: canvas?.height ?? 0 }); break;
      case "png": post({ kind: "png", id: m.id, blob: canvas && image ? await canvas.convertToBlob({ type: "image/png" }) : null }); break;
    }
  } catch (e) {
    post({ kind: "error", message: String(e) });
  }
}

// One message at a time, in the order they came: an image still inflating must not be overtaken by the
// next one, nor by the selection, intent or rewind that followed it.
let queue: Promise<void> = Promise.resolve();
self.onmessage = (ev: MessageEvent<ToWorker>) => { queue = queue.then(() => handle(ev.data)); };
