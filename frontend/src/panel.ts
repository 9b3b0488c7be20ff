// The one interface every panel of the page implements, and what the page gives panels in return.
// A panel is a file `panels/<name>.ts` whose default export is its `PanelModule`; its line in ORDER
// (`panels/index.ts`) puts it on the page: the layout makes its root where `place` says, `mount` builds its
// DOM (and imports its CSS) there, and the page calls the hooks it defines.
import type { Diagram, DiagramMsg, Frame, Intent, LogEntry, SensorSamples } from "./generated/messages";

/** Where a panel's root goes. Within a slot, panels follow the registry's order. */
export type Place =
  /** Inline in the header bar. */
  | { readonly slot: "bar" }
  /** A `section.panel#panel-<id>` of the grid; the panel's own CSS gives its grid row and column. */
  | { readonly slot: "grid" }
  /** A `div.tab#tab-<id>` of the side column, shown by a tab button with `label`. */
  | { readonly slot: "tab"; readonly label: string }
  /** Inline in the footer under the grid. */
  | { readonly slot: "footer" };

/** The automaton of the session's strategy, as the server's `diagram` message carries it. */
export type { Diagram };

export interface Stats {
  /** Messages handled (acknowledged to the server for flow control). */
  received: number;
  frames: number;
  /** Range images handed to the panels (the range panel counts those it painted). */
  images: number;
  lastFrameAt: number;
  /** Seconds from the server firing a transition to the page painting its highlight (server clock). */
  highlight: number[];
  /** Server clock minus this page's clock, from the ping with the shortest round trip. */
  offset: number;
  rtt: number;
}

/** What every panel may read: the session as this tab last saw it. Only the page writes it. */
export interface PageState {
  readonly frame: Frame | null;
  /** The client id of the tab that controls the session (null: nobody). */
  readonly controller: string | null;
  readonly selectedObject: number;
  readonly selectedRegion: number;
  readonly log: readonly LogEntry[];
  readonly stats: Readonly<Stats>;
}

/** What the page offers every panel. */
export interface Page {
  readonly state: PageState;
  /** Select an object (0: none) and the region showing it (0: its region in the current Look, if any);
   * every panel and every other tab follow. */
  select(objectId: number, regionId: number): void;
  /** POST a session control (`/api/session/<path>`); false, with the reason shown, when refused. */
  control(path: string, body?: unknown): Promise<boolean>;
  /** Show a line to the user (a notice for every panel). */
  say(text: string, error?: boolean): void;
}

/** A mounted panel: every hook is optional; the page calls those defined, in registry order. */
export interface Panel {
  /** The page may use the server now (after the access token, if one is asked for): load what to show. */
  start?(): void;
  /** A new frame; `previous` is the one shown before (null: this is the first). */
  frame?(frame: Frame, previous: Frame | null): void;
  /** A range_image message as it arrived (zlib-compressed msgpack, undecoded: the range panel's worker
   * inflates and decodes it off the main thread). The buffer is the panel's: it may transfer it. */
  rangeBuffer?(data: ArrayBuffer): void;
  /** What the robot is doing now (`action` "": nothing). */
  intent?(intent: Intent): void;
  /** Sensor readings sampled while an action runs (the step's frame then carries the whole trace). */
  sensorSamples?(samples: SensorSamples): void;
  /** The event log changed: every entry kept so far. */
  log?(entries: readonly LogEntry[]): void;
  /** The selection changed (in this tab or another). */
  selection?(objectId: number, regionId: number): void;
  /** The session's strategy, drawn as an automaton (on connect and when a strategy is applied); `message`
   * also carries its text and the strategy applied to take over at the next Look. */
  diagram?(diagram: Diagram, message: DiagramMsg): void;
  /** Who controls the session changed; `mine`: this tab does. */
  lease?(controller: string | null, mine: boolean): void;
  /** The websocket opened (true) or closed (false). */
  connection?(open: boolean): void;
  /** A line for the user: a control refused, a file saved, why the run stopped. */
  notice?(text: string, error: boolean): void;
  /** The panel's tab was shown: redraw what was skipped while hidden, remeasure. */
  shown?(): void;
}

export interface PanelModule {
  /** Unique; names the root (`panel-<id>`, `tab-<id>`) and the panel in `window.heapseg`. */
  readonly id: string;
  readonly place: Place;
  /** Build the panel's DOM inside `root` (already placed); no server calls yet (see `start`). */
  mount(root: HTMLElement, page: Page): Panel;
}
