// The automaton diagram (layered by dagre): the active state and the transition just fired are classes;
// beneath it, the decision: why the transition fired and the alternatives it had.
// Readable at a glance: transitions between the same two states share one edge, and the outcomes that end
// in a pathological state (every action can fail) are drawn only when asked for, or when one just fired.
import "./automaton.css";
import cytoscape from "cytoscape";
import dagre from "cytoscape-dagre";
import { byId, esc } from "../dom";
import type { AlternativeView, Frame } from "../generated/messages";
import type { Diagram, Page, Panel, PanelModule } from "../panel";
import { KIND_COLOURS } from "../colormap";

cytoscape.use(dagre);

const ANY = "any state";
type DiagramEdge = Diagram["edges"][number];

const MARKUP = `<h2>Automaton <span id="automaton-state" class="muted"></span>
    <label class="muted small" title="Every action can end in a pathological state; those edges are drawn when one fires, or always with this on"><input type="checkbox" id="show-patho" /> failures</label></h2>
  <div id="automaton" class="cy"></div>
  <div id="decision" class="decision"></div>`;

export class AutomatonPanel implements Panel {
  cy: cytoscape.Core;
  active = "";
  fired = -1;
  anyTransitions = new Set<number>();
  private showPathological = false;
  private decision: HTMLElement;
  private stateLabel: HTMLElement;

  constructor(root: HTMLElement, private page: Page) {
    root.innerHTML = MARKUP;
    this.decision = byId(root, "decision");
    this.stateLabel = byId(root, "automaton-state");
    byId<HTMLInputElement>(root, "show-patho").onchange = (e) => this.setShowPathological((e.target as HTMLInputElement).checked);
    const el = byId(root, "automaton");
    new ResizeObserver(() => { this.cy.resize(); this.cy.fit(undefined, 10); }).observe(el);
    this.cy = cytoscape({
      container: el,
      boxSelectionEnabled: false,
      autoungrabify: true,
      style: [
        { selector: "node", style: { label: "data(id)", "background-color": "data(colour)", "font-size": 10,
          "text-valign": "center", color: "#fff", "text-outline-color": "data(colour)", "text-outline-width": 2,
          shape: "round-rectangle", width: "label", height: 22, padding: "6px" } },
        { selector: "node.active", style: { "border-width": 4, "border-color": "#ffb400", "underlay-color": "#ffb400",
          "underlay-opacity": 0.5, "underlay-padding": 6 } },
        { selector: "edge", style: { width: 1, "line-color": "#c3c8d2", "target-arrow-shape": "triangle",
          "target-arrow-color": "#c3c8d2", "curve-style": "bezier", "arrow-scale": 0.7 } },
        { selector: "node.any", style: { label: "any state", color: "#394257", "text-outline-width": 0,
          "border-width": 1, "border-style": "dashed", "border-color": "#8892a6" } },
        { selector: "edge.any", style: { "line-style": "dashed", label: "data(label)", "font-size": 8, color: "#6b7385",
          "text-background-color": "#fff", "text-background-opacity": 1 } },
        { selector: "edge.patho", style: { display: "none" } },
        { selector: "edge.patho.shown", style: { display: "element", "line-color": "#efc4b8", "target-arrow-color": "#efc4b8" } },
        { selector: "edge.fired", style: { display: "element", width: 4, "line-color": "#ff8a00", "target-arrow-color": "#ff8a00",
          label: "data(firedAction)", "font-size": 10, color: "#c25400", "z-index": 10 } },
      ],
    });
  }

  diagram(d: Diagram): void {
    this.load(d);
    if (this.page.state.frame) this.update(this.page.state.frame);
  }

  frame(f: Frame): void {
    this.stateLabel.textContent = `${f.automaton_state}${f.done ? ` — ${f.end_reason}` : ""}`;
    this.stateLabel.title = this.stateLabel.textContent;
    this.update(f);
  }

  private load(d: Diagram): void {
    const cy = this.cy;
    cy.elements().remove();
    const used = new Set<string>([d.initial, d.goal]);
    for (const e of d.edges) { used.add(e.source); used.add(e.target); }
    cy.add(d.states.filter((s) => used.has(s.name)).map((s) => ({ group: "nodes" as const,
      data: { id: s.name, kind: s.kind, colour: KIND_COLOURS[s.kind] ?? "#888" } })));
    // A transition from (nearly) every state, like the `@any` budget stops, is drawn once, from one
    // "any state" node, not as an edge from every state.
    // The loader expands `@any` into one transition per state: group them back by what they do.
    const what = (e: DiagramEdge): string => `${e.label}>${e.target}`;
    const sources = new Map<string, Set<string>>();
    for (const e of d.edges) sources.set(what(e), (sources.get(what(e)) ?? new Set()).add(e.source));
    const shown = cy.nodes().length;
    const wide = new Set([...sources].filter(([, s]) => s.size >= Math.max(4, 0.6 * shown)).map(([k]) => k));
    const anyWide = new Set(d.edges.filter((e) => wide.has(what(e))).map((e) => e.transition));
    this.anyTransitions = anyWide;
    if (anyWide.size) {
      cy.add({ group: "nodes", data: { id: ANY, kind: "any", colour: "#ffffff" }, classes: "any" });
    }
    const kind = new Map(d.states.map((s) => [s.name, s.kind]));
    const merged = new Map<string, { source: string; target: string; actions: Map<number, string> }>();
    for (const e of d.edges) {
      const source = anyWide.has(e.transition) ? ANY : e.source;
      const id = source === ANY ? `any:${what(e)}` : `${source}>${e.target}`;
      const m = merged.get(id) ?? { source, target: e.target, actions: new Map<number, string>() };
      m.actions.set(e.transition, e.action);
      merged.set(id, m);
    }
    for (const [id, m] of merged) {
      const classes = [m.source === ANY ? "any" : "", kind.get(m.target) === "pathological" ? "patho" : ""];
      const first = [...m.actions][0]!;
      cy.add({ group: "edges", classes: classes.join(" ").trim(),
        data: { id, source: m.source, target: m.target, transitions: [...m.actions.keys()], firedAction: "",
          actions: Object.fromEntries(m.actions), label: m.source === ANY ? `t${first[0]} ${first[1]}` : "" } });
    }
    cy.edges(".patho").toggleClass("shown", this.showPathological);
    // Lay out the scene states (what a strategy is about) by dagre; the pathological states go in columns
    // beside them, as tall as the graph: the panel is wider than tall, and rows beneath a tall, narrow graph
    // made the fit shrink every label to a few pixels.
    const patho = cy.nodes().filter((n) => n.data("kind") === "pathological");
    const main = cy.elements().not(patho).not(patho.connectedEdges());
    main.layout({ name: "dagre", rankDir: "TB", nodeSep: 16, rankSep: 36, edgeSep: 4 } as cytoscape.LayoutOptions).run();
    const bb = main.boundingBox({});
    const dy = 36;
    const rows = Math.max(4, Math.floor(bb.h / dy) + 1);
    const colWidth = Math.max(0, ...patho.map((n) => n.outerWidth())) + 14;
    patho.forEach((n, i) => {
      n.position({ x: bb.x2 + 48 + colWidth / 2 + Math.floor(i / rows) * colWidth, y: bb.y1 + 11 + (i % rows) * dy });
    });
    cy.fit(undefined, 10);
    this.highlight(this.active, -1, "");
  }

  /** Draw the outcomes that end in a pathological state (hidden by default: they are most of the edges). */
  private setShowPathological(show: boolean): void {
    this.showPathological = show;
    this.cy.edges(".patho").toggleClass("shown", show);
  }

  private highlight(state: string, fired: number, before: string): void {
    this.active = state;
    this.fired = fired;
    this.cy.batch(() => {
      this.cy.nodes().forEach((n) => { n.toggleClass("active", n.id() === state); });
      this.cy.edges().forEach((e) => {
        const from = this.anyTransitions.has(fired) ? ANY : before;
        const lit = (e.data("transitions") as number[]).includes(fired) && e.data("source") === from && e.data("target") === state;
        e.toggleClass("fired", lit);
        e.data("firedAction", lit ? `t${fired} ${(e.data("actions") as Record<number, string>)[fired]}` : "");
      });
    });
  }

  private update(f: Frame): void {
    this.highlight(f.automaton_state, f.fired_transition, f.state_before);
    const guards = Object.entries(f.guard_values).map(([k, v]) => `${k} = ${v}`).join(", ");
    const alt = (a: AlternativeView): string => {
      const cls = a.transition === f.fired_transition ? "fired" : a.enabled ? "enabled" : "disabled";
      return `<li class="alt ${cls}">t${a.transition} ${esc(a.label)}${a.reason ? ` <span class="muted">— ${esc(a.reason)}</span>` : ""}</li>`;
    };
    // Transitions are "t<index>" (the strategy's order, as in breakpoints); steps are "step N".
    const by = f.fired_transition >= 0 ? `by transition t${f.fired_transition}` : "by a manual action";
    const held = f.held ? `<div class="status error">now held inside ${esc(f.held.action)} (${esc(f.held.state)} · ` +
      `${esc(f.held.primitive)} → ${esc(f.held.result)}); below: the transition that started it</div>` : "";
    this.decision.innerHTML = held + (f.state_before
      ? `<div><b>${esc(f.state_before)}</b> → <b>${esc(f.automaton_state)}</b> ${by} (step ${f.step})` +
        `${f.pathological ? ` <span class="status error">(${esc(f.pathological)})</span>` : ""}</div>` +
        `<div class="muted">${esc(f.why)}${guards ? ` · guard read: ${esc(guards)}` : ""}</div>` +
        `<ul style="margin:2px 0;padding-left:16px">${f.alternatives.map(alt).join("")}</ul>`
      : `<div class="muted">before the first step</div>`);
  }
}

export default { id: "automaton", place: { slot: "grid" }, mount: (root, page) => new AutomatonPanel(root, page) } satisfies PanelModule;
