// Breakpoints (states, transitions, a change of scene state) and manual actions on the selected region.
import "./tools.css";
import { byId } from "../dom";
import type { Page, Panel, PanelModule } from "../panel";

const MARKUP = `<h3>Breakpoints</h3>
  <label>pause on entering states <input id="bp-states" placeholder="e.g. unable_to_pick, EMPTY" /></label>
  <label>pause when firing transitions <input id="bp-transitions" placeholder="t-numbers, e.g. t5, t7" title="Transition numbers as the automaton panel shows them (t5), or just 5" /></label>
  <label><input id="bp-scene" type="checkbox" /> pause when the scene state changes</label>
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

class ToolsPanel implements Panel {
  constructor(root: HTMLElement, page: Page) {
    root.innerHTML = MARKUP;
    const states = byId<HTMLInputElement>(root, "bp-states"), transitions = byId<HTMLInputElement>(root, "bp-transitions");
    const sceneChange = byId<HTMLInputElement>(root, "bp-scene");
    byId(root, "btn-breakpoints").onclick = () => {
      const numbers = items(transitions).map((t) => t.replace(/^t/i, ""));
      const bad = numbers.filter((t) => !/^\d+$/.test(t));
      if (bad.length) { page.say(`breakpoints: ${bad.join(", ")} is not a transition number (t5 or 5)`, true); return; }
      void page.control("breakpoints", { states: items(states), transitions: numbers.map(Number), scene_change: sceneChange.checked })
        .then((ok) => { if (ok) page.say("breakpoints set"); });
    };
    const status = byId(root, "manual-status");
    root.querySelectorAll<HTMLButtonElement>("[data-manual]").forEach((b) => {
      b.onclick = async () => {
        const kind = b.dataset.manual!;
        if (kind !== "shake" && !page.state.selectedRegion) { status.textContent = "select a region first"; return; }
        await page.control("manual", { kind, region: page.state.selectedRegion });
      };
    });
  }
}

export default {
  id: "tools", place: { slot: "tab", label: "Breakpoints & manual" }, mount: (root, page) => new ToolsPanel(root, page),
} satisfies PanelModule;
