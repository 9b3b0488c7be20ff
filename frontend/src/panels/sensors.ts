// Sensor readings as small live charts (one canvas per sensor, the last 120 readings: one per step, or per
// primitive while an action is held), each with its unit and the range it spans.
import "./sensors.css";
import type { Frame } from "../generated/messages";
import type { Panel, PanelModule } from "../panel";

const UNITS: Record<string, string> = {
  wrist_force: "N", wrist_torque: "N m", jaw_force_left: "N", jaw_force_right: "N", opening: "m",
  vacuum: "kPa", weight: "N",
};

class SensorsPanel implements Panel {
  private series = new Map<string, number[]>();
  private canvases = new Map<string, HTMLCanvasElement>();
  private host: HTMLElement;

  constructor(private root: HTMLElement) {
    this.host = root.appendChild(document.createElement("div"));
    this.host.id = "charts";
  }

  /** Record the frame's readings (the held primitive's, while an action is held); draw only when visible. */
  frame(f: Frame): void {
    const values = f.held?.readings ?? f.sensors;
    for (const [k, v] of Object.entries(values)) {
      const s = this.series.get(k) ?? [];
      s.push(v);
      if (s.length > 120) s.shift();
      this.series.set(k, s);
      if (!this.root.hidden) this.draw(k, s);
    }
  }

  /** Draw every series: what came while the tab was hidden was only recorded. */
  shown(): void {
    for (const [k, s] of this.series) this.draw(k, s);
  }

  private draw(name: string, s: number[]): void {
    let c = this.canvases.get(name);
    if (!c) {
      const box = document.createElement("div");
      box.className = "chart";
      box.innerHTML = `<span class="name"></span>`;
      c = document.createElement("canvas");
      c.width = 300;
      c.height = 44;
      box.appendChild(c);
      this.host.appendChild(box);
      this.canvases.set(name, c);
    }
    const label = c.parentElement!.querySelector(".name")!;
    const lo = Math.min(...s), hi = Math.max(...s), span = hi - lo || 1;
    const unit = UNITS[name] ? ` ${UNITS[name]}` : "";
    const fmt = (v: number): string => (Math.abs(v) < 5e-4 ? "0" : Number(v.toPrecision(3)).toString());
    label.textContent = `${name}: ${fmt(s[s.length - 1]!)}${unit}  (last ${s.length}: ${fmt(lo)} … ${fmt(hi)})`;
    const g = c.getContext("2d")!;
    g.clearRect(0, 0, c.width, c.height);
    g.strokeStyle = "#3b6fd6";
    g.lineWidth = 1.5;
    g.beginPath();
    s.forEach((v, i) => {
      const x = (i / Math.max(1, s.length - 1)) * c!.width;
      const y = c!.height - 3 - ((v - lo) / span) * (c!.height - 6);
      if (i === 0) g.moveTo(x, y); else g.lineTo(x, y);
    });
    g.stroke();
  }
}

export default { id: "sensors", place: { slot: "tab", label: "Sensors" }, mount: (root) => new SensorsPanel(root) } satisfies PanelModule;
