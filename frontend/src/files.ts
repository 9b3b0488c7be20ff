// Saving files the user names (a heap as a scene, a strategy): the name is checked before anything is sent,
// an existing file is overwritten only when the user confirms, and every failure is said, never thrown.
import { api, ApiError } from "./api";

/** The server's rule for a file name (server/files.py checks it again): a plain name, no folder. */
const NAME = /^[A-Za-z0-9][A-Za-z0-9_.-]{0,63}$/;

/** What is wrong with `name` as the name of a file in `folder`/ ('' when nothing). */
export function nameProblem(name: string, folder: string): string {
  const stem = name.replace(/\.yaml$/, "");
  if (NAME.test(stem) && !stem.includes("..")) return "";
  return `“${name}” cannot name a file in ${folder}/: a name is letters, digits, '-', '_' or '.' (at most 64), ` +
    "starting with a letter or a digit";
}

export type Saved<T> = { ok: true; reply: T } | { ok: false; error: string; detail?: unknown };

/** POST `body` to `path` (a save route); when the file exists, ask to overwrite and post again. */
export async function saveWithConfirm<T>(path: string, body: Record<string, unknown>): Promise<Saved<T>> {
  try {
    return { ok: true, reply: await api<T>("POST", path, body) };
  } catch (e) {
    if (!(e instanceof ApiError && e.status === 409)) return failed(e);
    if (!window.confirm(`${e.message}. Overwrite?`)) return { ok: false, error: "not saved: the file exists" };
  }
  try {
    return { ok: true, reply: await api<T>("POST", path, { ...body, overwrite: true }) };
  } catch (e) {
    return failed(e);
  }
}

function failed(e: unknown): { ok: false; error: string; detail?: unknown } {
  if (e instanceof ApiError) return { ok: false, error: `not saved: ${e.message}`, detail: e.detail };
  return { ok: false, error: `not saved: ${(e as Error).message}` };
}
