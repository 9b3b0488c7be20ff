// The 3D scene: viser's page in an iframe (a click there selects an object, on the server's side), the
// contact and force overlays, and how the view renders.
//
// How the embedded 3D view (viser) renders. With software WebGL (no GPU: SwiftShader, llvmpipe) every 3D
// frame is drawn by the CPU in the browser's GPU process, and an uncapped view starves the other panels:
// measured in bench/ui_rates.py, range images fell to about 1 per second. "light" caps the view at 20
// frames per second at half resolution; "full" leaves viser alone. "auto" picks by the WebGL renderer.
import "./view3d.css";
import { api } from "../api";
import { byId } from "../dom";
import type { Page, Panel, PanelModule } from "../panel";

type Quality = "auto" | "full" | "light";

const KEY = "heapseg.view3d";
const LIGHT = { maxFps: 20, dpr: 0.5 };

/** True when WebGL is drawn by the CPU. */
function softwareWebGL(): boolean {
  const canvas = document.createElement("canvas");
  const gl = canvas.getContext("webgl");
  if (!gl) return true;
  const info = gl.getExtension("WEBGL_debug_renderer_info");
  const renderer = String(info ? gl.getParameter(info.UNMASKED_RENDERER_WEBGL) : gl.getParameter(gl.RENDERER));
  gl.getExtension("WEBGL_lose_context")?.loseContext();
  return /swiftshader|llvmpipe|softpipe|software/i.test(renderer);
}

function savedQuality(): Quality {
  const q = localStorage.getItem(KEY);
  return q === "full" || q === "light" ? q : "auto";
}

function saveQuality(q: Quality): void {
  localStorage.setItem(KEY, q);
}

/** The iframe's URL for `quality` (`auto` resolved here), and the mode it resolved to. */
function viewerUrl(base: string, quality: Quality): { url: string; mode: "full" | "light" } {
  const mode = quality === "auto" ? (softwareWebGL() ? "light" : "full") : quality;
  const url = mode === "light" ? `${base}?maxFps=${LIGHT.maxFps}&fixedDpr=${LIGHT.dpr}` : base;
  return { url, mode };
}

const MARKUP = `<h2>3D scene <span class="muted">(click to select)</span>
    <label class="muted" title="Draw the simulation's contact points (red)"><input type="checkbox" id="show-contacts" /> contacts</label>
    <label class="muted" title="Draw the contact forces (orange, 2 cm per newton)"><input type="checkbox" id="show-forces" /> forces</label>
    <select id="view3d-quality" title="How the 3D view renders: light = 20 frames/s at half resolution (chosen automatically without a GPU, so the other panels stay live)">
      <option value="auto">auto</option><option value="full">full</option><option value="light">light</option>
    </select><span id="view3d-mode" class="muted"></span></h2>
  <iframe id="viser" title="3D scene" src="about:blank"></iframe>`;

class View3dPanel implements Panel {
  private quality: HTMLSelectElement;
  private mode: HTMLElement;
  private frame3d: HTMLIFrameElement;

  constructor(root: HTMLElement, page: Page) {
    root.innerHTML = MARKUP;
    this.quality = byId<HTMLSelectElement>(root, "view3d-quality");
    this.mode = byId(root, "view3d-mode");
    this.frame3d = byId<HTMLIFrameElement>(root, "viser");
    const contacts = byId<HTMLInputElement>(root, "show-contacts"), forces = byId<HTMLInputElement>(root, "show-forces");
    const overlays = (): void => void api("POST", "/api/session/overlays", { contacts: contacts.checked, forces: forces.checked })
      .catch((e: Error) => page.say(e.message, true));
    contacts.onchange = overlays;
    forces.onchange = overlays;
    this.quality.value = savedQuality();
    this.quality.onchange = () => { saveQuality(this.quality.value as Quality); this.load(); };
  }

  /** viser's page needs the access token's cookie: load it only now. */
  start(): void {
    this.load();
  }

  private load(): void {
    const { url, mode } = viewerUrl("/viser/", this.quality.value as Quality);
    this.mode.textContent = this.quality.value === "auto" ? ` ${mode}` : "";
    this.frame3d.src = url;
  }
}

export default { id: "view3d", place: { slot: "grid" }, mount: (root, page) => new View3dPanel(root, page) } satisfies PanelModule;
