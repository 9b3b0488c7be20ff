// The page's shell (header bar, grid, side column of tabs, footer) and the panels mounted in it by place.
// Every section of the grid has a button that maximises it over the whole grid (presentation.ts).
import "./layout.css";
import type { Page, Panel, PanelModule, Place } from "./panel";
import { maximise, maximised } from "./presentation";

export interface Mounted {
  readonly module: PanelModule;
  readonly panel: Panel;
  readonly root: HTMLElement;
}

/** Names `window.heapseg` already uses for the page's own things. */
const RESERVED = new Set(["state", "clientId", "panels"]);

/** An error naming the panel when the registry lists two with one id, or an id that cannot name one. */
export function checkRegistry(modules: readonly PanelModule[]): void {
  const seen = new Set<string>();
  for (const m of modules) {
    if (!/^[a-z][a-z0-9]*$/.test(m.id)) throw new Error(`panels/index.ts: panel id "${m.id}" must be lower-case letters and digits`);
    if (RESERVED.has(m.id)) throw new Error(`panels/index.ts: panel id "${m.id}" is reserved (window.heapseg.${m.id})`);
    if (seen.has(m.id)) throw new Error(`panels/index.ts: two panels have the id "${m.id}"`);
    seen.add(m.id);
  }
}

function element<K extends keyof HTMLElementTagNameMap>(tag: K, attrs: Record<string, string> = {}): HTMLElementTagNameMap[K] {
  const el = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) el.setAttribute(k, v);
  return el;
}

/** The shell's containers, made once in page order: bar, grid (with the side column), footer. */
class Shell {
  readonly bar = element("header", { id: "bar" });
  readonly grid = element("main", { id: "grid" });
  readonly footer = element("footer", { id: "timeline-bar" });
  /** The side column, made with the first tab panel. */
  private side: { section: HTMLElement; nav: HTMLElement } | null = null;
  private readonly tabs = new Map<string, Mounted>();

  constructor() {
    document.body.prepend(this.bar, this.grid, this.footer);
  }

  /** A new root for `id` at the end of its slot. */
  root(id: string, place: Place): HTMLElement {
    switch (place.slot) {
      case "bar": return this.inline(this.bar, id);
      case "footer": return this.inline(this.footer, id);
      case "grid": return this.section(id);
      case "tab": return this.tab(id, place.label);
    }
  }

  /** A section of the grid (the panel builds what is inside it; its maximise button comes after). */
  private section(id: string): HTMLElement {
    return this.grid.appendChild(element("section", { class: "panel", id: `panel-${id}` }));
  }

  /** The button in the corner of grid section `id` that maximises it over the grid (and back). */
  private maximiseButton(section: HTMLElement, id: string): void {
    const button = section.appendChild(element("button", { class: "maximise", "data-maximise": id,
      title: "Maximise this panel (M)", "aria-label": `maximise ${id}` }));
    button.textContent = "⤢";
    button.addEventListener("click", () => maximise(maximised() === id ? null : id));
  }

  /** A group of the bar's (or footer's) items: `display: contents`, so they lay out as the bar's own. */
  private inline(parent: HTMLElement, id: string): HTMLElement {
    return parent.appendChild(element("div", { class: "inline", "data-panel": id }));
  }

  private tab(id: string, label: string): HTMLElement {
    if (!this.side) {
      const section = this.section("side");
      this.maximiseButton(section, "side");
      const nav = section.appendChild(element("nav", { class: "tabs" }));
      nav.addEventListener("click", (e) => {
        const b = (e.target as HTMLElement).closest<HTMLButtonElement>("button[data-tab]");
        if (b) this.show(b.dataset.tab!);
      });
      this.side = { section, nav };
    }
    // The first tab shows; the others wait for their button.
    const first = !this.side.nav.children.length;
    const button = this.side.nav.appendChild(element("button", { "data-tab": id }));
    button.textContent = label;
    button.classList.toggle("active", first);
    const root = this.side.section.appendChild(element("div", { class: "tab", id: `tab-${id}` }));
    root.hidden = !first;
    return root;
  }

  mounted(m: Mounted): void {
    if (m.module.place.slot === "tab") this.tabs.set(m.module.id, m);
    if (m.module.place.slot === "grid") this.maximiseButton(m.root, m.module.id);
  }

  /** Show tab `id`, hide the others. */
  show(id: string): void {
    if (!this.side) return;
    this.side.nav.querySelectorAll<HTMLButtonElement>("button").forEach((b) => b.classList.toggle("active", b.dataset.tab === id));
    for (const [tab, m] of this.tabs) m.root.hidden = tab !== id;
    this.tabs.get(id)?.panel.shown?.();
  }
}

/** Make the shell and mount every panel of `modules` in order. */
export function mountAll(modules: readonly PanelModule[], page: Page): Mounted[] {
  checkRegistry(modules);
  const shell = new Shell();
  return modules.map((module) => {
    const root = shell.root(module.id, module.place);
    const m = { module, root, panel: module.mount(root, page) };
    shell.mounted(m);
    return m;
  });
}
