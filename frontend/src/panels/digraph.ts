// The On-Top-Of digraph (edge u -> v: region u on top of v) and the scene state. Vertices sit where the
// region is in the range image, so the layout stays put as edges come and go; edges bend around the
// vertices they would pass under (routing.ts); a click selects the region; labels stay readable (graphs.ts).
import "./digraph.css";
import cytoscape from "cytoscape";
import { byId } from "../dom";
import type { Frame } from "../generated/messages";
import type { Page, Panel, PanelModule } from "../panel";
import { SHAPE_COLOURS } from "../colormap";
import { fitReadable, textWidth } from "../graphs";
import { onViewChange } from "../presentation";
import { route, segments, type Vertex } from "../routing";

/** Model px of the vertices' labels. */
const FONT = 12;
const HEIGHT = 30;
/** Offsets from where a region is to try for its vertex, nearest first. */
const NEAR: [number, number][] = (() => {
  const out: [number, number][] = [];
  for (let i = -6; i <= 6; i++) for (let j = -6; j <= 6; j++) out.push([i * 38, j * (HEIGHT + 10)]);
  return out.sort((a, b) => Math.hypot(a[0], a[1] * 1.4) - Math.hypot(b[0], b[1] * 1.4));
})();

const LEGEND = Object.entries(SHAPE_COLOURS).map(([shape, colour]) => `<i style="background:${colour}"></i>${shape}`).join(" ");
const MARKUP = `<h2>On-Top-Of digraph <span id="scene-state" class="big-state" title="The scene state of this Look">–</span>
    <span class="muted legend" title="An edge u → v: region u lies on top of v">${LEGEND}
    · <b style="color:#1d6b2f">double border</b>: top-most · <b style="color:#c81e1e">red</b>: in a cycle</span></h2>
  <div id="digraph" class="cy"></div>`;

export class DigraphPanel implements Panel {
  cy: cytoscape.Core;
  private key = "";
  private sceneState: HTMLElement;

  constructor(root: HTMLElement, private page: Page) {
    root.innerHTML = MARKUP;
    this.sceneState = byId(root, "scene-state");
    const el = byId(root, "digraph");
    new ResizeObserver(() => { this.cy.resize(); this.refit(); }).observe(el);
    onViewChange(() => this.refit());
    this.cy = cytoscape({
      container: el,
      userPanningEnabled: true,
      userZoomingEnabled: true,
      boxSelectionEnabled: false,
      autoungrabify: true,
      maxZoom: 3,
      style: [
        { selector: "node", style: { label: "data(label)", "background-color": "data(colour)", color: "#1d2330",
          "font-size": FONT, "text-valign": "center", "text-halign": "center", width: "data(w)", height: HEIGHT, shape: "round-rectangle",
          "border-width": 1, "border-color": "#394257", "text-outline-color": "#fff", "text-outline-width": 2 } },
        { selector: "node.top", style: { "border-width": 4, "border-color": "#1d6b2f", "border-style": "double" } },
        { selector: "node.cycle", style: { "background-blacken": 0.2, "border-color": "#c81e1e", "border-width": 3 } },
        { selector: "node.selected", style: { "overlay-color": "#ffd600", "overlay-opacity": 0.45, "overlay-padding": 6 } },
        { selector: "edge", style: { width: 2, "line-color": "#8892a6", "target-arrow-color": "#8892a6",
          "target-arrow-shape": "triangle", "curve-style": "unbundled-bezier", "control-point-distances": "data(bend)",
          "control-point-weights": 0.5, "edge-distances": "node-position" } },
        { selector: "edge.routed", style: { "curve-style": "round-segments", "segment-radii": [8],
          "segment-weights": ((e: cytoscape.EdgeSingular) => e.data("weights")) as unknown as number,
          "segment-distances": ((e: cytoscape.EdgeSingular) => e.data("distances")) as unknown as number } },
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

  /** Fit the graph, labels readable; a graph larger than the panel keeps the selected region in view. */
  refit(): void {
    if (this.cy.nodes().empty()) return;
    const selected = this.cy.nodes(".selected");
    fitReadable(this.cy, FONT, 24, undefined, selected.nonempty() ? selected.first() : null);
  }

  /** Draw `frame`'s digraph now (frames draw it in the next animation frame); the e2e tests call it. */
  draw(frame: Frame): void {
    this.update(frame, this.page.state.selectedRegion);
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
        const label = `${r.id}:${r.shape}`;
        const data = { id, region: r.id, object: r.object_id, label, w: Math.ceil(textWidth(label, FONT)) + 12,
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
      const vertices: Vertex[] = frame.regions.map((r) => {
        const n = cy.getElementById(`r${r.id}`);
        return { id: `r${r.id}`, ...placed.get(r.id)!, w: Number(n.data("w")), h: HEIGHT };
      });
      const arcs = frame.edges.map(([u, v]) => ({ id: `e${u}-${v}`, source: `r${u}`, target: `r${v}` }));
      const routes = route(vertices, arcs);
      const at = new Map(vertices.map((v) => [v.id, v]));
      for (const a of arcs) {
        keep.add(a.id);
        const r = routes.get(a.id) ?? { bend: 0 };
        const path = "waypoints" in r ? segments(at.get(a.source)!, at.get(a.target)!, r.waypoints) : { weights: [0.5], distances: [0] };
        const data = { id: a.id, source: a.source, target: a.target, bend: "bend" in r ? r.bend : 0, ...path };
        const e = cy.getElementById(a.id);
        if (e.empty()) cy.add({ group: "edges", data });
        else e.data(data);
        const edge = cy.getElementById(a.id);
        edge.toggleClass("cycle", cycleEdges.has(a.id.slice(1)));
        edge.toggleClass("routed", "waypoints" in r);
      }
      cy.elements().filter((e) => !keep.has(e.id())).remove();
    });
    this.refit();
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
    const free = (p: { x: number; y: number }): boolean =>
      ![...out.values()].some((q) => Math.abs(q.x - p.x) < 72 && Math.abs(q.y - p.y) < HEIGHT + 8);
    for (const r of sorted) {
      const want = { x: r.image_centroid[0]! * 1.3, y: r.image_centroid[1]! * 1.3 + 30 * depth(r.id, new Set()) };
      // The nearest free place to where the region is (the old nudge went right only, and 20 regions made a
      // graph three times as wide as the tray).
      const spot = NEAR.map(([dx, dy]) => ({ x: want.x + dx, y: want.y + dy })).find(free) ?? want;
      out.set(r.id, spot);
    }
    return out;
  }

  private select(region: number): void {
    this.cy.nodes().forEach((n) => { n.toggleClass("selected", Number(n.data("region")) === region); });
  }
}

export default { id: "digraph", place: { slot: "grid" }, mount: (root, page) => new DigraphPanel(root, page) } satisfies PanelModule;
