// The page's line for the user: what a control answered, a refusal and why, why the run stopped; and,
// apart from it, what the simulation's truth adds to the robot's account (objects lost), with the run's
// end when it is over.
import "./status.css";
import type { Frame } from "../generated/messages";
import type { Panel, PanelModule } from "../panel";

class StatusPanel implements Panel {
  private line: HTMLElement;
  private truth: HTMLElement;

  constructor(root: HTMLElement) {
    this.line = root.appendChild(document.createElement("span"));
    this.line.id = "message";
    this.line.className = "status";
    this.truth = root.appendChild(document.createElement("span"));
    this.truth.id = "truth-note";
    this.truth.className = "status truth";
    this.truth.hidden = true;
  }

  notice(text: string, error: boolean): void {
    this.line.textContent = text;
    this.line.className = `status ${error ? "error" : ""}`;
  }

  frame(f: Frame): void {
    const end = f.done && f.step >= f.history - 1 ? `run over: ${f.end_reason} (the robot's account)` : "";
    const text = [end, f.truth_note].filter(Boolean).join(" · ");
    this.truth.hidden = !f.truth_note;
    this.truth.textContent = f.truth_note ? text : "";
  }
}

export default { id: "status", place: { slot: "footer" }, mount: (root) => new StatusPanel(root) } satisfies PanelModule;
