// Every panel of the page. A panel is a file here, `<name>.ts`, whose default export is its PanelModule
// (id: <name>); ORDER lists the names in page order within each slot. Adding a panel: its file, its line.
import type { PanelModule } from "../panel";

const ORDER = [
  "title", // the header bar, left to right
  "run",
  "scene",
  "lease",
  "present",
  "help",
  "view3d", // the grid (each panel's CSS places it)
  "range",
  "digraph",
  "automaton",
  "log", // the side column's tabs, the first shown
  "editor",
  "sensors",
  "tools",
  "summary",
  "truth",
  "export",
  "timeline", // the footer
  "status",
];

/** The panels `files` holds (by path, `./<name>.ts`) in `order`; an error naming the file when one is not
 * listed, a listed one has no file, or a file's id is not its name. */
export function registry(files: Record<string, PanelModule>, order: readonly string[]): PanelModule[] {
  const byName = new Map(Object.entries(files).map(([path, m]) => [path.replace(/^\.\/(.*)\.ts$/, "$1"), m]));
  const unlisted = [...byName.keys()].filter((name) => !order.includes(name));
  if (unlisted.length) throw new Error(`panels/index.ts: ${unlisted.map((n) => `panels/${n}.ts`).join(", ")} not in ORDER`);
  return order.map((name) => {
    const m = byName.get(name);
    if (!m) throw new Error(`panels/index.ts: ORDER lists "${name}", but panels/${name}.ts has no default export`);
    if (m.id !== name) throw new Error(`panels/${name}.ts: its id is "${m.id}", not its file name "${name}"`);
    return m;
  });
}

export const PANELS = registry(import.meta.glob<PanelModule>(["./*.ts", "!./index.ts"], { eager: true, import: "default" }), ORDER);
