// How the embedded 3D view (viser) renders. With software WebGL (no GPU: SwiftShader, llvmpipe) every 3D
// frame is drawn by the CPU in the browser's GPU process, and an uncapped view starves the other panels:
// measured in bench/ui_rates.py, range images fell to about 1 per second. "light" caps the view at 20
// frames per second at half resolution; "full" leaves viser alone. "auto" picks by the WebGL renderer.
export type Quality = "auto" | "full" | "light";

const KEY = "heapseg.view3d";
const LIGHT = { maxFps: 20, dpr: 0.5 };

/** True when WebGL is drawn by the CPU. */
export function softwareWebGL(): boolean {
  const canvas = document.createElement("canvas");
  const gl = canvas.getContext("webgl");
  if (!gl) return true;
  const info = gl.getExtension("WEBGL_debug_renderer_info");
  const renderer = String(info ? gl.getParameter(info.UNMASKED_RENDERER_WEBGL) : gl.getParameter(gl.RENDERER));
  gl.getExtension("WEBGL_lose_context")?.loseContext();
  return /swiftshader|llvmpipe|softpipe|software/i.test(renderer);
}

export function savedQuality(): Quality {
  const q = localStorage.getItem(KEY);
  return q === "full" || q === "light" ? q : "auto";
}

export function saveQuality(q: Quality): void {
  localStorage.setItem(KEY, q);
}

/** The iframe's URL for `quality` (`auto` resolved here), and the mode it resolved to. */
export function viewerUrl(base: string, quality: Quality): { url: string; mode: "full" | "light" } {
  const mode = quality === "auto" ? (softwareWebGL() ? "light" : "full") : quality;
  const url = mode === "light" ? `${base}?maxFps=${LIGHT.maxFps}&fixedDpr=${LIGHT.dpr}` : base;
  return { url, mode };
}
