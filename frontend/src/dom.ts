// Small DOM helpers the panels share.

/** The element `#id` under `root`; an error naming it when the markup lacks it. */
export function byId<T extends HTMLElement = HTMLElement>(root: ParentNode, id: string): T {
  const el = root.querySelector<T>(`#${CSS.escape(id)}`);
  if (!el) throw new Error(`#${id} missing`);
  return el;
}

/** `s` safe inside HTML text and attribute values. */
export function esc(s: string): string {
  return s.replace(/[&<>"]/g, (c) => ({ "&": "&amp;", "<": "&lt;", ">": "&gt;", '"': "&quot;" })[c]!);
}
