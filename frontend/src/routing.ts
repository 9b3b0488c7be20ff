// Edges of the On-Top-Of digraph that go around vertices. Vertices sit where their regions are in the range
// image, so a straight edge u -> w could pass under a vertex v and read as u -> v -> w, or, with an edge
// between v and u, as a two-cycle that is not there. An edge is drawn straight when it misses every other
// vertex, else bent (a quadratic curve) when a small bend misses them, else along the shortest path around
// them on a grid (a few straight segments). The two edges of a real two-cycle always bend, to opposite
// sides, so they read as two.

export interface Vertex { id: string; x: number; y: number; w: number; h: number }
export interface Arc { id: string; source: string; target: string }
type P = { x: number; y: number };

/** How an edge is drawn: a bend (cytoscape's control-point distance, 0: straight) or waypoints (segments). */
export type Route = { bend: number } | { waypoints: P[] };

const BENDS = [0, 28, -28, 56, -56, 90, -90];
const TWO_CYCLE = BENDS.filter((d) => d !== 0);
/** Clearance kept around the other vertices, model px. */
const MARGIN = 6;
const SAMPLES = 24;
const CELL = 6;

/** The control point of a curve from `a` to `b` bent by `d` (cytoscape's unbundled-bezier, weight 0.5:
 * positive `d` lies to the right of the direction a -> b, in screen coordinates y down). */
export function controlPoint(a: P, b: P, d: number): P {
  const dx = b.x - a.x, dy = b.y - a.y;
  const len = Math.hypot(dx, dy) || 1;
  return { x: (a.x + b.x) / 2 - (dy / len) * d, y: (a.y + b.y) / 2 + (dx / len) * d };
}

/** Points along the quadratic curve a -> c -> b (the ends left out). */
export function curve(a: P, c: P, b: P, n = SAMPLES): P[] {
  const out: P[] = [];
  for (let i = 1; i < n; i++) {
    const t = i / n, u = 1 - t;
    out.push({ x: u * u * a.x + 2 * t * u * c.x + t * t * b.x, y: u * u * a.y + 2 * t * u * c.y + t * t * b.y });
  }
  return out;
}

export function inside(p: P, v: Vertex, margin = MARGIN): boolean {
  return Math.abs(p.x - v.x) <= v.w / 2 + margin && Math.abs(p.y - v.y) <= v.h / 2 + margin;
}

/** Where the line from `v`'s centre towards `p` leaves `v`'s box: where cytoscape starts (or ends) an edge. */
export function exit(v: Vertex, p: P): P {
  const dx = p.x - v.x, dy = p.y - v.y;
  const t = Math.min(dx ? v.w / 2 / Math.abs(dx) : Infinity, dy ? v.h / 2 / Math.abs(dy) : Infinity, 1);
  return { x: v.x + dx * t, y: v.y + dy * t };
}

/** Whether the segment p -> q keeps clear of every vertex in `others`. */
function clear(p: P, q: P, others: readonly Vertex[]): boolean {
  const n = Math.max(2, Math.ceil(Math.hypot(q.x - p.x, q.y - p.y) / 3));
  for (let i = 0; i <= n; i++) {
    const x = p.x + ((q.x - p.x) * i) / n, y = p.y + ((q.y - p.y) * i) / n;
    if (others.some((v) => inside({ x, y }, v))) return false;
  }
  return true;
}

function hits(a: Vertex, b: Vertex, d: number, others: readonly Vertex[]): number {
  const c = controlPoint(a, b, d);
  const points = curve(exit(a, d ? c : b), c, exit(b, d ? c : a));
  return others.filter((v) => points.some((p) => inside(p, v))).length;
}

/** A binary min-heap of (priority, cell). */
class Heap {
  private items: [number, number][] = [];

  get size(): number { return this.items.length; }

  push(priority: number, value: number): void {
    const a = this.items;
    a.push([priority, value]);
    for (let i = a.length - 1; i > 0;) {
      const up = (i - 1) >> 1;
      if (a[up]![0] <= a[i]![0]) break;
      [a[up], a[i]] = [a[i]!, a[up]!];
      i = up;
    }
  }

  pop(): number {
    const a = this.items, top = a[0]![1], last = a.pop()!;
    if (a.length) {
      a[0] = last;
      for (let i = 0; ;) {
        const l = 2 * i + 1, r = l + 1;
        let m = i;
        if (l < a.length && a[l]![0] < a[m]![0]) m = l;
        if (r < a.length && a[r]![0] < a[m]![0]) m = r;
        if (m === i) break;
        [a[m], a[i]] = [a[i]!, a[m]!];
        i = m;
      }
    }
    return top;
  }
}

/** The shortest path from `a` to `b` around `others` on a grid (A*, 8 directions; cells other routes use
 * cost more, so edges spread out), pulled tight into a few waypoints; null when there is none. */
function around(a: Vertex, b: Vertex, others: readonly Vertex[], used: Map<number, number>, box: { x: number; y: number; w: number; h: number }): P[] | null {
  const cols = Math.ceil(box.w / CELL), rows = Math.ceil(box.h / CELL);
  const cell = (p: P): number => Math.min(rows - 1, Math.max(0, Math.floor((p.y - box.y) / CELL))) * cols +
    Math.min(cols - 1, Math.max(0, Math.floor((p.x - box.x) / CELL)));
  const centre = (k: number): P => ({ x: box.x + (k % cols + 0.5) * CELL, y: box.y + (Math.floor(k / cols) + 0.5) * CELL });
  const blocked = (k: number): boolean => others.some((v) => inside(centre(k), v));
  const start = cell(a), goal = cell(b);
  const g = new Map<number, number>([[start, 0]]), from = new Map<number, number>();
  const open = new Heap();
  open.push(0, start);
  const h = (k: number): number => { const p = centre(k), q = centre(goal); return Math.hypot(p.x - q.x, p.y - q.y); };
  const closed = new Set<number>();
  while (open.size) {
    const k = open.pop();
    if (k === goal) break;
    if (closed.has(k)) continue;
    closed.add(k);
    const r = Math.floor(k / cols), c = k % cols;
    for (const [dr, dc] of [[0, 1], [1, 0], [0, -1], [-1, 0], [1, 1], [1, -1], [-1, 1], [-1, -1]] as const) {
      const rr = r + dr, cc = c + dc;
      if (rr < 0 || cc < 0 || rr >= rows || cc >= cols) continue;
      const n = rr * cols + cc;
      if (closed.has(n) || (n !== goal && blocked(n))) continue;
      const cost = g.get(k)! + CELL * Math.hypot(dr, dc) * (1 + 0.5 * (used.get(n) ?? 0));
      if (cost < (g.get(n) ?? Infinity)) {
        g.set(n, cost);
        from.set(n, k);
        open.push(cost + h(n), n);
      }
    }
  }
  if (!from.has(goal)) return null;
  const path: P[] = [];
  for (let k: number | undefined = goal; k !== undefined && k !== start; k = from.get(k)) {
    path.unshift(centre(k));
    used.set(k, (used.get(k) ?? 0) + 1);
  }
  path.unshift({ x: a.x, y: a.y });
  path[path.length - 1] = { x: b.x, y: b.y };
  // Pull tight: from each kept point, on along the path while the next point is still in sight.
  const kept: P[] = [];
  const last = path.length - 1;
  let i = 0;
  while (i < last) {
    let j = i + 1;
    while (j < last && clear(path[i]!, path[j + 1]!, others)) j++;
    if (j < last) kept.push(path[j]!);
    i = j;
  }
  return kept;
}

/** How to draw every arc: straight when it misses every other vertex, else the smallest bend that does,
 * else waypoints around them (the bend with the fewest vertices under it when no path exists). */
export function route(vertices: readonly Vertex[], arcs: readonly Arc[]): Map<string, Route> {
  const at = new Map(vertices.map((v) => [v.id, v]));
  const pairs = new Set(arcs.map((a) => `${a.source}>${a.target}`));
  const out = new Map<string, Route>();
  const used = new Map<number, number>();
  const pad = 80;
  const xs = vertices.map((v) => v.x), ys = vertices.map((v) => v.y);
  const box = { x: Math.min(...xs) - pad, y: Math.min(...ys) - pad, w: Math.max(...xs) - Math.min(...xs) + 2 * pad,
    h: Math.max(...ys) - Math.min(...ys) + 2 * pad };
  for (const arc of arcs) {
    const a = at.get(arc.source), b = at.get(arc.target);
    if (!a || !b || a === b) { out.set(arc.id, { bend: 0 }); continue; }
    const others = vertices.filter((v) => v !== a && v !== b);
    const cycle = pairs.has(`${arc.target}>${arc.source}`);
    const reverse = cycle ? out.get(arcs.find((r) => r.source === arc.target && r.target === arc.source)?.id ?? "") : undefined;
    // The two edges of a two-cycle bend by the same signed distance: relative to their opposite directions,
    // that puts them on opposite sides.
    if (reverse && "bend" in reverse && hits(a, b, reverse.bend, others) === 0) { out.set(arc.id, reverse); continue; }
    const bend = (cycle ? TWO_CYCLE : BENDS).find((d) => hits(a, b, d, others) === 0);
    if (bend !== undefined) { out.set(arc.id, { bend }); continue; }
    const waypoints = around(a, b, others, used, box);
    if (waypoints && waypoints.length) { out.set(arc.id, { waypoints }); continue; }
    const fewest = [...BENDS].sort((x, y) => hits(a, b, x, others) - hits(a, b, y, others))[0]!;
    out.set(arc.id, { bend: fewest });
  }
  return out;
}

/** Waypoints as cytoscape's segment weights and distances along and across the line from `a` to `b`. */
export function segments(a: P, b: P, waypoints: readonly P[]): { weights: number[]; distances: number[] } {
  const dx = b.x - a.x, dy = b.y - a.y;
  const len2 = dx * dx + dy * dy || 1, len = Math.sqrt(len2);
  return {
    weights: waypoints.map((p) => ((p.x - a.x) * dx + (p.y - a.y) * dy) / len2),
    distances: waypoints.map((p) => ((p.x - a.x) * -dy + (p.y - a.y) * dx) / len),
  };
}
