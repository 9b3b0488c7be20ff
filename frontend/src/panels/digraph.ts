// The On-Top-Of digraph (edge u -> v: region u on top of v) and the scene state. Vertices sit where the
// region is in the range image, so the layout stays put as edges come and go; a click selects the region.
import "./digraph.css";
import cytoscape from "cytoscape";
import { byId } from "../dom";
import type { Frame } from "../generated/messages";
import type { Page, Panel, PanelModule } from "../panel";
import { SHAPE_COLOURS } from "../colormap";

const LEGEND = Object.entries(SHAPE_COLOURS).map(([shape, colour]) => `<i style="background:${colour}"></i>${shape}`).join(" ");
const MARKUP = `<h2>On-Top-Of digraph <span class="muted legend" title="An edge u → v: region u lies on top of v">
    ${LEGEND}
    · <b style="color:#1d6b2f">double border</b>: top-most · <b style="color:#c81e1e">red</b>: in a cycle</span></h2>
  <div id="scene-state" class="big-state">–</div>
  <div id="digraph" class="cy"></div>`;

export class DigraphPanel implements Panel {
  cy: cytoscape.Core;
  private key = "";
  private sceneState: HTMLElement;

  constructor(root: HTMLElement, private page: Page) {
    root.innerHTML = MARKUP;
    this.sceneState = byId(root, "scene-state");
    const el = byId(root, "digraph");
    new ResizeObserver(() => { this.cy.resize(); if (this.cy.nodes().length) this.cy.fit(undefined, 24); }).observe(el);
    this.cy = cytoscape({
      container: el,
      userPanningEnabled: true,
      userZoomingEnabled: true,
      boxSelectionEnabled: false,
      autoungrabify: true,
      maxZoom: 1.6,
      style: [
        { selector: "node", style: { label: "data(label)", "background-color": "data(colour)", color: "#1d2330",
          "font-size": 11, "text-valign": "center", "text-halign": "center", width: 44, height: 30, shape: "round-rectangle",
          "border-width": 1, "border-color": "#394257", "text-outline-color": "#fff", "text-outline-width": 2 } },
        { selector: "node.top", style: { "border-width": 4, "border-color": "#1d6b2f", "border-style": "double" } },
        { selector: "node.cycle", style: { "background-blacken": 0.2, "border-color": "#c81e1e", "border-width": 3 } },
        { selector: "node.selected", style: { "overlay-color": "#ffd600", "overlay-opacity": 0.45, "overlay-padding": 6 } },
        { selector: "edge", style: { width: 2, "line-color": "#8892a6", "target-arrow-color": "#8892a6",
          "target-arrow-shape": "triangle", "curve-style": "bezier" } },
        { selector: "edge.cycle", style: { "line-color": "#c81e1e", "target-arrow-color": "#c81e1e", width: 3 } },
      ],
    });
    this.cy.on("tap", "node", (e) => {
      const n = e.target as cytoscape.NodeSingular;
      page.select(Number(n.data("object")), Number(n.data("region")));
    });
  }

  frame(f: Frame): void {
    this.sceneState.textContent = f.scene_state === "none" ? "–" : f.scene_state;
    this.sceneState.className = `big-state ${f.scene_state}`;
    // The graph (cytoscape, ~25 ms for 30 regions in software) follows in the next animation frame, so the
    // automaton's highlight and the step are painted first; a newer frame by then supersedes it.
    requestAnimationFrame(() => { if (this.page.state.frame === f) this.update(f, this.page.state.selectedRegion); });
  }

  selection(_objectId: number, regionId: number): void {
    this.select(regionId);
  }

  private update(frame: Frame, selectedRegion: number): void {
    // Frames repeat (pause, speed, breakpoints): lay out only when the Look changed.
    const key = JSON.stringify([frame.regions.map((r) => [r.id, r.shape, r.topmost, r.object_id, r.image_centroid]), frame.edges, frame.cycles]);
    if (key === this.key) { this.select(selectedRegion); return; }
    this.key = key;
    const cy = this.cy;
    const cycleNodes = new Set(frame.cycles.flat());
    const cycleEdges = new Set<string>();
    for (const c of frame.cycles) c.forEach((v, i) => cycleEdges.add(`${v}-${c[(i + 1) % c.length]}`));
    const keep = new Set<string>();
    const placed = this.place(frame);
    cy.batch(() => {
      for (const r of frame.regions) {
        const id = `r${r.id}`;
        keep.add(id);
        const data = { id, region: r.id, object: r.object_id, label: `${r.id}:${r.shape}`,
          colour: SHAPE_COLOURS[r.shape] ?? "#ccc" };
        const pos = placed.get(r.id)!;
        const n = cy.getElementById(id);
        if (n.empty()) cy.add({ group: "nodes", data, position: pos });
        else { n.data(data); n.position(pos); }
        const node = cy.getElementById(id);
        node.toggleClass("top", r.topmost);
        node.toggleClass("cycle", cycleNodes.has(r.id));
        node.toggleClass("selected", r.id === selectedRegion);
      }
      for (const [u, v] of frame.edges) {
        const id = `e${u}-${v}`;
        keep.add(id);
        if (cy.getElementById(id).empty()) cy.add({ group: "edges", data: { id, source: `r${u}`, target: `r${v}` } });
        cy.getElementById(id).toggleClass("cycle", cycleEdges.has(`${u}-${v}`));
      }
      cy.elements().filter((e) => !keep.has(e.id())).remove();
    });
    if (frame.regions.length) cy.fit(undefined, 24);
  }

  /** Where the region is in the range image, lifted by its depth in the digraph (what is on top is
   * drawn above), nudged sideways off vertices already placed. */
  private place(frame: Frame): Map<number, { x: number; y: number }> {
    const above = new Map<number, number[]>();
    for (const [u, v] of frame.edges) above.set(v, [...(above.get(v) ?? []), u]);
    const level = new Map<number, number>();
    const depth = (id: number, seen: Set<number>): number => {
      if (level.has(id)) return level.get(id)!;
      if (seen.has(id)) return 0;
      seen.add(id);
      const ups = above.get(id) ?? [];
      const d = ups.length ? 1 + Math.max(...ups.map((u) => depth(u, seen))) : 0;
      level.set(id, d);
      return d;
    };
    const out = new Map<number, { x: number; y: number }>();
    const sorted = [...frame.regions].sort((a, b) => a.id - b.id);
    for (const r of sorted) {
      const p = { x: r.image_centroid[0]! * 1.6, y: r.image_centroid[1]! * 1.6 + 45 * depth(r.id, new Set()) };
      for (let k = 0; k < 20 && [...out.values()].some((q) => Math.abs(q.x - p.x) < 50 && Math.abs(q.y - p.y) < 34); k++) p.x += 52;
      out.set(r.id, p);
    }
    return out;
  }

  private select(region: number): void {
    this.cy.nodes().forEach((n) => { n.toggleClass("selected", Number(n.data("region")) === region); });
  }
}

export default { id: "digraph", place: { slot: "grid" }, mount: (root, page) => new DigraphPanel(root, page) } satisfies PanelModule;
