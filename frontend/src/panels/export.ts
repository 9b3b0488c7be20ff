// Export and sharing: the trace as JSONL, the digraph, the automaton and the range image as PNG, the
// moment shown as a scenario file or link (another tab, or a colleague's server, reopens it), and a slow-
// motion replay of the step shown (its physics again, through the live 3D view and charts).
import "./export.css";
import { api, ApiError, type Scenario } from "../api";
import { byId } from "../dom";
import type { Frame } from "../generated/messages";
import type { Page, Panel, PanelModule } from "../panel";
import { rangePicture } from "../range/picture";
import { canvasesPng, download, scenarioLink, scenarioOf } from "../share";

const MARKUP = `<h3>Export</h3>
  <div class="buttons">
    <button id="export-trace" title="Every step up to the one shown, one JSON line each">Trace (JSONL)</button>
    <button id="export-digraph">Digraph (PNG)</button>
    <button id="export-automaton">Automaton (PNG)</button>
    <button id="export-range">Range image (PNG)</button>
  </div>
  <h3>Share this moment</h3>
  <p class="muted">Scene, running strategy, seed and step: opening it resets the session there.</p>
  <div class="buttons">
    <button id="scenario-save">Scenario file</button>
    <button id="scenario-link">Copy link</button>
    <label class="button">Open scenario… <input id="scenario-open" type="file" accept=".json,application/json" hidden /></label>
  </div>
  <input id="scenario-url" readonly placeholder="the link appears here" />
  <h3>Slow motion</h3>
  <div class="buttons">
    <select id="replay-rate" title="Simulated seconds per real second">
      <option value="0.1">×0.1</option><option value="0.25" selected>×0.25</option><option value="0.5">×0.5</option><option value="1">×1</option>
    </select>
    <button id="replay" title="Replay the physics of the step shown (nothing is recorded)">Replay step</button>
  </div>`;

/** A refusal as one line: a scenario's strategy report says its first error and where. */
function reason(e: unknown): string {
  if (e instanceof ApiError && e.detail && typeof e.detail === "object" && "errors" in e.detail) {
    const first = (e.detail as { errors: { where: string; message: string }[] }).errors[0];
    if (first) return `the scenario's strategy: ${first.where}: ${first.message}`;
  }
  return (e as Error).message;
}

class ExportPanel implements Panel {
  private frameShown: Frame | null = null;
  private url: HTMLInputElement;
  /** The last link made (public: the e2e tests read it). */
  link = "";

  constructor(root: HTMLElement, private page: Page) {
    root.innerHTML = MARKUP;
    this.url = byId<HTMLInputElement>(root, "scenario-url");
    const name = (what: string, ext: string): string => {
      const f = this.frameShown;
      return `${f ? `${f.scene}-seed${f.seed}-step${f.step}` : "heapseg"}-${what}.${ext}`;
    };
    const on = (id: string, act: () => Promise<void>): void => {
      byId(root, id).addEventListener("click", () => void act().catch((e: unknown) => page.say(reason(e), true)));
    };
    on("export-trace", async () => {
      const r = await fetch("/api/session/trace.jsonl");
      if (!r.ok) throw new Error(`trace: ${r.status} ${await r.text()}`);
      download(await r.blob(), name("trace", "jsonl"));
    });
    on("export-digraph", () => this.picture("#digraph", name("digraph", "png")));
    on("export-automaton", () => this.picture("#automaton", name("automaton", "png")));
    on("export-range", async () => {
      const blob = await rangePicture();
      if (!blob) throw new Error("no range image yet: step or run to look");
      download(blob, name("range", "png"));
    });
    on("scenario-save", async () => {
      const s = await api("GET", "/api/scenario");
      download(new Blob([JSON.stringify(s, null, 1)], { type: "application/json" }), name("scenario", "json"));
    });
    on("scenario-link", async () => {
      this.link = await scenarioLink(await api("GET", "/api/scenario"));
      this.url.value = this.link;
      this.url.select();
      await navigator.clipboard?.writeText(this.link).catch(() => undefined);
      page.say("Link made (and copied where the browser allows): it reopens this moment.");
    });
    const open = byId<HTMLInputElement>(root, "scenario-open");
    open.addEventListener("change", () => {
      const file = open.files?.[0];
      open.value = "";
      if (!file) return;
      void file.text().then((text) => {
        let data: unknown;
        try { data = JSON.parse(text); } catch (e) { throw new Error(`${file.name} is not JSON: ${(e as Error).message}`); }
        return this.open(data, file.name);
      }).catch((e: unknown) => page.say(reason(e), true));
    });
    on("replay", async () => {
      const rate = Number(byId<HTMLSelectElement>(root, "replay-rate").value);
      page.say(`Replaying step ${this.frameShown?.step ?? ""} at ×${rate}…`);
      if (await page.control("replay", { rate })) page.say(`Replayed step ${this.frameShown?.step ?? ""} at ×${rate}.`);
    });
  }

  /** A link's scenario, if the page was opened with one. */
  start(): void {
    void scenarioOf(location.hash).then((s) => {
      if (s === null) return;
      history.replaceState(null, "", location.pathname + location.search);
      return this.open(s, "the link");
    }).catch((e: unknown) => this.page.say(reason(e), true));
  }

  frame(f: Frame): void {
    this.frameShown = f;
  }

  private async open(data: unknown, from: string): Promise<void> {
    const s = data as Scenario;
    this.page.say(`Opening the scenario from ${from}: ${s.scene_file ?? "?"}, seed ${s.seed ?? "?"}, step ${s.step ?? "?"}…`);
    const frame = await api("POST", "/api/scenario", s);
    this.page.say(`Scenario opened: ${frame.scene}, seed ${frame.seed}, step ${frame.step}.`);
  }

  private async picture(selector: string, file: string): Promise<void> {
    const el = document.querySelector(selector);
    const blob = el ? await canvasesPng(el) : null;
    if (!blob) throw new Error(`nothing drawn in ${selector} yet`);
    download(blob, file);
  }
}

export default { id: "export", place: { slot: "tab", label: "Share" }, mount: (root, page) => new ExportPanel(root, page) } satisfies PanelModule;
