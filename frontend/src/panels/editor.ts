// The strategy editor: CodeMirror (YAML), a form for the parameters, Validate / Apply / Save / Revert.
// It shows the text the session runs (or the one applied to take over at the next Look), not the file on
// disk; an error moves the cursor to its line; unsaved edits are kept for this tab, and leaving the page
// with some asks first.
import "./editor.css";
import { basicSetup, EditorView } from "codemirror";
import { EditorSelection } from "@codemirror/state";
import { yaml } from "@codemirror/lang-yaml";
import { lintGutter, setDiagnostics, type Diagnostic } from "@codemirror/lint";
import { api, type SavedStrategy, type StrategyText, type ValidationReport } from "../api";
import { byId, esc } from "../dom";
import { nameProblem, saveWithConfirm } from "../files";
import type { DiagramMsg } from "../generated/messages";
import type { Diagram, Panel, PanelModule } from "../panel";
import { applyText, running, type Running } from "../strategy";

type Report = ValidationReport;
/** This tab's unsaved edits (sessionStorage: a reload keeps them, another tab has its own). */
const DRAFT_KEY = "heapseg.editor.draft";

const MARKUP = `<div class="row">
    <select id="strategy-select" title="Open a strategy file (the session keeps running its own until you Apply)"></select>
    <button id="btn-validate">Validate</button>
    <button id="btn-apply" title="Run this text: from the next Look (Reset starts with it)">Apply</button>
    <button id="btn-save-strategy">Save as…</button>
    <button id="btn-revert" title="Back to the text the session runs">Revert</button>
  </div>
  <div id="editor-status" class="status"></div>
  <div id="editor" class="editor"></div>
  <details><summary>Rule parameters</summary><form id="params-form" class="params"></form></details>`;

export class StrategyEditor implements Panel {
  view: EditorView;
  name = "strategy-1";
  /** The text as last opened, applied or saved: the editor has unsaved edits when it differs. */
  clean = "";
  private status: HTMLElement;
  private form: HTMLFormElement;
  private select: HTMLSelectElement;
  private session: Running | null = null;

  constructor(root: HTMLElement) {
    root.innerHTML = MARKUP;
    this.status = byId(root, "editor-status");
    this.form = byId<HTMLFormElement>(root, "params-form");
    this.select = byId<HTMLSelectElement>(root, "strategy-select");
    const keep = EditorView.updateListener.of((u) => { if (u.docChanged) this.keepDraft(); });
    this.view = new EditorView({ parent: byId(root, "editor"), extensions: [basicSetup, yaml(), lintGutter(), keep] });
    this.select.addEventListener("change", () => void this.open(this.select.value));
    byId(root, "btn-validate").onclick = () => void this.validate();
    byId(root, "btn-apply").onclick = () => void this.apply();
    byId(root, "btn-save-strategy").onclick = () => void this.save().catch((e: Error) => this.say(`not saved: ${e.message}`, "error"));
    byId(root, "btn-revert").onclick = () => this.revert();
    // An error's "line N" in the status jumps there.
    this.status.addEventListener("click", (e) => {
      const a = (e.target as HTMLElement).closest<HTMLElement>("[data-line]");
      if (a) this.jumpTo(Number(a.dataset.line));
    });
    window.addEventListener("beforeunload", (e) => {
      if (!this.dirty) return;
      e.preventDefault();
      e.returnValue = "";  // the browser asks whether to leave: the edits are not applied nor saved
    });
  }

  start(): void {
    void this.list().catch((e: Error) => this.say(`strategies: ${e.message}`, "error"));
  }

  /** The session's strategy (on connect, on every Apply, in any tab): open it unless the user is editing. */
  diagram(_d: Diagram, m: DiagramMsg): void {
    const first = this.session === null;
    const now = this.session = running(m);
    const text = now.pending ? now.pendingText : now.text;
    const name = now.pending ? now.pending : now.file;
    if (first) {
      const draft = this.draft();
      if (draft && draft.base === text && draft.text !== text) {
        this.load(name, text);
        this.setText(draft.text);
        this.say(`your unsaved edits of ${name} are back (Revert drops them)`, "");
        return;
      }
    }
    if (!text) return;
    if (this.dirty && text !== this.text) {
      if (!first) this.say(`the session now runs ${now.pending || now.name}: Revert to see its text (your edits are kept until then)`, "");
      return;
    }
    if (text !== this.text || first) {
      this.load(name, text);
      this.say(now.pending ? `the session runs ${now.name} until the next Look, then this (${name})` : `the text the session runs (${name})`, "");
      void this.validate(false);
    }
  }

  /** CodeMirror measures nothing while its tab is hidden. */
  shown(): void {
    this.view.requestMeasure();
  }

  get text(): string { return this.view.state.doc.toString(); }

  get dirty(): boolean { return this.text !== this.clean; }

  setText(text: string): void {
    this.view.dispatch({ changes: { from: 0, to: this.view.state.doc.length, insert: text } });
    this.view.dispatch(setDiagnostics(this.view.state, []));
  }

  /** Show `text` as the clean text of strategy `name`. */
  private load(name: string, text: string): void {
    this.name = name;
    this.clean = text;
    this.setText(text);
    if ([...this.select.options].some((o) => o.value === name)) this.select.value = name;
    sessionStorage.removeItem(DRAFT_KEY);
  }

  private keepDraft(): void {
    if (this.dirty) sessionStorage.setItem(DRAFT_KEY, JSON.stringify({ base: this.clean, text: this.text }));
    else sessionStorage.removeItem(DRAFT_KEY);
  }

  private draft(): { base: string; text: string } | null {
    try {
      const d = JSON.parse(sessionStorage.getItem(DRAFT_KEY) ?? "null") as { base?: unknown; text?: unknown } | null;
      return d && typeof d.base === "string" && typeof d.text === "string" ? { base: d.base, text: d.text } : null;
    } catch {
      return null;
    }
  }

  /** The strategy files, the one shown selected (a name with no file, applied unsaved, selects none). */
  async list(): Promise<void> {
    const items = await api("GET", "/api/strategies");
    this.select.innerHTML = items.map((i) => `<option value="${esc(i.name)}">${esc(i.name)}${i.shipped ? "" : " (yours)"}</option>`).join("");
    this.select.value = this.name;
  }

  /** Open strategies/NAME.yaml (the file on disk; the session runs on until Apply). */
  async open(name: string): Promise<void> {
    const r = await api<StrategyText>("GET", `/api/strategies/${encodeURIComponent(name)}`);
    this.load(name, r.text);
    this.say(`opened strategies/${name}.yaml (the session runs ${this.session?.name ?? "its own"} until you Apply)`, "");
    await this.validate(false);
  }

  /** Back to the text the session runs (or the one applied to follow it). */
  private revert(): void {
    const now = this.session;
    if (!now) return;
    this.load(now.pending || now.file, now.pending ? now.pendingText : now.text);
    this.say(`reverted to the text the session runs (${this.name})`, "");
    void this.validate(false);
  }

  private say(text: string, cls: "" | "ok" | "error"): void {
    this.status.textContent = text;
    this.status.className = `status ${cls}`;
  }

  /** Put the cursor on `line` (1-based), scrolled into view, with the focus. */
  jumpTo(line: number): void {
    const doc = this.view.state.doc;
    const at = doc.line(Math.min(Math.max(line, 1), doc.lines));
    this.view.dispatch({ selection: EditorSelection.cursor(at.from), effects: EditorView.scrollIntoView(at.from, { y: "center" }) });
    this.view.focus();
  }

  private show(report: Report): void {
    const doc = this.view.state.doc;
    const diags: Diagnostic[] = report.errors.map((e) => {
      const line = doc.line(Math.min(Math.max(e.line ?? 1, 1), doc.lines));
      return { from: line.from, to: line.to, severity: "error", message: `${e.where}: ${e.message}` };
    });
    this.view.dispatch(setDiagnostics(this.view.state, diags));
    if (report.ok) {
      const warn = report.checks.filter((c) => c.warning && !c.ok);
      this.say(`valid: ${report.checks.length} checks hold${warn.length ? `, ${warn.length} with a warning: ` +
        warn.map((c) => `${c.name} — ${c.summary}`).join("; ") : ""}`, "ok");
    } else {
      this.status.className = "status error";
      this.status.innerHTML = report.errors.map((e) => (e.line && !e.where.startsWith("line ")
        ? `<a data-line="${e.line}">line ${e.line}</a>: ` : "") +
        (e.line && e.where.startsWith("line ") ? `<a data-line="${e.line}">${esc(e.where)}</a>` : esc(e.where)) +
        ` — ${esc(e.message)}`).join("<br>");
      const first = report.errors.find((e) => e.line);
      if (first?.line) this.jumpTo(first.line);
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
    const text = this.text;
    const outcome = await applyText(text, this.name);
    if (outcome.ok) {
      this.clean = text;
      this.keepDraft();
      this.view.dispatch(setDiagnostics(this.view.state, []));
      this.say(`applied: ${outcome.applied}`, "ok");
    } else if (outcome.report) this.show(outcome.report);
    else this.say(outcome.message, "error");
  }

  async save(): Promise<void> {
    const name = window.prompt("Save as strategies/NAME.yaml — name:", `${this.name}-edited`);
    if (name === null || name === "") return;
    const problem = nameProblem(name, "strategies");
    if (problem) { this.say(problem, "error"); return; }
    const text = this.text;
    const saved = await saveWithConfirm<SavedStrategy>("/api/strategies/save", { name, text });
    if (!saved.ok) {
      const report = saved.detail as Report | undefined;
      if (report && Array.isArray(report.errors) && Array.isArray(report.checks)) this.show(report);  // not valid: where
      else this.say(saved.error, "error");
      return;
    }
    const stem = saved.reply.file.replace(/\.yaml$/, "");
    this.name = stem;
    this.clean = text;
    this.keepDraft();
    await this.list();
    this.say(`saved strategies/${saved.reply.file}`, "ok");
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

export default { id: "editor", place: { slot: "tab", label: "Strategy" }, mount: (root) => new StrategyEditor(root) } satisfies PanelModule;
