// The help overlay (`?`): the keyboard shortcuts and where things are; and the shortcuts themselves.
import "./help.css";
import { byId, esc } from "../dom";
import { installShortcuts, SHORTCUTS } from "../keyboard";
import type { Page, Panel, PanelModule } from "../panel";

const GUIDE = [
  ["Run a heap", "choose the scene (and seed), then ▶ Run; ⇥ Step fires one transition, ▸ Step primitive runs the action up to the end of its next primitive and holds it there."],
  ["Look back", "drag the timeline (or ← →): every panel shows that step; Step or Run from there forks the run."],
  ["Stop where it matters", "Breakpoints & manual: pause when the scene state changes, on entering a state, or on firing a transition (one for every copy of an “@any” transition)."],
  ["Project it", "▣ presentation mode scales every text and label; ⤢ in a panel's corner (or M) maximises it; F goes full screen."],
  ["Change the strategy", "the switcher in the header applies another file; the Strategy tab edits, validates (the cursor jumps to the first error) and applies the text."],
];

class HelpPanel implements Panel {
  private dialog: HTMLDialogElement;

  constructor(root: HTMLElement, private page: Page) {
    root.innerHTML = `<button id="btn-help" title="Keyboard shortcuts and help (?)">?</button>`;
    // The overlay covers the page: it lives on the body, not in the bar.
    this.dialog = document.body.appendChild(document.createElement("dialog"));
    this.dialog.id = "help";
    this.dialog.innerHTML = `<h2>Heapseg: keys and help <button id="btn-help-close" title="Close (Esc)">✕</button></h2>
      <table class="keys">${SHORTCUTS.map((s) => `<tr><th><kbd>${esc(s.keys)}</kbd></th><td>${esc(s.what)}</td></tr>`).join("")}</table>
      <dl class="guide">${GUIDE.map(([t, d]) => `<dt>${esc(t!)}</dt><dd>${esc(d!)}</dd>`).join("")}</dl>
      <p class="muted">Shortcuts do nothing while you type (an input, the strategy editor). The README says more.</p>`;
    byId(root, "btn-help").onclick = () => this.toggle();
    byId(this.dialog, "btn-help-close").onclick = () => this.dialog.close();
    this.dialog.addEventListener("click", (e) => { if (e.target === this.dialog) this.dialog.close(); });  // the backdrop
  }

  /** The shortcuts call the server: only once the page may (after the access token, if one is asked). */
  start(): void {
    installShortcuts(this.page);
  }

  private toggle(): void {
    if (this.dialog.open) this.dialog.close();
    else this.dialog.showModal();
  }
}

export default { id: "help", place: { slot: "bar" }, mount: (root, page) => new HelpPanel(root, page) } satisfies PanelModule;
