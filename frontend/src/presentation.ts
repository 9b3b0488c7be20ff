// How the page is shown, for one user at a desk or a lecture hall: the presentation mode (every text and
// graph label scaled up), one panel maximised over the grid, full screen. Panels read the label floor here
// and listen for changes (`onViewChange`); the presentation panel and the keyboard switch them.

const KEY = "heapseg.presentation";
export const SCALES = [1.25, 1.5, 1.75, 2] as const;
/** CSS px the graphs' labels render at, at least: normal mode, and presentation at scale 1. Text in the
 * panels is at least 0.85 rem (11 px normal; at the smallest presentation scale, 13.8 px). */
const LABEL_FLOOR = { normal: 10.5, presenting: 12.5 };

interface View { presenting: boolean; scale: number }

function saved(): View {
  try {
    const v = JSON.parse(localStorage.getItem(KEY) ?? "{}") as Partial<View>;
    const scale = SCALES.find((s) => s === v.scale) ?? SCALES[0];
    return { presenting: v.presenting === true, scale };
  } catch {
    return { presenting: false, scale: SCALES[0] };
  }
}

let view = saved();
const listeners = new Set<() => void>();

function apply(): void {
  const root = document.documentElement;
  root.style.setProperty("--font-scale", String(view.presenting ? view.scale : 1));
  document.body.dataset.presenting = String(view.presenting);
  localStorage.setItem(KEY, JSON.stringify(view));
  for (const cb of listeners) cb();
}

/** Show the page as it was last shown (presentation mode and scale survive a reload). */
export function restoreView(): void {
  apply();
}

export function presenting(): boolean {
  return view.presenting;
}

export function scale(): number {
  return view.scale;
}

/** The page's text scale now (1 outside the presentation mode). */
export function fontScale(): number {
  return view.presenting ? view.scale : 1;
}

/** CSS px a graph's labels must render at, at least (font size x the graph's zoom). */
export function labelFloor(): number {
  return view.presenting ? LABEL_FLOOR.presenting * view.scale / SCALES[0] : LABEL_FLOOR.normal;
}

export function setPresenting(on: boolean, newScale: number = view.scale): void {
  view = { presenting: on, scale: SCALES.find((s) => s === newScale) ?? view.scale };
  apply();
}

/** Call `cb` after the mode, the scale or the maximised panel changed (graphs refit their labels). */
export function onViewChange(cb: () => void): void {
  listeners.add(cb);
}

/** The id of the maximised grid panel (`panel-<id>`), or null. */
export function maximised(): string | null {
  return document.getElementById("grid")?.dataset.maximised ?? null;
}

/** Maximise the grid panel `id` over the whole grid (null: back to the grid). */
export function maximise(id: string | null): void {
  const grid = document.getElementById("grid");
  if (!grid) return;
  if (id === null) delete grid.dataset.maximised;
  else grid.dataset.maximised = id;
  for (const section of grid.querySelectorAll<HTMLElement>(":scope > section.panel")) {
    const on = section.id === `panel-${id}`;
    section.classList.toggle("maximised", on);
    const button = section.querySelector<HTMLButtonElement>(":scope > button.maximise");
    if (button) {
      button.textContent = on ? "✕" : "⤢";
      button.title = on ? "Back to all panels (Esc or M)" : "Maximise this panel (M)";
    }
  }
  for (const cb of listeners) cb();
}

/** Full screen on or off (the browser may refuse without a user gesture: the promise then rejects). */
export async function toggleFullscreen(): Promise<void> {
  if (document.fullscreenElement) await document.exitFullscreen();
  else await document.documentElement.requestFullscreen();
}
