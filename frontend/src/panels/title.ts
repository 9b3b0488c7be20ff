// The page's name and what the session runs: scene, seed, and the strategy, which the switcher changes
// (applied at the next Look; at Reset too). A strategy applied but not running yet is said beside it.
import "./title.css";
import { api } from "../api";
import { byId, esc } from "../dom";
import type { DiagramMsg, Frame } from "../generated/messages";
import type { Diagram, Page, Panel, PanelModule } from "../panel";
import { applyText, running, type Running } from "../strategy";

class TitlePanel implements Panel {
  private label: HTMLElement;
  private switcher: HTMLSelectElement;
  private pending: HTMLElement;
  private files: string[] = [];
  private now: Running | null = null;

  constructor(root: HTMLElement, private page: Page) {
    root.innerHTML = `<strong class="brand">Heapseg</strong>
    <span id="scene-label" class="muted"></span>
    <select id="strategy-switch" title="The strategy the session runs: choose another to apply it (from the next Look; Reset starts with it)"></select>
    <span id="strategy-pending" class="pill pending" hidden></span>`;
    this.label = byId(root, "scene-label");
    this.switcher = byId<HTMLSelectElement>(root, "strategy-switch");
    this.pending = byId(root, "strategy-pending");
    this.switcher.onchange = () => void this.switchTo(this.switcher.value);
  }

  start(): void {
    void api("GET", "/api/strategies").then((items) => {
      this.files = items.map((i) => i.name);
      this.render();
    }).catch((e: Error) => this.page.say(`strategies: ${e.message}`, true));
  }

  frame(f: Frame): void {
    this.label.textContent = `${f.scene} · seed ${f.seed}`;
    this.label.title = `scene ${f.scene}, seed ${f.seed}, strategy ${f.strategy}`;
  }

  diagram(_d: Diagram, m: DiagramMsg): void {
    this.now = running(m);
    this.render();
  }

  private render(): void {
    const now = this.now;
    const names = [...this.files];
    const shown = now ? now.file : "";
    if (shown && !names.includes(shown)) names.push(shown);
    // The running strategy's own option says whether it is its file as on disk or an edit applied.
    const label = (n: string): string => n === shown && now && !now.saved ? `${n} (edited)` : this.files.includes(n) ? n : `${n} (unsaved)`;
    this.switcher.innerHTML = names.map((n) => `<option value="${esc(n)}">${esc(label(n))}</option>`).join("");
    this.switcher.value = shown;
    this.switcher.title = now ? `The session runs ${now.name} (strategies/${now.file}.yaml${now.saved ? "" : ", edited and not saved"}); ` +
      "choose another to apply it (from the next Look; Reset starts with it)" : "";
    this.pending.hidden = !now?.pending;
    if (now?.pending) {
      this.pending.textContent = `next: ${now.pending}`;
      this.pending.title = `${now.pending} was applied: the session runs ${now.name} until the next Look (Reset starts with ${now.pending})`;
    }
  }

  private async switchTo(name: string): Promise<void> {
    try {
      const r = await api<{ text: string }>("GET", `/api/strategies/${encodeURIComponent(name)}`);
      const outcome = await applyText(r.text, name);
      if (outcome.ok) this.page.say(`strategy ${name} applied: ${outcome.applied}`);
      else this.page.say(`strategy ${name}: ${outcome.message}`, true);
    } catch (e) {
      this.page.say(`strategy ${name}: ${(e as Error).message}`, true);
    }
    this.render();  // a refused switch shows what still runs
  }
}

export default { id: "title", place: { slot: "bar" }, mount: (root, page) => new TitlePanel(root, page) } satisfies PanelModule;
