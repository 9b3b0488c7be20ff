// The On-Top-Of digraph (edge u -> v: region u on top of v). Vertices sit where the region is in the range
// image, so the layout stays put as edges come and go.
import cytoscape from "cytoscape";
import type { Frame } from "./generated/messages";
import { SHAPE_COLOURS } from "./colormap";

export class DigraphView {
  cy: cytoscape.Core;
  private key = "";

  constructor(el: HTMLElement, onPick: (region: number, object: number) => void) {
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
      onPick(Number(n.data("region")), Number(n.data("object")));
    });
  }

  update(frame: Frame, selectedRegion: number): void {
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

  select(region: number): void {
    this.cy.nodes().forEach((n) => { n.toggleClass("selected", Number(n.data("region")) === region); });
  }
}
