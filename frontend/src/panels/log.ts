// The event log: one line per event of the run, the current step's marked; a click seeks to its step. A
// failed action's line says why (the primitive that decided it and what it read); an object lost is said
// as the simulation's truth, apart from the robot's own account.
import "./log.css";
import { byId, esc } from "../dom";
import type { Frame, LogEntry } from "../generated/messages";
import type { Page, Panel, PanelModule } from "../panel";

class LogPanel implements Panel {
  private list: HTMLOListElement;
  private step = -1;
  private lookingBack = false;
  /** Follow the newest entry unless the user scrolled up (kept while the tab is hidden). */
  private follow = true;

  constructor(private root: HTMLElement, page: Page) {
    root.innerHTML = `<ol id="log"></ol>`;
    this.list = byId<HTMLOListElement>(root, "log");
    this.list.addEventListener("click", (e) => {
      const a = (e.target as HTMLElement).closest("a");
      if (!a) return;
      e.preventDefault();
      void page.control("seek", { step: Number(a.dataset.step) });
    });
    root.addEventListener("scroll", () => { if (!root.hidden) this.follow = this.atEnd(); }, { passive: true });
  }

  log(entries: readonly LogEntry[]): void {
    this.list.innerHTML = entries.map((e) => `<li class="${e.kind}" data-step="${e.step}"><a href="#step-${e.step}" data-step="${e.step}">` +
      `<span class="muted">step ${e.step}</span> ${e.kind === "lost" ? `<span class="pill truth">truth</span> ` : ""}${esc(e.text)}</a>` +
      `${e.detail ? `<div class="detail">${esc(e.detail)}</div>` : ""}</li>`).join("");
    this.mark();
    this.scroll();
  }

  frame(f: Frame): void {
    const moved = f.step !== this.step;
    this.step = f.step;
    this.lookingBack = f.step < f.history - 1;
    if (moved && !this.lookingBack) this.follow = true;  // back at the newest step: follow it again
    this.mark();
    if (moved) this.scroll();
  }

  /** A hidden tab scrolls nothing: catch up now. */
  shown(): void {
    this.scroll();
  }

  private atEnd(): boolean {
    const box = this.root;
    return box.scrollHeight - box.scrollTop - box.clientHeight < 40;
  }

  /** Looking back (scrubbed): the current step's entries in view; else the newest, when following. */
  private scroll(): void {
    if (this.root.hidden) return;
    const current = this.list.querySelector<HTMLElement>("li.current");
    if (this.lookingBack && current) current.scrollIntoView({ block: "nearest" });
    else if (this.follow) this.root.scrollTop = this.root.scrollHeight;
  }

  private mark(): void {
    this.list.querySelectorAll<HTMLElement>("li").forEach((li) => li.classList.toggle("current", Number(li.dataset.step) === this.step));
  }
}

export default { id: "log", place: { slot: "tab", label: "Event log" }, mount: (root, page) => new LogPanel(root, page) } satisfies PanelModule;
