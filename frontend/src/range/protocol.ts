// The messages between the range panel (main thread) and its worker, which decodes and paints the range
// images off the main thread (the 3D view fills that one without a GPU).
import type { IntentShape } from "../generated/messages";
import type { LabelBox } from "./paint";
import type { Scale } from "./scale";

export interface ImageData16 { step: number; width: number; height: number; depth: Uint8Array; labels: Uint8Array; live: boolean }

export type ToWorker =
  | { kind: "canvas"; canvas: OffscreenCanvas }
  /** A range_image message as it came off the websocket (zlib-compressed msgpack). */
  | { kind: "buffer"; buffer: ArrayBuffer }
  /** A decoded image (the tests paint made-up ones). */
  | { kind: "image"; image: ImageData16 }
  | { kind: "selected"; region: number }
  | { kind: "intent"; shapes: IntentShape[] }
  /** The canvas is shown at `cssPerPixel` CSS pixels per image pixel (the intent's labels keep their size). */
  | { kind: "zoom"; cssPerPixel: number }
  /** The painted colours at pixels (u, v), for tests. */
  | { kind: "probe"; id: number; points: [number, number][] }
  /** The image as PNG (export). */
  | { kind: "png"; id: number }
  /** Where the intent's labels were drawn, for tests. */
  | { kind: "labels"; id: number }
  /** The timeline went back or was reset: a Look image of a lower step is expected next. */
  | { kind: "rewind" };

export type FromWorker =
  /** A new image was painted (or refused: `painted` false, a live image older than the Look shown). */
  | { kind: "painted"; painted: boolean; step: number; live: boolean; width: number; height: number;
      scale: Scale | null; depth: Uint16Array; labels: Uint16Array }
  | { kind: "probe"; id: number; rgb: [number, number, number][] }
  | { kind: "png"; id: number; blob: Blob | null }
  | { kind: "labels"; id: number; boxes: LabelBox[]; width: number; height: number }
  | { kind: "error"; message: string };
