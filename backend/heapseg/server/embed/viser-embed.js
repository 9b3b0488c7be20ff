// Injected into viser's page inside the workbench's iframe, to keep the 3D view from starving the workbench's
// own panels: with software WebGL (no GPU) every frame of the 3D view costs the page's main thread (the
// iframe shares it) and the browser's GPU process several ms.
// - `?maxFps=N` caps how often the 3D view renders;
// - `?share=S` (0..1) adapts the rate to the measured frame time, so that rendering takes at most that
//   share of the time: a frame's cost is the time its render takes on the main thread plus how much longer
//   the browser's next frame comes after a rendered frame than after a skipped one (the GPU process's work).
// The workbench page chooses them (see frontend/src/panels/view3d.ts); without them nothing changes.
// `window.__view3d` says what it measured (fps, cost in ms), for the bench and the tests.
(() => {
  const params = new URLSearchParams(location.search);
  const maxFps = Number(params.get("maxFps"));
  const share = Number(params.get("share"));
  if (!(maxFps > 0) && !(share > 0)) return;
  // The floor of the adapted rate. At 4 frames/s three tabs on a busy 2-core machine sat on the floor, their
  // views taking more than their share, and the other panels waited (bench/ui_rates.py --busy).
  const MIN_FPS = 2;
  const minGap = maxFps > 0 ? 1000 / maxFps : 0;
  const ema = (old, v) => (old === null ? v : old * 0.9 + v * 0.1);
  const stats = { fps: 0, cost: 0, gap: minGap, rendered: 0 };
  window.__view3d = stats;
  let gap = minGap, last = 0, prevTick = 0, prevRendered = false;
  let js = null, afterRender = null, afterSkip = null;
  let count = 0, since = performance.now();
  const raf = window.requestAnimationFrame.bind(window);
  window.requestAnimationFrame = (cb) =>
    raf(function tick(t) {
      if (prevTick) {
        const interval = t - prevTick;
        if (prevRendered) afterRender = ema(afterRender, interval);
        else afterSkip = ema(afterSkip, interval);
      }
      prevTick = t;
      if (t - last >= gap - 2) {
        last = t;
        const t0 = performance.now();
        cb(t);
        js = ema(js, performance.now() - t0);
        prevRendered = true;
        stats.rendered += 1;
        count += 1;
        if (share > 0) {
          const gpu = afterRender !== null && afterSkip !== null ? Math.max(0, afterRender - afterSkip) : 0;
          stats.cost = js + gpu;
          gap = Math.min(1000 / MIN_FPS, Math.max(minGap, stats.cost / share));
          stats.gap = gap;
        }
        const now = performance.now();
        if (now - since >= 1000) { stats.fps = (count * 1000) / (now - since); count = 0; since = now; }
      } else {
        prevRendered = false;
        raf(tick);
      }
    });
})();
