// The automaton diagram (layered by dagre): the active state and the transition just fired are classes.
import cytoscape from "cytoscape";
import dagre from "cytoscape-dagre";
import type { AlternativeView, Frame } from "./generated/messages";
import { KIND_COLOURS } from "./colormap";

cytoscape.use(dagre);

interface DiagramState { name: string; kind: string; note: string }
interface DiagramEdge { transition: number; source: string; target: string; action: string; label: string }
export interface Diagram { name: string; initial: string; goal: string; states: DiagramState[]; edges: DiagramEdge[] }

export class AutomatonView {
  cy: cytoscape.Core;
  active = "";
  fired = -1;

  constructor(el: HTMLElement, private decision: HTMLElement) {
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
        { selector: "edge.fired", style: { width: 4, "line-color": "#ff8a00", "target-arrow-color": "#ff8a00",
          label: "data(action)", "font-size": 10, color: "#c25400", "z-index": 10 } },
      ],
    });
  }

  load(d: Diagram): void {
    const cy = this.cy;
    cy.elements().remove();
    const used = new Set<string>([d.initial, d.goal]);
    for (const e of d.edges) { used.add(e.source); used.add(e.target); }
    cy.add(d.states.filter((s) => used.has(s.name)).map((s) => ({ group: "nodes" as const,
      data: { id: s.name, kind: s.kind, colour: KIND_COLOURS[s.kind] ?? "#888" } })));
    const seen = new Set<string>();
    for (const e of d.edges) {
      const id = `t${e.transition}:${e.source}>${e.target}`;
      if (seen.has(id)) continue;
      seen.add(id);
      cy.add({ group: "edges", data: { id, source: e.source, target: e.target, transition: e.transition, action: e.action } });
    }
    cy.layout({ name: "dagre", rankDir: "TB", nodeSep: 12, rankSep: 40, edgeSep: 4 } as cytoscape.LayoutOptions).run();
    cy.fit(undefined, 10);
    this.highlight(this.active, -1, "");
  }

  highlight(state: string, fired: number, before: string): void {
    this.active = state;
    this.fired = fired;
    this.cy.batch(() => {
      this.cy.nodes().forEach((n) => { n.toggleClass("active", n.id() === state); });
      this.cy.edges().forEach((e) => {
        e.toggleClass("fired", Number(e.data("transition")) === fired && e.data("source") === before && e.data("target") === state);
      });
    });
  }

  update(f: Frame): void {
    this.highlight(f.automaton_state, f.fired_transition, f.state_before);
    const guards = Object.entries(f.guard_values).map(([k, v]) => `${k} = ${v}`).join(", ");
    const alt = (a: AlternativeView): string => {
      const cls = a.transition === f.fired_transition ? "fired" : a.enabled ? "enabled" : "disabled";
      return `<li class="alt ${cls}">#${a.transition} ${esc(a.label)}${a.reason ? ` <span class="muted">— ${esc(a.reason)}</span>` : ""}</li>`;
    };
    this.decision.innerHTML = f.state_before
      ? `<div><b>${esc(f.state_before)}</b> → <b>${esc(f.automaton_state)}</b> by #${f.fired_transition}` +
        `${f.pathological ? ` <span class="status error">(${esc(f.pathological)})</span>` : ""}</div>` +
        `<div class="muted">${esc(f.why)}${guards ? ` · guard read: ${esc(guards)}` : ""}</div>` +
        `<ul style="margin:2px 0;padding-left:16px">${f.alternatives.map(alt).join("")}</ul>`
      : `<div class="muted">before the first step</div>`;
  }
}

export function esc(s: string): string {
  return s.replace(/[&<>"]/g, (c) => ({ "&": "&amp;", "<": "&lt;", ">": "&gt;", '"': "&quot;" })[c]!);
}
