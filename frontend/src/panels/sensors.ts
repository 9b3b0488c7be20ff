// Sensor readings as charts over the step's action: sampled through it on the server (50 per simulated
// second), live while it runs, the whole trace once the step is made; simulation time on the x axis, the
// limits the actions compare each reading with as dashed lines. A reset or a new scene clears them.
import "./sensors.css";
import type { Frame, Intent, SensorSamples, Threshold } from "../generated/messages";
import type { Panel, PanelModule } from "../panel";

const UNITS: Record<string, string> = {
  wrist_force: "N", wrist_torque: "N m", jaw_force_left: "N", jaw_force_right: "N", opening: "m",
  vacuum: "kPa", weight: "N",
};
/** A chart's size in CSS px: its box's width, a height and axis in rem, so its text is as large as the
 * panel's (readable when presenting too: the canvas is drawn at its CSS size, never scaled). */
function chartSize(c: HTMLCanvasElement): { W: number; H: number; AXIS: number; font: number } {
  const rem = parseFloat(getComputedStyle(document.documentElement).fontSize) || 13;
  const W = Math.round(c.clientWidth) || 300;
  return { W, H: Math.round(5 * rem), AXIS: Math.round(1.1 * rem), font: Math.round(0.85 * rem) };
}

export interface Trace { step: number; times: number[]; readings: Record<string, number[]>; thresholds: Threshold[] }

const empty = (step: number): Trace => ({ step, times: [], readings: {}, thresholds: [] });

class SensorsPanel implements Panel {
  private canvases = new Map<string, HTMLCanvasElement>();
  private host: HTMLElement;
  private caption: HTMLElement;
  private key = "";
  private last: Frame | null = null;
  /** What the charts show (public: the e2e tests read it). */
  trace: Trace = empty(0);
  live = false;

  constructor(private root: HTMLElement) {
    this.caption = root.appendChild(document.createElement("div"));
    this.caption.id = "sensors-caption";
    this.caption.className = "muted";
    this.host = root.appendChild(document.createElement("div"));
    this.host.id = "charts";
  }

  /** The step's whole trace; a reset, another scene or seed clears the charts. */
  frame(f: Frame, previous: Frame | null): void {
    const key = `${f.scene}:${f.seed}`;
    if (key !== this.key || (previous && f.step === 0 && previous.step !== 0)) this.clear();
    this.key = key;
    this.last = f;
    // Inside an action (held, or a frame of the step before it): the live samples go on.
    if (f.held || (this.live && f.step < this.trace.step)) return;
    const t = f.sensor_trace;
    this.live = false;
    this.trace = t ? { step: f.step, times: t.times, readings: t.readings, thresholds: t.thresholds } : empty(f.step);
    this.caption.textContent = t ? `step ${f.step}: ${f.request.kind ?? ""}, ${t.times.length} samples over ` +
      `${(t.times[t.times.length - 1] ?? 0).toFixed(2)} s of simulation` : `step ${f.step}: no action`;
    this.redraw();
  }

  /** Samples of the action under way: a new step's first batch starts a new trace. */
  sensorSamples(m: SensorSamples): void {
    if (!this.live || m.step !== this.trace.step || m.first === 0) {
      this.trace = { ...empty(m.step), thresholds: m.thresholds };
      this.live = true;
    }
    if (m.first !== this.trace.times.length) return;  // a gap (the page was behind): the frame fills it
    this.trace.times.push(...m.times);
    for (const [k, v] of Object.entries(m.readings)) (this.trace.readings[k] ??= []).push(...v);
    if (m.thresholds.length) this.trace.thresholds = m.thresholds;
    this.caption.textContent = `step ${m.step}: live, ${this.trace.times.length} samples`;
    this.redraw();
  }

  /** An action abandoned mid-way: back to the trace of the step shown. */
  intent(i: Intent): void {
    if (!i.action && this.live && i.step < this.trace.step && this.last) {
      this.live = false;
      this.frame(this.last, this.last);
    }
  }

  shown(): void {
    this.redraw();
  }

  private clear(): void {
    this.trace = empty(0);
    this.live = false;
    this.host.textContent = "";
    this.canvases.clear();
    this.caption.textContent = "";
  }

  private redraw(): void {
    if (this.root.hidden) return;  // drawn when the tab is shown
    for (const [k, s] of Object.entries(this.trace.readings)) this.draw(k, s);
  }

  private draw(name: string, s: number[]): void {
    let c = this.canvases.get(name);
    if (!c) {
      const box = document.createElement("div");
      box.className = "chart";
      box.dataset.sensor = name;
      box.innerHTML = `<span class="name"></span>`;
      c = document.createElement("canvas");
      box.appendChild(c);
      this.host.appendChild(box);
      this.canvases.set(name, c);
    }
    const { W, H, AXIS, font } = chartSize(c);
    if (c.width !== W) c.width = W;
    if (c.height !== H) c.height = H;
    const times = this.trace.times;
    const limits = this.trace.thresholds.filter((t) => t.sensor === name);
    const unit = UNITS[name] ? ` ${UNITS[name]}` : "";
    const fmt = (v: number): string => (Math.abs(v) < 5e-4 ? "0" : Number(v.toPrecision(3)).toString());
    const lo0 = s.length ? Math.min(...s) : 0, hi0 = s.length ? Math.max(...s) : 1;
    // The axis covers the readings and the limits near them (a rating far above every reading would
    // flatten the curve: it is drawn only when within twice the range read).
    const near = limits.filter((t) => t.value <= Math.max(hi0 * 2, hi0 + 1) && t.value >= lo0 - Math.abs(lo0));
    const lo = Math.min(lo0, ...near.map((t) => t.value)), hi = Math.max(hi0, ...near.map((t) => t.value));
    const span = hi - lo || 1;
    const t1 = times[times.length - 1] ?? 1;
    const label = c.parentElement!.querySelector(".name")!;
    label.textContent = `${name}: ${s.length ? fmt(s[s.length - 1]!) : "–"}${unit}  (${fmt(lo0)} … ${fmt(hi0)})`;
    const g = c.getContext("2d")!;
    const plotH = H - AXIS;
    const x = (t: number): number => (t / (t1 || 1)) * (W - 2) + 1;
    const y = (v: number): number => plotH - 3 - ((v - lo) / span) * (plotH - 6);
    g.clearRect(0, 0, W, H);
    g.font = `${font}px sans-serif`;
    g.fillStyle = "#6b7280";
    g.strokeStyle = "#d1d5db";
    g.beginPath();
    g.moveTo(0, plotH + 0.5);
    g.lineTo(W, plotH + 0.5);
    g.stroke();
    for (const f of [0, 0.25, 0.5, 0.75, 1]) {  // the time axis, seconds of simulation
      const tx = x(f * t1);
      g.fillRect(tx, plotH, 1, 3);
      g.textAlign = f === 0 ? "left" : f === 1 ? "right" : "center";
      g.fillText(`${(f * t1).toFixed(t1 < 2 ? 2 : 1)} s`, tx, H - 1);
    }
    g.setLineDash([4, 3]);
    g.strokeStyle = "#dc2626";
    g.textAlign = "right";
    for (const t of near) {
      g.beginPath();
      g.moveTo(0, y(t.value));
      g.lineTo(W, y(t.value));
      g.stroke();
      g.fillStyle = "#dc2626";
      g.fillText(`${t.label} ${fmt(t.value)}`, W - 2, y(t.value) - 2);
    }
    g.setLineDash([]);
    c.dataset.limits = near.map((t) => t.label).join(",");
    g.strokeStyle = "#3b6fd6";
    g.lineWidth = 1.5;
    g.beginPath();
    s.forEach((v, i) => {
      const px = x(times[i] ?? 0), py = y(v);
      if (i === 0) g.moveTo(px, py); else g.lineTo(px, py);
    });
    g.stroke();
    g.lineWidth = 1;
  }
}

export default { id: "sensors", place: { slot: "tab", label: "Sensors" }, mount: (root) => new SensorsPanel(root) } satisfies PanelModule;
