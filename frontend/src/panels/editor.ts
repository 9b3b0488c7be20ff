// The strategy editor: CodeMirror (YAML), a form for the parameters, Validate / Apply / Save / Revert.
// It opens the session's strategy with the first frame.
import "./editor.css";
import { basicSetup, EditorView } from "codemirror";
import { yaml } from "@codemirror/lang-yaml";
import { lintGutter, setDiagnostics, type Diagnostic } from "@codemirror/lint";
import { api, ApiError, type StrategyText, type ValidationReport } from "../api";
import { byId, esc } from "../dom";
import type { Frame } from "../generated/messages";
import type { Page, Panel, PanelModule } from "../panel";

type Report = ValidationReport;

const MARKUP = `<div class="row">
    <select id="strategy-select"></select>
    <button id="btn-validate">Validate</button>
    <button id="btn-apply">Apply</button>
    <button id="btn-save-strategy">Save as…</button>
    <button id="btn-revert">Revert</button>
  </div>
  <div id="editor-status" class="status"></div>
  <div id="editor" class="editor"></div>
  <details><summary>Rule parameters</summary><form id="params-form" class="params"></form></details>`;

export class StrategyEditor implements Panel {
  view: EditorView;
  name = "strategy-1";
  private status: HTMLElement;
  private form: HTMLFormElement;
  private select: HTMLSelectElement;

  constructor(root: HTMLElement, page: Page) {
    root.innerHTML = MARKUP;
    this.status = byId(root, "editor-status");
    this.form = byId<HTMLFormElement>(root, "params-form");
    this.select = byId<HTMLSelectElement>(root, "strategy-select");
    this.view = new EditorView({ parent: byId(root, "editor"), extensions: [basicSetup, yaml(), lintGutter()] });
    this.select.addEventListener("change", () => void this.open(this.select.value));
    byId(root, "btn-validate").onclick = () => void this.validate();
    byId(root, "btn-apply").onclick = () => void this.apply();
    byId(root, "btn-save-strategy").onclick = () => void this.save().catch((e: Error) => page.say(e.message, true));
    byId(root, "btn-revert").onclick = () => void this.open(this.name);
  }

  /** The first frame names the session's strategy: open it. */
  frame(f: Frame, previous: Frame | null): void {
    if (previous) return;
    const stem = f.strategy_path.split("/").pop()!.replace(/\.yaml$/, "");
    void this.list(stem).then(() => this.open(stem)).catch(() => undefined);
  }

  /** CodeMirror measures nothing while its tab is hidden. */
  shown(): void {
    this.view.requestMeasure();
  }

  get text(): string { return this.view.state.doc.toString(); }

  setText(text: string): void {
    this.view.dispatch({ changes: { from: 0, to: this.view.state.doc.length, insert: text } });
    this.view.dispatch(setDiagnostics(this.view.state, []));
  }

  async list(current: string): Promise<void> {
    const items = await api("GET", "/api/strategies");
    this.select.innerHTML = items.map((i) => `<option value="${i.name}">${i.name}${i.shipped ? "" : " (yours)"}</option>`).join("");
    this.select.value = current;
  }

  async open(name: string): Promise<void> {
    const r = await api<StrategyText>("GET", `/api/strategies/${encodeURIComponent(name)}`);
    this.name = name;
    this.select.value = name;
    this.setText(r.text);
    this.say(`opened strategies/${name}.yaml`, "");
    await this.validate(false);
  }

  private say(text: string, cls: "" | "ok" | "error"): void {
    this.status.textContent = text;
    this.status.className = `status ${cls}`;
  }

  private show(report: Report): void {
    const doc = this.view.state.doc;
    const diags: Diagnostic[] = report.errors.map((e) => {
      const line = doc.line(Math.min(Math.max(e.line ?? 1, 1), doc.lines));
      return { from: line.from, to: line.to, severity: "error", message: `${e.where}: ${e.message}` };
    });
    this.view.dispatch(setDiagnostics(this.view.state, diags));
    if (report.ok) {
      const warn = report.checks.filter((c) => c.warning && !c.ok).length;
      this.say(`valid: ${report.checks.length} checks hold${warn ? `, ${warn} warnings` : ""}`, "ok");
    } else {
      this.say(report.errors.map((e) => (e.line && !e.where.startsWith("line ") ? `line ${e.line}: ` : "") +
        `${e.where} — ${e.message}`).join("\n"), "error");
    }
    if (report.params) this.fillForm(report.params, report.param_help ?? {});
  }

  async validate(verbose = true): Promise<Report> {
    const report = await api("POST", "/api/strategies/validate", { text: this.text, name: this.name });
    if (verbose || !report.ok) this.show(report);
    else if (report.params) this.fillForm(report.params, report.param_help ?? {});
    return report;
  }

  async apply(): Promise<void> {
    try {
      const r = await api("POST", "/api/strategies/apply", { text: this.text, name: this.name });
      this.view.dispatch(setDiagnostics(this.view.state, []));
      this.say(`applied: ${r.applied ?? "the session switches to it at the next Look"}`, "ok");
    } catch (e) {
      if (e instanceof ApiError && e.status === 422) this.show(e.detail as Report);
      else this.say(String((e as Error).message), "error");
    }
  }

  async save(): Promise<void> {
    const name = window.prompt("Save as strategies/NAME.yaml — name:", `${this.name}-edited`);
    if (!name) return;
    try {
      await api("POST", "/api/strategies/save", { name, text: this.text });
    } catch (e) {
      if (e instanceof ApiError && e.status === 409 && window.confirm(`${e.message}. Overwrite?`)) {
        await api("POST", "/api/strategies/save", { name, text: this.text, overwrite: true });
      } else if (e instanceof ApiError && e.status === 422) { this.show(e.detail as Report); return; }
      else if (e instanceof ApiError && e.status === 409) return;
      else throw e;
    }
    this.name = name;
    await this.list(name);
    this.say(`saved strategies/${name}.yaml`, "ok");
  }

  private fillForm(params: Record<string, unknown>, help: Record<string, string>): void {
    const rows = Object.entries(params).filter(([, v]) => typeof v === "number");
    const unit = (k: string): string => { const h = help[k] ?? ""; const u = h.split(",")[0]!; return h.includes(",") && u.length <= 4 ? ` (${u})` : ""; };
    this.form.innerHTML = rows.map(([k, v]) => `<label for="p-${k}" title="${esc(help[k] ?? "a parameter of this file's guards")}">${k}${unit(k)}</label>` +
      `<input id="p-${k}" name="${k}" type="number" step="any" value="${v}" />`).join("");
    this.form.querySelectorAll("input").forEach((input) => {
      input.addEventListener("change", () => this.setParam(input.name, input.value));
    });
  }

  /** Rewrite `  name: value` inside the `params:` block, keeping the comment after it. */
  setParam(name: string, value: string): void {
    const lines = this.text.split("\n");
    let inParams = false;
    for (let i = 0; i < lines.length; i++) {
      const l = lines[i]!;
      if (/^params:\s*$/.test(l)) { inParams = true; continue; }
      if (inParams && /^\S/.test(l)) break;
      const m = inParams ? l.match(new RegExp(`^(\\s+${name}:\\s*)([^#\\s]+)(.*)$`)) : null;
      if (m) {
        lines[i] = `${m[1]}${value}${m[3]}`;
        const doc = this.view.state.doc;
        const line = doc.line(i + 1);
        this.view.dispatch({ changes: { from: line.from, to: line.to, insert: lines[i]! } });
        this.say(`params.${name} = ${value} (not applied yet)`, "");
        return;
      }
    }
  }
}

export default { id: "editor", place: { slot: "tab", label: "Strategy" }, mount: (root, page) => new StrategyEditor(root, page) } satisfies PanelModule;
