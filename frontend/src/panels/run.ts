// Run, pause, step (a transition or one primitive) and the speed between transitions.
import "./run.css";
import { byId } from "../dom";
import type { Frame } from "../generated/messages";
import type { Page, Panel, PanelModule } from "../panel";

// Each button is a symbol and a word (the word goes when the bar is narrow: layout.css).
const MARKUP = `<button id="btn-run" title="Run the automaton (Space)">▶<span class="word">Run</span></button>
    <button id="btn-pause" title="Pause after the current step (Space)">❚❚<span class="word">Pause</span></button>
    <button id="btn-step" title="Fire one transition; while an action is held: finish it (→)">⇥<span class="word">Step</span></button>
    <button id="btn-step-primitive" title="Run the action up to the end of its next primitive and hold it there (Shift+→)">▸<span class="word">Step primitive</span></button>
    <label title="0.05× to 100×: the pause between transitions (actions themselves run as fast as they can)"><span class="word2">speed</span>
      <input id="speed" type="range" min="-1.3" max="2" step="0.1" value="0" /><span id="speed-label">1×</span></label>`;

class RunPanel implements Panel {
  private run: HTMLButtonElement;
  private pause: HTMLButtonElement;
  private step: HTMLButtonElement;
  private stepPrimitive: HTMLButtonElement;
  private speedLabel: HTMLElement;

  constructor(root: HTMLElement, page: Page) {
    root.innerHTML = MARKUP;
    this.run = byId<HTMLButtonElement>(root, "btn-run");
    this.pause = byId<HTMLButtonElement>(root, "btn-pause");
    this.step = byId<HTMLButtonElement>(root, "btn-step");
    this.stepPrimitive = byId<HTMLButtonElement>(root, "btn-step-primitive");
    this.speedLabel = byId(root, "speed-label");
    this.run.onclick = () => void page.control("run");
    this.pause.onclick = () => void page.control("pause");
    this.step.onclick = () => void page.control("step");
    this.stepPrimitive.onclick = () => void page.control("step_primitive");
    const speed = byId<HTMLInputElement>(root, "speed");  // log scale: 10^-1.3 (0.05×) to 10^2 (100×)
    speed.onchange = () => void page.control("speed", { speed: Math.max(0.05, Math.round(10 ** Number(speed.value) * 100) / 100) });
  }

  frame(f: Frame): void {
    // Looking back (scrubbed), Step and Run fork from there even when the run is over.
    const over = f.done && f.step >= f.history - 1;
    this.run.disabled = f.running || over;
    this.step.disabled = this.stepPrimitive.disabled = over;
    this.pause.disabled = !f.running;
    this.speedLabel.textContent = `${f.speed >= 10 ? Math.round(f.speed) : Number(f.speed.toPrecision(2))}×`;
  }
}

export default { id: "run", place: { slot: "bar" }, mount: (root, page) => new RunPanel(root, page) } satisfies PanelModule;
