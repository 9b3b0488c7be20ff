// The run so far in numbers: objects removed and lost (simulation truth), picks that succeeded, failures
// by pathological state, steps; the robot's own account beside the truth.
import "./summary.css";
import { api, type EpisodeSummary } from "../api";
import { esc } from "../dom";
import type { Frame } from "../generated/messages";
import type { Page, Panel, PanelModule } from "../panel";
import { Refresher } from "../refresh";

class SummaryPanel implements Panel {
  private view: Refresher<EpisodeSummary>;
  /** The summary shown (public: the e2e tests read it). */
  summary: EpisodeSummary | null = null;

  constructor(private root: HTMLElement, page: Page) {
    root.innerHTML = `<div id="summary" class="facts"><p class="muted">no run yet</p></div>`;
    this.view = new Refresher(root, () => api("GET", "/api/session/summary"), (s) => this.draw(s),
      (e) => page.say(`summary: ${e.message}`, true));
  }

  frame(f: Frame): void {
    this.view.changed(`${f.scene}:${f.seed}:${f.step}:${f.history}:${f.done}`);
  }

  shown(): void {
    this.view.shown();
  }

  private draw(s: EpisodeSummary): void {
    this.summary = s;
    const failures = Object.entries(s.pathological);
    const row = (k: string, v: string | number, cls = ""): string => `<tr class="${cls}"><th>${esc(k)}</th><td>${esc(String(v))}</td></tr>`;
    this.root.querySelector("#summary")!.innerHTML = `<table>
      ${row("run", s.converged ? `goal reached (${s.final_state})` : s.why)}
      ${row("steps", `${s.steps} (${s.sim_seconds.toFixed(1)} s simulated)`)}
      ${row("objects removed", `${s.objects_removed} of ${s.objects}`, "removed")}
      ${row("objects lost", s.objects_lost, s.objects_lost ? "lost" : "")}
      ${row("picks that succeeded", `${s.picks_succeeded} of ${s.pick_attempts}`, "picks")}
      ${row("failures", failures.length ? failures.map(([k, n]) => `${k} ×${n}`).join(", ") : "none", "failures")}
      ${row("longest run of failures", s.max_consecutive_failures)}
      ${row("tool losses", s.tool_losses)}
      </table>
      <p class="muted">Removed and lost are the simulation's truth; the robot's sensors reported
      ${s.robot.objects_picked} picked and ${s.robot.objects_reported_lost} lost.</p>`;
  }
}

export default { id: "summary", place: { slot: "tab", label: "Summary" }, mount: (root, page) => new SummaryPanel(root, page) } satisfies PanelModule;
