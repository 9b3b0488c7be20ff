// The timeline: every step so far, scrubbed to look back (Step or Run then forks there), and what an
// action held mid-way is doing.
import "./timeline.css";
import { byId } from "../dom";
import type { Frame } from "../generated/messages";
import type { Page, Panel, PanelModule } from "../panel";

const MARKUP = `<label for="timeline">timeline</label>
    <input id="timeline" type="range" min="0" max="0" value="0" />
    <span id="timeline-label">step 0 / 0</span>
    <span id="held"></span>`;

class TimelinePanel implements Panel {
  private slider: HTMLInputElement;
  private label: HTMLElement;
  private held: HTMLElement;
  /** While dragging, frames do not move the slider under the pointer. */
  private scrubbing = false;
  private seeking = false;
  private wanted = -1;

  constructor(root: HTMLElement, private page: Page) {
    root.innerHTML = MARKUP;
    this.slider = byId<HTMLInputElement>(root, "timeline");
    this.label = byId(root, "timeline-label");
    this.held = byId(root, "held");
    this.slider.oninput = () => { this.scrubbing = true; this.seek(Number(this.slider.value)); };
    this.slider.onchange = () => { this.scrubbing = false; this.seek(Number(this.slider.value)); };
  }

  /** Seeks while dragging: at most one in flight, the newest position wins. */
  private seek(step: number): void {
    this.wanted = step;
    void this.next();
  }

  private async next(): Promise<void> {
    if (this.seeking || this.wanted < 0) return;
    const step = this.wanted;
    this.wanted = -1;
    this.seeking = true;
    try { await this.page.control("seek", { step }); } finally { this.seeking = false; }
    if (this.wanted >= 0) void this.next();
  }

  frame(f: Frame): void {
    this.slider.max = String(f.history - 1);
    if (!this.scrubbing) this.slider.value = String(f.step);
    const past = f.step < f.history - 1;
    this.label.textContent = `step ${f.step} / ${f.history - 1}${f.running ? " · running" : f.held ? " · held mid-action"
      : f.done && !past ? " · the run is over: Reset, or scrub back and fork" : past ? " · looking back: Step or Run forks here" : ""}`;
    this.held.textContent = f.held ? `Held inside ${f.held.action}: state ${f.held.state}, primitive ${f.held.primitive} → ${f.held.result}` +
      " — Step primitive: the next one · Step: finish the action · Run: go on · anything else abandons it" : "";
  }
}

export default { id: "timeline", place: { slot: "footer" }, mount: (root, page) => new TimelinePanel(root, page) } satisfies PanelModule;
