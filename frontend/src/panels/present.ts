// The presentation controls in the header: presentation mode (every text and graph label scaled up, the
// scale to choose) and full screen. A panel is maximised from its own corner (layout.ts).
import "./present.css";
import { byId } from "../dom";
import type { Page, Panel, PanelModule } from "../panel";
import { SCALES, onViewChange, presenting, restoreView, scale, setPresenting, toggleFullscreen } from "../presentation";

class PresentPanel implements Panel {
  private toggle: HTMLButtonElement;
  private scales: HTMLSelectElement;

  constructor(root: HTMLElement, page: Page) {
    root.innerHTML = `<span class="sep"></span>
      <button id="btn-present" aria-pressed="false" title="Presentation mode: larger text and labels, to project (P)">▣<span class="word2">Present</span></button>
      <select id="font-scale" title="How much larger the presentation mode makes text and labels">
        ${SCALES.map((s) => `<option value="${s}">${Math.round(s * 100)}%</option>`).join("")}</select>
      <button id="btn-fullscreen" title="Full screen (F)">⬚<span class="word2">Full screen</span></button>`;
    this.toggle = byId<HTMLButtonElement>(root, "btn-present");
    this.scales = byId<HTMLSelectElement>(root, "font-scale");
    this.toggle.onclick = () => setPresenting(!presenting());
    this.scales.onchange = () => setPresenting(true, Number(this.scales.value));
    byId(root, "btn-fullscreen").onclick = () => void toggleFullscreen().catch((e: Error) => page.say(`full screen: ${e.message}`, true));
    onViewChange(() => this.render());
    restoreView();
  }

  start(): void {
    this.render();
  }

  private render(): void {
    this.toggle.setAttribute("aria-pressed", String(presenting()));
    this.toggle.classList.toggle("on", presenting());
    this.scales.hidden = !presenting();
    this.scales.value = String(scale());
  }
}

export default { id: "present", place: { slot: "bar" }, mount: (root, page) => new PresentPanel(root, page) } satisfies PanelModule;
