// The range image's colour scale, robust to far pixels: the far end is the tray floor (a high percentile of
// the returns, not the farthest one: a few pixels seen past the tray's rim once stretched the scale from 90
// to 300 mm and turned the tray red), the near end the nearest region pixel; a minimum span keeps an empty
// tray one far colour instead of stretching its noise over the whole map. Heights above the floor are
// mapped through a square root, so a flat a few millimetres high is a colour apart from the floor.

/** Depth units (0.1 mm). */
export interface Scale { lo: number; hi: number }

export const FAR_PERCENTILE = 0.98;
export const NEAR_PERCENTILE = 0.005;
/** 60 mm: the least span the colours cover. */
export const MIN_SPAN = 600;

/** The `p` quantile of the non-zero values of `depth` (where `keep`, when given, is true), by histogram. */
export function quantile(depth: Uint16Array, p: number, keep?: (i: number) => boolean): number {
  const hist = new Uint32Array(65536);
  let n = 0;
  for (let i = 0; i < depth.length; i++) {
    const d = depth[i]!;
    if (d > 0 && (!keep || keep(i))) { hist[d]! += 1; n += 1; }
  }
  if (n === 0) return 0;
  const want = Math.max(1, Math.ceil(p * n));
  let seen = 0;
  for (let d = 1; d < 65536; d++) {
    seen += hist[d]!;
    if (seen >= want) return d;
  }
  return 65535;
}

/** The scale of one image: `labels` marks the region pixels (0: tray or nothing). */
export function scaleOf(depth: Uint16Array, labels: Uint16Array): Scale | null {
  const hi = quantile(depth, FAR_PERCENTILE);
  if (hi === 0) return null;
  const near = quantile(depth, NEAR_PERCENTILE, (i) => labels[i]! > 0);
  const lo = Math.min(near || hi, hi - MIN_SPAN);
  return { lo: Math.max(1, lo), hi };
}

/** Where depth `d` falls on the colour map, 0 (far: the floor and beyond) to 1 (nearest). */
export function position(d: number, s: Scale): number {
  const t = (s.hi - d) / (s.hi - s.lo);
  return t <= 0 ? 0 : t >= 1 ? 1 : Math.sqrt(t);
}

/** The depth at colour-map position `x` (the inverse of `position`, for the colour bar's ticks). */
export function depthAt(x: number, s: Scale): number {
  return s.hi - x * x * (s.hi - s.lo);
}
