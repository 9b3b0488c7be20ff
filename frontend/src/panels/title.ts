// The page's name and what the session runs: scene, seed and strategy.
import "./title.css";
import { byId } from "../dom";
import type { Frame } from "../generated/messages";
import type { Panel, PanelModule } from "../panel";

class TitlePanel implements Panel {
  private label: HTMLElement;

  constructor(root: HTMLElement) {
    root.innerHTML = `<strong class="brand">Heapseg</strong>
    <span id="scene-label" class="muted"></span>`;
    this.label = byId(root, "scene-label");
  }

  frame(f: Frame): void {
    this.label.textContent = `${f.scene} · seed ${f.seed} · ${f.strategy}`;
  }
}

export default { id: "title", place: { slot: "bar" }, mount: (root) => new TitlePanel(root) } satisfies PanelModule;
