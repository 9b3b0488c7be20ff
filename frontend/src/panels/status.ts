// The page's line for the user: what a control answered, a refusal and why, why the run stopped.
import "./status.css";
import type { Panel, PanelModule } from "../panel";

class StatusPanel implements Panel {
  private line: HTMLElement;

  constructor(root: HTMLElement) {
    this.line = root.appendChild(document.createElement("span"));
    this.line.id = "message";
    this.line.className = "status";
  }

  notice(text: string, error: boolean): void {
    this.line.textContent = text;
    this.line.className = `status ${error ? "error" : ""}`;
  }
}

export default { id: "status", place: { slot: "footer" }, mount: (root) => new StatusPanel(root) } satisfies PanelModule;
