// Breakpoints (a change of scene state, states, transitions by the names the strategy file gives them) and
// manual actions on the selected region. A transition of the file is one breakpoint, however many copies
// the loader made of it (`from: "@any"` is one per state): the server catches every copy.
import "./tools.css";
import { byId, esc } from "../dom";
import type { Frame } from "../generated/messages";
import type { Diagram, Page, Panel, PanelModule } from "../panel";

const MARKUP = `<h3>Breakpoints</h3>
  <label><input id="bp-scene" type="checkbox" /> pause when the scene state changes</label>
  <label>pause on entering states <input id="bp-states" placeholder="e.g. unable_to_pick, EMPTY" /></label>
  <fieldset id="bp-transitions"><legend>pause when firing</legend><div id="bp-transition-list" class="muted">no strategy yet</div></fieldset>
  <button id="btn-breakpoints">Set breakpoints</button>
  <h3>Manual action (while paused)</h3>
  <p class="muted">Select a region (range image or digraph), then:</p>
  <button data-manual="pick">Pick region</button>
  <button data-manual="push">Push region</button>
  <button data-manual="shake">Shake tray</button>
  <p id="manual-status" class="status"></p>`;

/** The items of a comma-separated list. */
function items(input: HTMLInputElement): string[] {
  return input.value.split(",").map((s) => s.trim()).filter(Boolean);
}

/** One transition of the strategy file: every copy of it (by index) and where it goes from. */
interface Entry { entry: string; name: string; label: string; line: number | null; indices: number[]; sources: string[] }

function entries(d: Diagram): Entry[] {
  const out = new Map<string, Entry>();
  for (const e of d.edges) {
    const x = out.get(e.entry) ?? { entry: e.entry, name: e.name || e.label, label: e.label, line: e.line, indices: [], sources: [] };
    if (!x.indices.includes(e.transition)) x.indices.push(e.transition);
    if (!x.sources.includes(e.source)) x.sources.push(e.source);
    out.set(e.entry, x);
  }
  return [...out.values()];
}

class ToolsPanel implements Panel {
  private list: HTMLElement;
  private states: HTMLInputElement;
  private sceneChange: HTMLInputElement;
  private entries: Entry[] = [];
  /** The breakpoints last shown, as the frame carries them: a change (from another tab) is shown. */
  private shownKey = "";

  constructor(root: HTMLElement, private page: Page) {
    root.innerHTML = MARKUP;
    this.list = byId(root, "bp-transition-list");
    this.states = byId<HTMLInputElement>(root, "bp-states");
    this.sceneChange = byId<HTMLInputElement>(root, "bp-scene");
    byId(root, "btn-breakpoints").onclick = () => this.set();
    const status = byId(root, "manual-status");
    root.querySelectorAll<HTMLButtonElement>("[data-manual]").forEach((b) => {
      b.onclick = async () => {
        const kind = b.dataset.manual!;
        if (kind !== "shake" && !page.state.selectedRegion) { status.textContent = "select a region first"; return; }
        status.textContent = "";
        await page.control("manual", { kind, region: page.state.selectedRegion });
      };
    });
  }

  diagram(d: Diagram): void {
    this.entries = entries(d);
    const many = (x: Entry): string => x.sources.length > 3 ? `${x.sources.length} states` : x.sources.join(", ");
    this.list.className = "";
    this.list.innerHTML = this.entries.map((x) => `<label title="${esc(x.entry)}${x.line ? `, line ${x.line}` : ""}: ${esc(x.label)}">` +
      `<input type="checkbox" data-entry="${esc(x.entry)}" /> ${esc(x.name)} <span class="muted">— from ${esc(many(x))}</span></label>`).join("");
    const f = this.page.state.frame;
    if (f) this.showTransitions(f.breakpoints.transitions ?? []);
  }

  /** Show the session's breakpoints when they change (set here or in another tab); a frame that repeats
   * them leaves alone what the user is ticking. */
  frame(f: Frame): void {
    const key = JSON.stringify(f.breakpoints);
    if (key === this.shownKey) return;
    this.shownKey = key;
    this.showTransitions(f.breakpoints.transitions ?? []);
    if (document.activeElement !== this.states) this.states.value = (f.breakpoints.states ?? []).join(", ");
    this.sceneChange.checked = (f.breakpoints.scene_change ?? []).length > 0;
  }

  private showTransitions(transitions: readonly string[]): void {
    const on = new Set(transitions.map(Number));
    this.list.querySelectorAll<HTMLInputElement>("input[data-entry]").forEach((box) => {
      const x = this.entries.find((e) => e.entry === box.dataset.entry);
      box.checked = !!x && x.indices.some((i) => on.has(i));
    });
  }

  private set(): void {
    const picked = [...this.list.querySelectorAll<HTMLInputElement>("input[data-entry]:checked")]
      .map((box) => this.entries.find((e) => e.entry === box.dataset.entry)).filter((x): x is Entry => !!x);
    const transitions = picked.map((x) => x.indices[0]!);  // the server catches every copy of the entry
    void this.page.control("breakpoints", { states: items(this.states), transitions, scene_change: this.sceneChange.checked })
      .then((ok) => { if (ok) this.page.say("breakpoints set"); });
  }
}

export default {
  id: "tools", place: { slot: "tab", label: "Breakpoints & manual" }, mount: (root, page) => new ToolsPanel(root, page),
} satisfies PanelModule;
