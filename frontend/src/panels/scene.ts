// The scene and seed to start from (Reset; choosing a scene loads it), and saving the heap as a scene file.
import "./scene.css";
import { api, type SavedScene } from "../api";
import { byId } from "../dom";
import { nameProblem, saveWithConfirm } from "../files";
import type { Frame } from "../generated/messages";
import type { Page, Panel, PanelModule } from "../panel";

const MARKUP = `<span class="sep"></span>
    <label title="The scene to start from (choosing one resets)"><span class="word2">scene</span> <select id="scene-select"></select></label>
    <label id="seed-label" title="The heap's random seed (Reset starts with it)"><span class="word2">seed</span> <input id="seed" type="number" value="0" /></label>
    <button id="btn-reset" title="Start again: this scene and seed (Backspace)">↺<span class="word2">Reset</span></button>
    <button id="btn-save-scene" title="Save the heap as it is now as a scene file">⤓<span class="word2">Save heap…</span></button>`;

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
    byId(root, "btn-save-scene").onclick = () => void this.save().catch((e: Error) => page.say(e.message, true));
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
    if (name === null || name === "") return;
    const problem = nameProblem(name, "scenes");
    if (problem) { this.page.say(problem, true); return; }
    const saved = await saveWithConfirm<SavedScene>("/api/scenes/save", { name });
    if (!saved.ok) { this.page.say(saved.error, true); return; }
    this.page.say(`saved scenes/${saved.reply.file}`);
    await this.list();  // a failure here is said by the click's catch
  }
}

export default { id: "scene", place: { slot: "bar" }, mount: (root, page) => new ScenePanel(root, page) } satisfies PanelModule;
