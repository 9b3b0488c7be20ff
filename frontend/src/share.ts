// Sharing a moment: a scenario (scene text, running strategy text, seed, step) as a file or inside a link
// (`#scenario=`: deflated, base64url, in the fragment, so no server sees or limits it), and downloads.

export const HASH = "#scenario=";

function base64url(bytes: Uint8Array): string {
  let s = "";
  for (let i = 0; i < bytes.length; i += 0x8000) s += String.fromCharCode(...bytes.subarray(i, i + 0x8000));
  return btoa(s).replace(/\+/g, "-").replace(/\//g, "_").replace(/=+$/, "");
}

function unbase64url(text: string): Uint8Array {
  const s = atob(text.replace(/-/g, "+").replace(/_/g, "/"));
  return Uint8Array.from(s, (c) => c.charCodeAt(0));
}

async function through(bytes: Uint8Array, stream: CompressionStream | DecompressionStream): Promise<Uint8Array> {
  const out = new Blob([bytes as BlobPart]).stream().pipeThrough(stream);
  return new Uint8Array(await new Response(out).arrayBuffer());
}

/** A link to this page that reopens `scenario`. */
export async function scenarioLink(scenario: unknown, base = `${location.origin}${location.pathname}`): Promise<string> {
  const packed = await through(new TextEncoder().encode(JSON.stringify(scenario)), new CompressionStream("deflate-raw"));
  return `${base}${HASH}${base64url(packed)}`;
}

/** The scenario a link's fragment carries (null: none); an error saying so when it is damaged. */
export async function scenarioOf(hash: string): Promise<unknown> {
  if (!hash.startsWith(HASH)) return null;
  try {
    const text = new TextDecoder().decode(await through(unbase64url(hash.slice(HASH.length)), new DecompressionStream("deflate-raw")));
    return JSON.parse(text) as unknown;
  } catch (e) {
    throw new Error(`the link's scenario is damaged (${(e as Error).message}): ask for the file instead`);
  }
}

/** Offer `blob` as a download named `name`. */
export function download(blob: Blob, name: string): void {
  const a = document.createElement("a");
  a.href = URL.createObjectURL(blob);
  a.download = name;
  document.body.appendChild(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(a.href), 10000);
}

/** What the canvases of `container` show (a cytoscape graph draws on stacked canvases), as one PNG on
 * white; null when it shows nothing. */
export async function canvasesPng(container: Element): Promise<Blob | null> {
  const layers = [...container.querySelectorAll("canvas")].filter((c) => c.width > 0 && c.height > 0);
  if (!layers.length) return null;
  const w = Math.max(...layers.map((c) => c.width)), h = Math.max(...layers.map((c) => c.height));
  const out = document.createElement("canvas");
  out.width = w;
  out.height = h;
  const g = out.getContext("2d")!;
  g.fillStyle = "#fff";
  g.fillRect(0, 0, w, h);
  for (const c of layers) g.drawImage(c, 0, 0);
  return new Promise((resolve) => out.toBlob(resolve, "image/png"));
}
