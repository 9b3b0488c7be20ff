// The truth beside the vision: after each Look, where it agrees with the simulation and where not (the
// scene state, objects hidden from the sensor, On-Top-Of edges vision missed or invented). Evaluation
// only: the robot never reads it.
import "./summary.css";
import { api, type TruthEdge, type TruthReport } from "../api";
import { esc } from "../dom";
import type { Frame } from "../generated/messages";
import type { Page, Panel, PanelModule } from "../panel";
import { Refresher } from "../refresh";

const edge = (e: TruthEdge): string =>
  `<li>${esc(e.above)}${e.above_region ? ` (region ${e.above_region})` : ""} on ${esc(e.below)}${e.below_region ? ` (region ${e.below_region})` : ""}</li>`;

class TruthPanel implements Panel {
  private view: Refresher<TruthReport>;
  /** The report shown (public: the e2e tests read it). */
  report: TruthReport | null = null;

  constructor(private root: HTMLElement, page: Page) {
    root.innerHTML = `<div id="truth" class="facts"><p class="muted">no Look yet</p></div>`;
    this.view = new Refresher(root, () => api("GET", "/api/session/truth"), (r) => this.draw(r),
      (e) => page.say(`truth: ${e.message}`, true));
  }

  frame(f: Frame): void {
    if (!f.held) this.view.changed(`${f.scene}:${f.seed}:${f.step}:${f.history}`);
  }

  shown(): void {
    this.view.shown();
  }

  private draw(r: TruthReport): void {
    this.report = r;
    const box = this.root.querySelector<HTMLElement>("#truth")!;
    box.dataset.agrees = String(r.agrees && !r.missed.length && !r.invented.length);
    if (!r.looked) { box.innerHTML = `<p class="muted">${esc(r.note)}</p>`; return; }
    const list = (title: string, items: string[], cls: string): string =>
      items.length ? `<h3 class="${cls}">${title}</h3><ul class="${cls}">${items.join("")}</ul>` : "";
    box.innerHTML = `<p class="verdict ${r.agrees ? "ok" : "wrong"}">${r.agrees ? "Vision agrees with the truth on the scene state" : "Vision is wrong"}:
        vision <b>${esc(r.vision_state)}</b>, truth <b>${esc(r.truth_state)}</b> (Look of step ${r.step})</p>
      ${list("Hidden from the sensor (only contact can find them)", r.hidden.map((h) => `<li>${esc(h)}</li>`), "hidden")}
      ${list("Edges vision could not see", r.unseen_edges.map(edge), "unseen")}
      ${list("Edges vision missed", r.missed.map(edge), "missed")}
      ${list("Edges vision invented", r.invented.map(edge), "invented")}
      ${list("What each region shows", Object.entries(r.regions).map(([id, name]) => `<li>region ${esc(id)}: ${esc(name)}</li>`), "regions")}
      <p class="muted">${esc(r.note)}. Simulation truth, for evaluation: the robot never reads it.</p>`;
  }
}

export default { id: "truth", place: { slot: "tab", label: "Truth" }, mount: (root, page) => new TruthPanel(root, page) } satisfies PanelModule;
