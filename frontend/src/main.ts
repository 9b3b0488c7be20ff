// The workbench page: one websocket for live state, REST for controls, panels linked by one selection.
// The panels (panels/index.ts) build their own DOM; the page keeps the shared state and dispatches to them.
import "./style.css";
import { api, ApiError, clientId, setClientId } from "./api";
import { authorize } from "./auth";
import { mountAll } from "./layout";
import type { Page, Panel, Stats } from "./panel";
import { PANELS } from "./panels";
import { PROTOCOL_VERSION, type Frame, type LogEntry, type ServerMessage } from "./generated/messages";

const state = {
  frame: null as Frame | null,
  controller: null as string | null,
  selectedObject: 0,
  selectedRegion: 0,
  log: [] as LogEntry[],
  stats: { received: 0, frames: 0, images: 0, lastFrameAt: 0, highlight: [], offset: 0, rtt: Infinity } as Stats,
};

// Superseding messages wait here for the next animation frame; only the newest is drawn. (Range images go
// straight to the range panel's worker, which paints them off the main thread.)
const pending = { frame: null as Frame | null, log: false, scheduled: false };
let lastFired = 0;

const page: Page = { state, select: (objectId, regionId) => select(objectId, regionId), control, say };
const mounted = mountAll(PANELS, page);
let ws: WebSocket | null = null;

/** Call a hook on every panel, in registry order. A panel that throws is reported and the others still
 * run: one broken panel must not stop the page drawing, nor acknowledging to the server. */
function each(call: (panel: Panel) => void): void {
  for (const m of mounted) {
    try { call(m.panel); } catch (e) { reportError(e); }
  }
}

// Exposed for the end-to-end tests and the benchmark: the state, every panel by its id, and where each is.
const exposed: Record<string, unknown> = { state, clientId: "",
  panels: mounted.map((m) => ({ id: m.module.id, slot: m.module.place.slot })),
  ...Object.fromEntries(mounted.map((m) => [m.module.id, m.panel])) };
(window as unknown as Record<string, unknown>).heapseg = exposed;

function say(text: string, error = false): void {
  each((p) => p.notice?.(text, error));
}

function select(objectId: number, regionId: number, send = true): void {
  state.selectedObject = objectId;
  state.selectedRegion = regionId || (state.frame?.regions.find((r) => r.object_id === objectId && objectId)?.id ?? 0);
  each((p) => p.selection?.(state.selectedObject, state.selectedRegion));
  if (send && ws?.readyState === WebSocket.OPEN) {
    ws.send(JSON.stringify({ type: "selection", object_id: objectId, region_id: state.selectedRegion, source: clientId }));
  }
}

function onFrame(f: Frame): void {
  const previous = state.frame;
  const first = previous === null;
  const newLook = !first && (f.step !== previous.step || f.scene !== previous.scene || f.seed !== previous.seed);
  state.frame = f;
  state.stats.lastFrameAt = performance.now();
  // Region ids are per Look: after a new one, the selection follows its object (or is cleared), so that a
  // manual pick or push acts on what the user selected, not on whatever has that id now.
  if (newLook && (state.selectedObject || state.selectedRegion)) {
    const r = state.selectedObject ? f.regions.find((x) => x.object_id === state.selectedObject) : undefined;
    state.selectedRegion = r?.id ?? 0;
    each((p) => p.selection?.(state.selectedObject, state.selectedRegion));
  }
  each((p) => p.frame?.(f, previous));
  document.body.dataset.held = f.held ? `${f.held.state}:${f.held.primitive}@${f.held.sim_time.toFixed(3)}` : "";
  document.body.dataset.running = String(f.running);
  document.body.dataset.automatonState = f.automaton_state;
  document.body.dataset.step = String(f.step);
}

function schedule(): void {
  if (pending.scheduled) return;
  pending.scheduled = true;
  requestAnimationFrame(render);
}

/** One animation frame: draw the newest frame and range image, then tell the server what was handled. */
function render(): void {
  pending.scheduled = false;
  const f = pending.frame;
  pending.frame = null;
  if (f) onFrame(f);
  if (pending.log) {
    pending.log = false;
    each((p) => p.log?.(state.log));
  }
  const fired = f && f.fired_at > 0 && f.fired_at !== lastFired ? f.fired_at : 0;
  if (fired) lastFired = fired;
  // Right after this frame is painted (a task queued from the animation frame runs after its paint).
  setTimeout(() => {
    if (fired) {
      state.stats.highlight.push(Date.now() / 1000 + state.stats.offset - fired);
      if (state.stats.highlight.length > 500) state.stats.highlight.shift();
    }
    if (ws?.readyState === WebSocket.OPEN) ws.send(JSON.stringify({ type: "ack", received: state.stats.received }));
  }, 0);
}

function ping(): void {
  if (ws?.readyState === WebSocket.OPEN) ws.send(JSON.stringify({ type: "ping", t: Date.now() / 1000 }));
}

function onPong(t: number, serverTime: number): void {
  const now = Date.now() / 1000;
  const rtt = now - t;
  if (rtt <= state.stats.rtt) {
    state.stats.rtt = rtt;
    state.stats.offset = serverTime - (t + now) / 2;
  }
}

function dispatch(m: ServerMessage): void {
  switch (m.type) {
    case "hello":
      setClientId(m.client_id);
      exposed.clientId = m.client_id;
      state.controller = m.controller;
      ws?.send(JSON.stringify({ type: "client_hello", protocol: PROTOCOL_VERSION }));
      renderLease();
      break;
    case "frame": pending.frame = m; state.stats.frames += 1; break;
    case "diagram": each((p) => p.diagram?.(m.diagram, m)); break;
    case "log":
      state.log.push(m);
      if (m.kind === "breakpoint") say(m.text);  // the run stopped: say why where the user looks
      pending.log = true; break;
    case "log_reset": state.log = m.entries; pending.log = true; break;
    case "lease": leaseChanged(m.controller); break;
    case "selection": if (m.source !== clientId) select(m.object_id, m.region_id, false); break;
    case "error": say(m.message, true); break;
    case "range_image": break;  // binary: see connect()
    case "pong": onPong(m.t, m.server_time); break;
    case "intent": each((p) => p.intent?.(m)); break;
    case "sensor_samples": each((p) => p.sensorSamples?.(m)); break;
  }
}

function leaseChanged(controller: string | null): void {
  const before = state.controller;
  state.controller = controller;
  renderLease();
  if (controller === before || !clientId) return;
  if (controller === clientId) say("This tab took control of the session: other tabs now only watch.");
  else if (before === clientId && controller) say(`Tab ${controller} took control: this tab now only watches (“Take control” to take it back).`, true);
}

function renderLease(): void {
  const mine = state.controller === clientId;
  each((p) => p.lease?.(state.controller, mine));
  document.body.dataset.lease = state.controller === null ? "free" : mine ? "mine" : "other";
}

function connect(): void {
  const proto = location.protocol === "https:" ? "wss" : "ws";
  ws = new WebSocket(`${proto}://${location.host}/ws`);
  ws.binaryType = "arraybuffer";
  ws.onopen = () => {
    each((p) => p.connection?.(true));
    state.stats.rtt = Infinity;
    for (let i = 0; i < 5; i++) setTimeout(ping, 100 * i);
  };
  ws.onclose = () => {
    each((p) => p.connection?.(false));
    setTimeout(connect, 1000);
  };
  ws.onmessage = (ev) => {
    state.stats.received += 1;
    if (typeof ev.data === "string") dispatch(JSON.parse(ev.data) as ServerMessage);
    else {
      state.stats.images += 1;
      each((p) => p.rangeBuffer?.(ev.data as ArrayBuffer));
    }
    // Every message is drawn (if it draws anything) and acknowledged from the next animation frame, those
    // that paint nothing (pong, lease, diagram) too: else a window of them left the server waiting for an
    // ack until its timeout (1 s).
    schedule();
  };
}

/** POST a control; false (and the reason shown) when the server refused it. */
async function control(path: string, body: unknown = {}): Promise<boolean> {
  try {
    await api("POST", `/api/session/${path}`, body);
    say("");
    return true;
  } catch (e) {
    if (e instanceof ApiError && e.status === 409) say(`${e.message} — use “Take control”`, true);
    else say((e as Error).message, true);
    return false;
  }
}

async function start(): Promise<void> {
  await authorize();
  connect();
  setInterval(ping, 5000);
  each((p) => p.start?.());
}

void start();
