// The 3D scene: viser's page in an iframe (a click there selects an object, on the server's side), the
// contact and force overlays (as the session has them: every tab, a reloaded one too, shows the same), the
// camera presets, a switch that turns the view off (freeing the CPU it draws with), and how it renders.
//
// How the embedded 3D view (viser) renders. With software WebGL (no GPU: SwiftShader, llvmpipe) every 3D
// frame is drawn by the CPU in the browser's GPU process, and an uncapped view starves the other panels:
// measured in bench/ui_rates.py, range images fell to about 1 per second. "light" renders at half
// resolution, at most 30 frames per second and fewer when frames cost more: its rate adapts so that the
// view takes at most a quarter of the time (server/embed/viser-embed.js measures each frame); "full"
// leaves viser alone. "auto" picks by the WebGL renderer.
import "./view3d.css";
import { api } from "../api";
import { byId } from "../dom";
import type { Frame } from "../generated/messages";
import type { Page, Panel, PanelModule } from "../panel";

type Quality = "auto" | "full" | "light";

const KEY = "heapseg.view3d";
const POWER_KEY = "heapseg.view3d.on";
const CAMERA_KEY = "heapseg.view3d.camera";

/** Where the camera looks from (tray frame, metres; it looks at the tray's centre, z up). viser takes
 * them as its page's initial camera, so a preset reloads the view. */
export const CAMERAS: Record<string, { label: string; position: [number, number, number] }> = {
  oblique: { label: "oblique", position: [0, -0.62, 0.62] },
  top: { label: "from above", position: [0, -0.02, 0.95] },
  front: { label: "front", position: [0, -0.95, 0.18] },
  side: { label: "side", position: [0.95, 0, 0.25] },
};
const LIGHT = { maxFps: 30, dpr: 0.5, share: 0.25 };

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

function savedCamera(): string {
  const c = localStorage.getItem(CAMERA_KEY) ?? "";
  return c in CAMERAS ? c : "oblique";
}

/** The iframe's URL for `quality` (`auto` resolved here) and the camera preset, and the mode it resolved to. */
function viewerUrl(base: string, quality: Quality, camera: string): { url: string; mode: "full" | "light" } {
  const mode = quality === "auto" ? (softwareWebGL() ? "light" : "full") : quality;
  const params = new URLSearchParams();
  if (mode === "light") {
    params.set("maxFps", String(LIGHT.maxFps));
    params.set("share", String(LIGHT.share));
    params.set("fixedDpr", String(LIGHT.dpr));
  }
  const cam = CAMERAS[camera] ?? CAMERAS.oblique!;
  params.set("initialCameraPosition", cam.position.join(","));
  params.set("initialCameraLookAt", "0,0,0");
  params.set("initialCameraUp", "0,0,1");
  return { url: `${base}?${params.toString()}`, mode };
}

const MARKUP = `<h2>3D scene
    <label class="muted" title="Draw the simulation's contact points (red)"><input type="checkbox" id="show-contacts" /> contacts</label>
    <label class="muted" title="Draw the contact forces (orange, 2 cm per newton)"><input type="checkbox" id="show-forces" /> forces</label>
    <select id="camera-preset" title="Camera preset (C: the next one); drag in the view to turn it">
      ${Object.entries(CAMERAS).map(([k, c]) => `<option value="${k}">${c.label}</option>`).join("")}</select>
    <select id="view3d-quality" title="How the 3D view renders: light = half resolution, at most 30 frames/s and fewer when frames cost more (chosen automatically without a GPU, so the other panels stay live)">
      <option value="auto">auto</option><option value="full">full</option><option value="light">light</option>
    </select><span id="view3d-mode" class="muted"></span>
    <button id="btn-view3d-power" title="Switch the 3D view off (V): the other panels get the CPU it draws with">off</button></h2>
  <iframe id="viser" title="3D scene (click to select)" src="about:blank"></iframe>
  <div id="view3d-off" class="view3d-off" hidden>3D view off: <button id="btn-view3d-on">switch it on</button> (V)</div>`;

class View3dPanel implements Panel {
  private quality: HTMLSelectElement;
  private camera: HTMLSelectElement;
  private mode: HTMLElement;
  private frame3d: HTMLIFrameElement;
  private offNote: HTMLElement;
  private power: HTMLButtonElement;
  private contacts: HTMLInputElement;
  private forces: HTMLInputElement;
  private started = false;
  /** When the user last ticked an overlay: frames made before the server took it do not untick it. */
  private changedAt = -Infinity;
  /** Whether the view is on (saved per browser). Public: the e2e tests read it. */
  on = localStorage.getItem(POWER_KEY) !== "off";

  constructor(root: HTMLElement, page: Page) {
    root.innerHTML = MARKUP;
    this.quality = byId<HTMLSelectElement>(root, "view3d-quality");
    this.camera = byId<HTMLSelectElement>(root, "camera-preset");
    this.mode = byId(root, "view3d-mode");
    this.frame3d = byId<HTMLIFrameElement>(root, "viser");
    this.offNote = byId(root, "view3d-off");
    this.power = byId<HTMLButtonElement>(root, "btn-view3d-power");
    this.contacts = byId<HTMLInputElement>(root, "show-contacts");
    this.forces = byId<HTMLInputElement>(root, "show-forces");
    const overlays = (): void => {
      this.changedAt = performance.now();
      void api("POST", "/api/session/overlays", { contacts: this.contacts.checked, forces: this.forces.checked })
        .catch((e: Error) => page.say(e.message, true));
    };
    this.contacts.onchange = overlays;
    this.forces.onchange = overlays;
    this.quality.value = savedQuality();
    this.quality.onchange = () => { saveQuality(this.quality.value as Quality); this.load(); };
    this.camera.value = savedCamera();
    this.camera.onchange = () => { localStorage.setItem(CAMERA_KEY, this.camera.value); this.load(); };
    this.power.onclick = () => this.setOn(!this.on);
    byId(root, "btn-view3d-on").onclick = () => this.setOn(true);
  }

  /** viser's page needs the access token's cookie: load it only now. */
  start(): void {
    this.started = true;
    this.load();
  }

  /** The overlays as the session has them (a reloaded tab showed them unticked while they were on). */
  frame(f: Frame): void {
    if (performance.now() - this.changedAt < 1500) return;
    if (f.overlays.contacts !== undefined) this.contacts.checked = f.overlays.contacts;
    if (f.overlays.forces !== undefined) this.forces.checked = f.overlays.forces;
  }

  private setOn(on: boolean): void {
    this.on = on;
    localStorage.setItem(POWER_KEY, on ? "on" : "off");
    this.load();
  }

  private load(): void {
    this.power.textContent = this.on ? "off" : "on";
    this.power.title = this.on ? "Switch the 3D view off (V): the other panels get the CPU it draws with" : "Switch the 3D view on (V)";
    this.frame3d.hidden = !this.on;
    this.offNote.hidden = this.on;
    for (const c of [this.camera, this.quality]) c.disabled = !this.on;  // the overlays are the session's: any tab sets them
    if (!this.started) return;
    if (!this.on) { this.frame3d.src = "about:blank"; this.mode.textContent = ""; return; }
    const { url, mode } = viewerUrl("/viser/", this.quality.value as Quality, this.camera.value);
    this.mode.textContent = this.quality.value === "auto" ? ` ${mode}` : "";
    if (this.frame3d.getAttribute("src") !== url) this.frame3d.src = url;
  }
}

export default { id: "view3d", place: { slot: "grid" }, mount: (root, page) => new View3dPanel(root, page) } satisfies PanelModule;
