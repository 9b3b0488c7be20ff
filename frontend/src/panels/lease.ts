// Who controls the session (one tab at a time; the others watch), taking control, and the connection.
import "./lease.css";
import { api, clientId } from "../api";
import { byId } from "../dom";
import type { Panel, PanelModule } from "../panel";

const MARKUP = `<span class="sep"></span>
    <span id="lease" class="muted"></span>
    <button id="btn-take" hidden title="Take control of the session from the tab that has it">Take control</button>
    <span id="conn" class="pill">connecting…</span>`;

class LeasePanel implements Panel {
  private label: HTMLElement;
  private take: HTMLButtonElement;
  private conn: HTMLElement;

  constructor(root: HTMLElement) {
    root.innerHTML = MARKUP;
    this.label = byId(root, "lease");
    this.take = byId<HTMLButtonElement>(root, "btn-take");
    this.conn = byId(root, "conn");
    this.take.onclick = () => void api("POST", "/api/session/lease", { client_id: clientId, force: true });
  }

  lease(controller: string | null, mine: boolean): void {
    // Short words (the bar is one row); the title says the rest.
    const word = controller === null ? "free" : mine ? "you control" : "watching";
    this.label.innerHTML = `<span class="lease-word">${word}</span>`;
    this.label.title = (controller === null ? "Nobody controls the session: your first control takes it. "
      : mine ? "This tab controls the session. " : `Tab ${controller} controls the session: this one watches. `) +
      "One tab controls the session at a time; the others watch.";
    this.label.className = `lease ${controller === null ? "free" : mine ? "mine" : "other"}`;
    this.take.hidden = mine || controller === null;
  }

  connection(open: boolean): void {
    this.conn.innerHTML = open ? `●<span class="word2"> connected</span>` : "disconnected";
    this.conn.title = open ? "Connected to the server" : "Not connected: trying again every second";
    this.conn.className = open ? "pill ok" : "pill";
  }
}

export default { id: "lease", place: { slot: "bar" }, mount: (root) => new LeasePanel(root) } satisfies PanelModule;
