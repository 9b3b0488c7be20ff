// What the two graph panels (automaton, digraph) share: labels measured to size their vertices, and a fit
// that never shrinks a label below what can be read. Fitting a big graph into a small panel made labels a
// few pixels tall, and browser zoom did not help (the graph refitted to the same size in CSS px): the zoom
// is now at least `labelFloor() / font size`, and a graph larger than its panel is panned, not shrunk.
import type cytoscape from "cytoscape";
import { labelFloor } from "./presentation";

const canvas = document.createElement("canvas").getContext("2d");

/** The width of `text` in px at `size` px (the labels' font: cytoscape's default family). */
export function textWidth(text: string, size: number, weight = "normal"): number {
  if (!canvas) return text.length * size * 0.6;
  canvas.font = `${weight} ${size}px Helvetica Neue, Helvetica, sans-serif`;
  return canvas.measureText(text).width;
}

/** The zoom at which a label of `fontSize` (model px) renders at the floor. */
export function readableZoom(fontSize: number): number {
  return labelFloor() / fontSize;
}

/** Fit `eles` (default: every visible element) into the panel, but never below the readable zoom; when the
 * graph is then larger than the panel, `focus` (if given and shown) is brought into view. */
export function fitReadable(cy: cytoscape.Core, fontSize: number, padding: number,
  eles?: cytoscape.CollectionArgument, focus?: cytoscape.NodeSingular | null): void {
  const shown = eles ?? cy.elements(":visible");
  if (!cy.width() || !cy.height() || shown.empty()) return;
  cy.fit(shown, padding);
  const min = readableZoom(fontSize);
  if (cy.zoom() >= min) return;
  cy.zoom(min);
  cy.center(shown);
  if (focus) keepInView(cy, focus);
}

/** Pan as little as brings `node` (with `margin` around it) into the panel, when it is outside. */
export function keepInView(cy: cytoscape.Core, node: cytoscape.NodeSingular, margin = 12): void {
  if (node.empty() || !node.visible()) return;
  const b = node.renderedBoundingBox({ includeLabels: true });
  const dx = b.x1 < margin ? margin - b.x1 : b.x2 > cy.width() - margin ? cy.width() - margin - b.x2 : 0;
  const dy = b.y1 < margin ? margin - b.y1 : b.y2 > cy.height() - margin ? cy.height() - margin - b.y2 : 0;
  if (dx || dy) cy.panBy({ x: dx, y: dy });
}
