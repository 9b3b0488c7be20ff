// Injected into viser's page inside the workbench's iframe. `?maxFps=N` caps how often the 3D view renders:
// with software WebGL (no GPU) every frame of the 3D view costs the browser's GPU process several ms, and
// an uncapped view starves the workbench's own panels (range image, digraph) of frames. The workbench
// page chooses N (see frontend/src/view3d.ts); without the parameter nothing changes.
(() => {
  const maxFps = Number(new URLSearchParams(location.search).get("maxFps"));
  if (!(maxFps > 0)) return;
  const gap = 1000 / maxFps;
  const raf = window.requestAnimationFrame.bind(window);
  let last = 0;
  window.requestAnimationFrame = (cb) =>
    raf(function tick(t) {
      if (t - last >= gap - 2) {
        last = t;
        cb(t);
      } else {
        raf(tick);
      }
    });
})();
