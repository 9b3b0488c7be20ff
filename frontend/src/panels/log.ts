// The event log: one line per event of the run, the current step's marked; a click seeks to its step.
import "./log.css";
import { byId, esc } from "../dom";
import type { Frame, LogEntry } from "../generated/messages";
import type { Page, Panel, PanelModule } from "../panel";

class LogPanel implements Panel {
  private list: HTMLOListElement;
  private step = -1;

  constructor(private root: HTMLElement, page: Page) {
    root.innerHTML = `<ol id="log"></ol>`;
    this.list = byId<HTMLOListElement>(root, "log");
    this.list.addEventListener("click", (e) => {
      const a = (e.target as HTMLElement).closest("a");
      if (!a) return;
      e.preventDefault();
      void page.control("seek", { step: Number(a.dataset.step) });
    });
  }

  log(entries: readonly LogEntry[]): void {
    // The tab scrolls, not the list: follow the newest entry unless scrolled up.
    const box = this.root;
    const atEnd = box.scrollHeight - box.scrollTop - box.clientHeight < 40;
    this.list.innerHTML = entries.map((e) => `<li class="${e.kind}" data-step="${e.step}"><a href="#step-${e.step}" data-step="${e.step}">` +
      `<span class="muted">step ${e.step}</span> ${esc(e.text)}</a></li>`).join("");
    if (atEnd) box.scrollTop = box.scrollHeight;
    this.mark();
  }

  frame(f: Frame): void {
    this.step = f.step;
    this.mark();
  }

  private mark(): void {
    this.list.querySelectorAll<HTMLElement>("li").forEach((li) => li.classList.toggle("current", Number(li.dataset.step) === this.step));
  }
}

export default { id: "log", place: { slot: "tab", label: "Event log" }, mount: (root, page) => new LogPanel(root, page) } satisfies PanelModule;
