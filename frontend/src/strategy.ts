// The session's strategy as panels share it: which one runs, which waits for the next Look, applying one.
import { api, ApiError, type ValidationReport } from "./api";
import type { DiagramMsg } from "./generated/messages";

/** `strategies/strategy-2.yaml` -> `strategy-2` (a file name without its folder and `.yaml`). */
export function stemOf(path: string): string {
  return path.split("/").pop()!.replace(/\.yaml$/, "");
}

/** What the session runs and what it will run: the header and the editor both say it. */
export interface Running {
  /** The running strategy's `name:`. */
  name: string;
  /** Its file's stem (`strategy-2`), the name it was applied as. */
  file: string;
  text: string;
  /** Whether `text` is the file's as it is on disk (false: an edit applied, not saved). */
  saved: boolean;
  /** The strategy applied to take over at the next Look ('' none). */
  pending: string;
  pendingText: string;
}

export function running(m: DiagramMsg): Running {
  return { name: String(m.diagram.name ?? ""), file: stemOf(m.path || String(m.diagram.name ?? "")), text: m.text,
    saved: m.saved, pending: m.pending, pendingText: m.pending_text };
}

export type Outcome = { ok: true; applied: string } | { ok: false; message: string; report?: ValidationReport };

/** Apply `text` (named `name`: errors and the session call it strategies/NAME.yaml) to the session. */
export async function applyText(text: string, name: string): Promise<Outcome> {
  try {
    const r = await api("POST", "/api/strategies/apply", { text, name });
    return { ok: true, applied: r.applied ?? "the session switches to it at the next Look" };
  } catch (e) {
    if (e instanceof ApiError && e.status === 422) return { ok: false, message: "not valid", report: e.detail as ValidationReport };
    if (e instanceof ApiError && e.status === 409) return { ok: false, message: `${e.message} — use “Take control”` };
    return { ok: false, message: (e as Error).message };
  }
}
