// The scene and seed to start from (Reset; choosing a scene loads it), and saving the heap as a scene file.
import { api, ApiError } from "../api";
import { byId } from "../dom";
import type { Frame } from "../generated/messages";
import type { Page, Panel, PanelModule } from "../panel";

const MARKUP = `<span class="sep"></span>
    <label>scene <select id="scene-select"></select></label>
    <label>seed <input id="seed" type="number" value="0" style="width:4em" /></label>
    <button id="btn-reset" title="Start again: this scene and seed">Reset</button>
    <button id="btn-save-scene" title="Save the heap as it is now as a scene file">Save heap…</button>`;

class ScenePanel implements Panel {
  private select: HTMLSelectElement;
  private seed: HTMLInputElement;

  constructor(root: HTMLElement, private page: Page) {
    root.innerHTML = MARKUP;
    this.select = byId<HTMLSelectElement>(root, "scene-select");
    this.seed = byId<HTMLInputElement>(root, "seed");
    const reset = (): Promise<boolean> => page.control("reset", { seed: Number(this.seed.value) || 0, scene: this.select.value || null });
    byId(root, "btn-reset").onclick = () => void reset();
    this.select.onchange = () => void reset();
    byId(root, "btn-save-scene").onclick = () => void this.save();
  }

  start(): void {
    void this.list();
  }

  frame(f: Frame, previous: Frame | null): void {
    if (!previous) this.seed.value = String(f.seed);
    if (document.activeElement !== this.select && [...this.select.options].some((o) => o.value === f.scene)) this.select.value = f.scene;
  }

  private async list(): Promise<void> {
    const items = await api("GET", "/api/scenes");
    this.select.innerHTML = items.map((i) => `<option value="${i.name}">${i.name}${i.shipped ? "" : " (saved)"}</option>`).join("");
    if (this.page.state.frame) this.select.value = this.page.state.frame.scene;
  }

  private async save(): Promise<void> {
    const f = this.page.state.frame;
    const name = window.prompt("Save the heap as scenes/NAME.yaml — name:", `${f?.scene ?? "heap"}-step${f?.step ?? 0}`);
    if (!name) return;
    try {
      await api("POST", "/api/scenes/save", { name });
    } catch (e) {
      if (!(e instanceof ApiError && e.status === 409 && window.confirm(`${e.message}. Overwrite?`))) {
        this.page.say((e as Error).message, true);
        return;
      }
      await api("POST", "/api/scenes/save", { name, overwrite: true });
    }
    this.page.say(`saved scenes/${name}.yaml`);
    await this.list();
  }
}

export default { id: "scene", place: { slot: "bar" }, mount: (root, page) => new ScenePanel(root, page) } satisfies PanelModule;
