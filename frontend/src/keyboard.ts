// Keyboard shortcuts, in the MuJoCo viewer's habits: Space runs and pauses, the arrows step and scrub,
// Backspace resets, `?` opens the help. A shortcut presses the button it stands for (so a disabled button
// stays disabled, and the shortcut does exactly what the click does); none fires while typing.
import type { Page } from "./panel";
import { maximise, maximised, presenting, setPresenting, toggleFullscreen } from "./presentation";

export interface Shortcut {
  /** As the help shows it. */
  keys: string;
  what: string;
  /** Whether this shortcut handles `e`. */
  matches(e: KeyboardEvent): boolean;
  run(page: Page): void;
}

function click(id: string): void {
  const b = document.getElementById(id) as HTMLButtonElement | null;
  if (b && !b.disabled) b.click();
}

/** Move the timeline by `delta` steps (no further than its ends); at its end, → steps on instead. */
function scrub(page: Page, delta: number): void {
  const f = page.state.frame;
  if (!f) return;
  const last = f.history - 1;
  if (delta > 0 && f.step >= last) { click("btn-step"); return; }
  const step = Math.min(last, Math.max(0, f.step + delta));
  if (step !== f.step) void page.control("seek", { step });
}

/** The grid panel under the pointer (or holding the focus): `M` maximises it. */
let pointed: string | null = null;
document.addEventListener("pointerover", (e) => {
  const section = (e.target as HTMLElement).closest?.("#grid > section.panel");
  if (section) pointed = section.id.replace(/^panel-/, "");
}, { passive: true });

const key = (k: string, shift = false) => (e: KeyboardEvent): boolean => e.key === k && e.shiftKey === shift;

export const SHORTCUTS: readonly Shortcut[] = [
  { keys: "Space", what: "Run / Pause", matches: key(" "),
    run: (page) => click(page.state.frame?.running ? "btn-pause" : "btn-run") },
  { keys: "→", what: "Step one transition (looking back: the next step of the timeline)", matches: key("ArrowRight"),
    run: (page) => scrub(page, 1) },
  { keys: "Shift + →", what: "Step one primitive (hold the action after it)", matches: key("ArrowRight", true),
    run: () => click("btn-step-primitive") },
  { keys: "←", what: "One step back on the timeline", matches: key("ArrowLeft"), run: (page) => scrub(page, -1) },
  { keys: "Home", what: "The first step of the timeline", matches: key("Home"),
    run: (page) => void page.control("seek", { step: 0 }) },
  { keys: "End", what: "The last step of the timeline", matches: key("End"),
    run: (page) => { const f = page.state.frame; if (f) void page.control("seek", { step: f.history - 1 }); } },
  { keys: "Backspace", what: "Reset (this scene and seed)", matches: key("Backspace"), run: () => click("btn-reset") },
  { keys: "P", what: "Presentation mode on / off (larger text and labels)", matches: (e) => e.key === "p" || e.key === "P",
    run: () => setPresenting(!presenting()) },
  { keys: "M", what: "Maximise the panel under the pointer / back to all panels",
    matches: (e) => e.key === "m" || e.key === "M",
    run: () => maximise(maximised() ? null : pointed ?? "automaton") },
  { keys: "F", what: "Full screen on / off", matches: (e) => e.key === "f" || e.key === "F",
    run: (page) => void toggleFullscreen().catch((err: Error) => page.say(`full screen: ${err.message}`, true)) },
  { keys: "V", what: "3D view on / off (off frees the CPU for the other panels)", matches: (e) => e.key === "v" || e.key === "V",
    run: () => click("btn-view3d-power") },
  { keys: "C", what: "Next camera preset of the 3D view", matches: (e) => e.key === "c" || e.key === "C",
    run: () => {
      const s = document.getElementById("camera-preset") as HTMLSelectElement | null;
      if (!s || s.disabled) return;
      s.selectedIndex = (s.selectedIndex + 1) % s.options.length;
      s.dispatchEvent(new Event("change"));
    } },
  { keys: "?", what: "This help", matches: (e) => e.key === "?", run: () => click("btn-help") },
  { keys: "Esc", what: "Close the help; leave the maximised panel", matches: key("Escape"),
    run: () => {
      const help = document.getElementById("help") as HTMLDialogElement | null;
      if (help?.open) help.close();
      else if (maximised()) maximise(null);
    } },
];

const RANGE_KEYS = new Set(["ArrowLeft", "ArrowRight", "ArrowUp", "ArrowDown", "Home", "End", "PageUp", "PageDown"]);

/** Whether `e` belongs to the control it is typed into: any key in a text field, a select or the strategy
 * editor; Space in a checkbox; the arrows in a slider. */
function typing(e: KeyboardEvent): boolean {
  const t = e.target as HTMLElement | null;
  if (!t) return false;
  if (t.isContentEditable || t.closest(".cm-editor")) return true;
  const tag = t.tagName;
  if (tag === "TEXTAREA" || tag === "SELECT") return true;
  if (tag !== "INPUT") return false;
  const type = (t as HTMLInputElement).type;
  if (type === "checkbox" || type === "radio") return e.key === " ";
  if (type === "range") return RANGE_KEYS.has(e.key);
  return type !== "button" && type !== "submit";
}

/** Listen for the shortcuts on the whole page. */
export function installShortcuts(page: Page): void {
  document.addEventListener("keydown", (e) => {
    if (e.ctrlKey || e.metaKey || e.altKey || typing(e)) return;
    const s = SHORTCUTS.find((x) => x.matches(e));
    if (!s) return;
    // Escape inside an open dialog is the dialog's (it closes itself); the rest would scroll or type.
    if (e.key === "Escape" && (document.getElementById("help") as HTMLDialogElement | null)?.open) return;
    e.preventDefault();
    // A button keeps the focus after a click, and Space would press it again on its own.
    if (document.activeElement instanceof HTMLButtonElement) document.activeElement.blur();
    s.run(page);
  });
}
