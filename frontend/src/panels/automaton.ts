// The automaton diagram: the active state and the transition just fired are classes; beneath it, the
// decision: why the transition fired (by the name the strategy file gives it) and the alternatives it had.
// Readable at a glance: transitions between the same two states share one edge; the outcomes that end in a
// pathological state (every action can fail) are drawn, with their states, only when asked for or when one
// just fired; labels never render smaller than the label floor (graphs.ts).
import "./automaton.css";
import cytoscape from "cytoscape";
import { byId, esc } from "../dom";
import type { AlternativeView, Frame } from "../generated/messages";
import type { Diagram, Page, Panel, PanelModule } from "../panel";
import { KIND_COLOURS } from "../colormap";
import { fitReadable, keepInView, textWidth } from "../graphs";
import { onViewChange } from "../presentation";
import { ringLayout } from "../ring";

const ANY = "any state";
/** Model px of every label (states, the fired transition); the fit keeps them readable. */
const FONT = 12;

const MARKUP = `<h2>Automaton <span id="automaton-state" class="muted"></span>
    <label class="muted" title="Every action can end in a pathological state; those states and edges are drawn when one fires, or always with this on"><input type="checkbox" id="show-patho" /> failures</label></h2>
  <div id="automaton" class="cy"></div>
  <div id="decision" class="decision"></div>`;

export class AutomatonPanel implements Panel {
  cy: cytoscape.Core;
  active = "";
  fired = -1;
  anyTransitions = new Set<number>();
  /** Transition index -> what the page calls it (the file's name, else its note, else its label). */
  names = new Map<number, string>();
  /** File entry (`transitions[2]`) -> the indices of its copies. */
  private entries = new Map<string, Set<number>>();
  private showPathological = false;
  private decision: HTMLElement;
  private stateLabel: HTMLElement;
  private loaded = "";

  constructor(root: HTMLElement, private page: Page) {
    root.innerHTML = MARKUP;
    this.decision = byId(root, "decision");
    this.stateLabel = byId(root, "automaton-state");
    byId<HTMLInputElement>(root, "show-patho").onchange = (e) => this.setShowPathological((e.target as HTMLInputElement).checked);
    const el = byId(root, "automaton");
    new ResizeObserver(() => { this.cy.resize(); this.refit(); }).observe(el);
    onViewChange(() => this.refit());
    this.cy = cytoscape({
      container: el,
      boxSelectionEnabled: false,
      autoungrabify: true,
      style: [
        { selector: "node", style: { label: "data(label)", "background-color": "data(colour)", "font-size": FONT,
          "text-valign": "center", color: "#fff", "text-outline-color": "data(colour)", "text-outline-width": 2,
          shape: "round-rectangle", width: "data(w)", height: FONT * 2 } },
        { selector: "node.active", style: { "border-width": 4, "border-color": "#ffb400", "underlay-color": "#ffb400",
          "underlay-opacity": 0.5, "underlay-padding": 6 } },
        { selector: "node.patho", style: { display: "none" } },
        { selector: "node.patho.shown", style: { display: "element" } },
        { selector: "edge", style: { width: 1, "line-color": "#c3c8d2", "target-arrow-shape": "triangle",
          "target-arrow-color": "#c3c8d2", "curve-style": "bezier", "arrow-scale": 0.7 } },
        // A loop on a wide vertex needs a wide loop: cytoscape cannot draw one whose ends fall inside it.
        { selector: "edge:loop", style: { "control-point-step-size": (e: cytoscape.EdgeSingular) => Number(e.data("loopStep") ?? 40),
          "loop-direction": (e: cytoscape.EdgeSingular) => `${Number(e.data("loopDirection") ?? 0)}deg`, "loop-sweep": "-50deg" } },
        { selector: "node.any", style: { color: "#394257", "text-outline-width": 0,
          "border-width": 1, "border-style": "dashed", "border-color": "#8892a6" } },
        { selector: "edge.any", style: { "line-style": "dashed" } },
        { selector: "edge.patho", style: { display: "none" } },
        { selector: "edge.patho.shown", style: { display: "element", "line-color": "#efc4b8", "target-arrow-color": "#efc4b8" } },
        { selector: "edge.fired", style: { display: "element", width: 4, "line-color": "#ff8a00", "target-arrow-color": "#ff8a00",
          label: "data(firedName)", "font-size": FONT, color: "#8a3b00", "text-wrap": "wrap", "text-max-width": "190px",
          "text-background-color": "#fff", "text-background-opacity": 0.9, "text-background-padding": "2px", "z-index": 10 } },
      ],
    });
  }

  diagram(d: Diagram): void {
    const key = JSON.stringify(d);
    if (key !== this.loaded) {  // the message also comes when a strategy is applied but not running yet
      this.loaded = key;
      this.load(d);
    }
    if (this.page.state.frame) this.update(this.page.state.frame);
  }

  frame(f: Frame): void {
    this.stateLabel.textContent = `${f.automaton_state}${f.done ? ` — ${f.end_reason}` : ""}${f.truth_note ? ` (${f.truth_note})` : ""}`;
    this.stateLabel.title = this.stateLabel.textContent;
    this.update(f);
  }

  /** Every transition index of file entry `entry` (`transitions[2]`), in order. */
  copiesOf(entry: string): number[] {
    return [...(this.entries.get(entry) ?? [])].sort((a, b) => a - b);
  }

  /** The name of transition `t` (its index as a fallback, e.g. for a diagram not loaded yet). */
  name(t: number): string {
    return this.names.get(t) ?? `t${t}`;
  }

  private load(d: Diagram): void {
    const cy = this.cy;
    cy.elements().remove();
    this.names = new Map(d.edges.map((e) => [e.transition, e.name || e.label]));
    this.entries = new Map();
    for (const e of d.edges) this.entries.set(e.entry, (this.entries.get(e.entry) ?? new Set()).add(e.transition));
    const used = new Set<string>([d.initial, d.goal]);
    for (const e of d.edges) { used.add(e.source); used.add(e.target); }
    const node = (id: string, kind: string, label: string, colour: string, classes = ""): cytoscape.ElementDefinition => ({
      group: "nodes", classes, data: { id, kind, label, colour, w: Math.ceil(textWidth(label, FONT)) + 12 } });
    cy.add(d.states.filter((s) => used.has(s.name)).map((s) =>
      node(s.name, s.kind, s.name, KIND_COLOURS[s.kind] ?? "#888", s.kind === "pathological" ? "patho" : "")));
    // A transition from (nearly) every state, like the `@any` budget stops, is drawn once, from one
    // "any state" node: the loader expands `@any` into one transition per state; group them back by entry.
    const sources = new Map<string, Set<string>>();
    for (const e of d.edges) sources.set(e.entry, (sources.get(e.entry) ?? new Set()).add(e.source));
    const shown = cy.nodes().length;
    const wide = new Set([...sources].filter(([, s]) => s.size >= Math.max(4, 0.6 * shown)).map(([k]) => k));
    this.anyTransitions = new Set(d.edges.filter((e) => wide.has(e.entry)).map((e) => e.transition));
    if (this.anyTransitions.size) cy.add(node(ANY, "any", ANY, "#ffffff", "any"));
    const kind = new Map(d.states.map((s) => [s.name, s.kind]));
    const merged = new Map<string, { source: string; target: string; transitions: Set<number> }>();
    for (const e of d.edges) {
      const source = this.anyTransitions.has(e.transition) ? ANY : e.source;
      const id = source === ANY ? `any:${e.entry}>${e.target}` : `${source}>${e.target}`;
      const m = merged.get(id) ?? { source, target: e.target, transitions: new Set<number>() };
      m.transitions.add(e.transition);
      merged.set(id, m);
    }
    for (const [id, m] of merged) {
      const patho = kind.get(m.target) === "pathological" || kind.get(m.source) === "pathological";
      const classes = [m.source === ANY ? "any" : "", patho ? "patho" : ""].join(" ").trim();
      cy.add({ group: "edges", classes, data: { id, source: m.source, target: m.target, transitions: [...m.transitions], firedName: "" } });
    }
    const el = cy.container()!;
    ringLayout(cy, (n) => n.data("kind") === "pathological", el.clientWidth / Math.max(1, el.clientHeight), FONT * 2);
    this.setShowPathological(this.showPathological);
    this.highlight(this.active, -1, "");
  }

  /** Draw the states and outcomes of failures (hidden by default: they are most of the graph). */
  private setShowPathological(show: boolean): void {
    this.showPathological = show;
    this.cy.batch(() => this.cy.elements(".patho").toggleClass("shown", show));
    this.showFired();
    this.refit();
  }

  /** A failure state that is active or was just entered is drawn even with failures off. */
  private showFired(): void {
    if (this.showPathological) return;
    this.cy.batch(() => {
      this.cy.elements(".patho").removeClass("shown");
      const fired = this.cy.edges(".fired");
      fired.addClass("shown");
      fired.connectedNodes().addClass("shown");
      this.cy.getElementById(this.active).addClass("shown");
    });
  }

  /** Fit what is drawn, labels readable; a larger graph keeps the active state in view. */
  refit(): void {
    if (this.cy.elements().empty()) return;
    fitReadable(this.cy, FONT, 12, undefined, this.cy.getElementById(this.active));
  }

  private highlight(state: string, fired: number, before: string): void {
    const previous = this.cy.elements(".patho.shown").length;
    this.active = state;
    this.fired = fired;
    this.cy.batch(() => {
      this.cy.nodes().forEach((n) => { n.toggleClass("active", n.id() === state); });
      this.cy.edges().forEach((e) => {
        const from = this.anyTransitions.has(fired) ? ANY : before;
        const lit = (e.data("transitions") as number[]).includes(fired) && e.data("source") === from && e.data("target") === state;
        e.toggleClass("fired", lit);
        e.data("firedName", lit ? this.name(fired) : "");
      });
    });
    this.showFired();
    if (this.cy.elements(".patho.shown").length !== previous) this.refit();
    else keepInView(this.cy, this.cy.getElementById(state));
  }

  private update(f: Frame): void {
    this.highlight(f.automaton_state, f.fired_transition, f.state_before);
    const guards = Object.entries(f.guard_values).map(([k, v]) => `${k} = ${v}`).join(", ");
    const alt = (a: AlternativeView): string => {
      const cls = a.transition === f.fired_transition ? "fired" : a.enabled ? "enabled" : a.weighed ? "disabled" : "unweighed";
      return `<li class="alt ${cls}" title="t${a.transition}: ${esc(a.label)}">${esc(this.name(a.transition))}` +
        `${a.reason ? ` <span class="muted">— ${esc(a.reason)}</span>` : ""}</li>`;
    };
    const by = f.fired_transition >= 0 ? `by “${esc(this.name(f.fired_transition))}”` : "by a manual action";
    const h = f.held;
    // While an action is held, the frame is still the step before it: say what started the held action.
    const cause = h ? (h.transition >= 0 ? `“${esc(this.name(h.transition))}” from ${esc(h.fired_from)}` : "a manual action") : "";
    const held = h ? `<div class="held status error">Held inside <b>${esc(h.action)}</b> (${esc(h.state)} · ` +
      `${esc(h.primitive)} → ${esc(h.result)}), started by ${cause}: the step being made (step ${f.step + 1}).` +
      ` Below: the step before.</div>` : "";
    this.decision.innerHTML = held + (f.state_before
      ? `<div class="cause"><b>${esc(f.state_before)}</b> → <b>${esc(f.automaton_state)}</b> ${by} (step ${f.step})` +
        `${f.pathological ? ` <span class="status error">(${esc(f.pathological)})</span>` : ""}</div>` +
        `<div class="muted">${esc(f.why)}${guards ? ` · guard read: ${esc(guards)}` : ""}</div>` +
        `<ul class="alts">${f.alternatives.map(alt).join("")}</ul>`
      : `<div class="muted">before the first step</div>`);
  }
}

export default { id: "automaton", place: { slot: "grid" }, mount: (root, page) => new AutomatonPanel(root, page) } satisfies PanelModule;
