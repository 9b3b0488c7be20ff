// The automaton's layout: its states on an ellipse shaped like the panel, the failure states on a second,
// larger one around it. On a convex curve no edge between two states passes through a third; the rings
// grow until no two vertices overlap (the old columns of failure states put some on top of each other, and
// cytoscape could not draw the edges between them).
import type cytoscape from "cytoscape";

const ORDER = ["start", "scene", "goal", "stopped", "any"];
const GAP = 6;

interface Box { x: number; y: number; w: number; h: number }

function overlaps(a: Box, b: Box): boolean {
  return Math.abs(a.x - b.x) * 2 < a.w + b.w + 2 * GAP && Math.abs(a.y - b.y) * 2 < a.h + b.h + 2 * GAP;
}

/** Positions of `sizes` around an ellipse with radii (rx, ry), evenly by arc length (evenly by angle crowds
 * the ends of a wide ellipse), the first at the left (then `phase` of a step further), clockwise. */
function around(sizes: readonly { w: number; h: number }[], rx: number, ry: number, phase = 0): Box[] {
  const n = Math.max(1, sizes.length);
  const steps = 720;
  const angle = (k: number): number => Math.PI - (2 * Math.PI * k) / steps;
  const point = (t: number): { x: number; y: number } => ({ x: rx * Math.cos(t), y: -ry * Math.sin(t) });
  const length = [0];
  for (let k = 1; k <= steps; k++) {
    const a = point(angle(k - 1)), b = point(angle(k));
    length.push(length[k - 1]! + Math.hypot(b.x - a.x, b.y - a.y));
  }
  const total = length[steps]!;
  return sizes.map((s, i) => {
    const want = (((i + phase) / n) % 1) * total;
    let k = 0;
    while (k < steps && length[k + 1]! < want) k++;
    const p = point(angle(k));
    return { x: p.x, y: p.y, w: s.w, h: s.h };
  });
}

/** Radii for `sizes` on an ellipse of aspect `aspect` (width / height) where no two boxes overlap, nor any
 * box one of `inside`. */
function grow(sizes: readonly { w: number; h: number }[], aspect: number, start: number, inside: Box[] = [],
  phase = 0): Box[] {
  let ry = start;
  for (let k = 0; k < 80; k++, ry *= 1.05) {
    const boxes = around(sizes, ry * aspect, ry, phase);
    const clash = boxes.some((a, i) => boxes.some((b, j) => j > i && overlaps(a, b)) || inside.some((b) => overlaps(a, b)));
    if (!clash) return boxes;
  }
  return around(sizes, ry * aspect, ry, phase);
}

/** Place every node of `cy`: the main ring (start, scene states, goal, stopped, "any state"), then the nodes
 * `outer` picks on a ring around it. `aspect` is the panel's width / height. */
export function ringLayout(cy: cytoscape.Core, outer: (n: cytoscape.NodeSingular) => boolean, aspect: number,
  nodeHeight: number): void {
  const a = Math.min(3, Math.max(1, aspect));
  const size = (n: cytoscape.NodeSingular): { w: number; h: number } => ({ w: Number(n.data("w")), h: nodeHeight });
  const rank = (n: cytoscape.NodeSingular): number => {
    const i = ORDER.indexOf(String(n.data("kind")));
    return i < 0 ? ORDER.length : i;
  };
  const inner = cy.nodes().filter((n) => !outer(n)).sort((x, y) => rank(x as cytoscape.NodeSingular) - rank(y as cytoscape.NodeSingular));
  const rest = cy.nodes().filter((n) => outer(n));
  const mainBoxes = grow(inner.map(size), a, nodeHeight);
  const ry = Math.max(...mainBoxes.map((b) => Math.abs(b.y) + b.h), nodeHeight * 2);
  // Between the inner ring's vertices (half a step of phase), so that the rings' edges cross less.
  const outerBoxes = rest.length ? grow(rest.map(size), a, ry + nodeHeight * 2, mainBoxes, 0.5) : [];
  cy.batch(() => {
    inner.forEach((n, i) => { n.position({ x: mainBoxes[i]!.x, y: mainBoxes[i]!.y }); });
    rest.forEach((n, i) => { n.position({ x: outerBoxes[i]!.x, y: outerBoxes[i]!.y }); });
    cy.edges().filter((e) => e.isLoop()).forEach((e) => { e.data(outwardLoop(e.source(), nodeHeight)); });
  });
}

/** A loop that points away from the ring's centre, just long enough to leave its (wide) vertex: cytoscape
 * cannot draw a loop whose ends fall inside the vertex, and a long one upwards made the graph tall. */
function outwardLoop(n: cytoscape.NodeSingular, h: number): { loopDirection: number; loopStep: number } {
  const p = n.position();
  const len = Math.hypot(p.x, p.y) || 1;
  const dx = p.x / len, dy = p.y / len;
  const w = Number(n.data("w"));
  const exit = Math.min(dx ? w / 2 / Math.abs(dx) : Infinity, dy ? h / 2 / Math.abs(dy) : Infinity);
  // Degrees clockwise from 12 o'clock, as cytoscape's loop-direction counts them (y points down).
  return { loopDirection: (Math.atan2(dx, -dy) * 180) / Math.PI, loopStep: exit + 22 };
}
