// End-to-end, issue 14 (part A): reading the page and projecting it, in Chromium at 1280x720 (and 1024x768)
// against `heapseg serve` on scenes/paper-heap.yaml, whose first Look has 20 regions. Readability is
// measured: the font size of every text from computed styles, and every graph label's font size x zoom.
import assert from "node:assert/strict";
import { readFileSync } from "node:fs";
import { after, before, test } from "node:test";
import { launch, settled, shot, startServer, waitFor } from "./harness.mjs";

let server, browser, page;
const warnings = [], errors = [];

const body = (key) => page.evaluate((k) => document.body.dataset[k], key);
const tabs = () => page.$$eval("#panel-side nav.tabs button", (bs) => bs.map((b) => b.dataset.tab));

before(async () => {
  server = await startServer(Number(process.env.E2E_PRESENTATION_PORT ?? 0), "scenes/paper-heap.yaml");
  browser = await launch();
  const context = await browser.newContext({ viewport: { width: 1280, height: 720 }, acceptDownloads: true });
  // The 3D view starts off (its switch; the last test turns it on): software WebGL takes the CPU.
  await context.addInitScript(() => { if (!localStorage.getItem("heapseg.view3d.on")) localStorage.setItem("heapseg.view3d.on", "off"); });
  page = await context.newPage();
  page.on("pageerror", (e) => errors.push(e.message));
  page.on("console", (m) => { if (m.type() === "warning" || m.type() === "error") warnings.push(m.text()); });
  await page.goto(server.base + "/");
  await page.waitForSelector("#conn.ok");
  await page.click("#btn-step");
  await waitFor(async () => (await body("step")) === "1", 60000, "the first Look");
  await waitFor(() => page.evaluate(() => window.heapseg.digraph.cy.nodes().length === 20), 20000, "20 regions");
});

after(async () => {
  await browser?.close();
  server?.proc.kill();
});

/** Every text the page renders now smaller than `min` CSS px (text nodes and form controls), and every
 * graph label whose font size x zoom is. */
function small(min) {
  return page.evaluate((floor) => {
    const out = [];
    const shown = (el) => el.getClientRects().length > 0 && getComputedStyle(el).visibility !== "hidden";
    const walk = document.createTreeWalker(document.body, NodeFilter.SHOW_TEXT);
    while (walk.nextNode()) {
      const t = walk.currentNode, el = t.parentElement;
      if (!el || !t.textContent.trim() || !shown(el)) continue;
      const px = parseFloat(getComputedStyle(el).fontSize);
      if (px < floor) out.push(`${el.closest("[id]")?.id}: “${t.textContent.trim().slice(0, 30)}” ${px}px`);
    }
    for (const el of document.querySelectorAll("input:not([type=checkbox]):not([type=range]), select, button")) {
      const px = parseFloat(getComputedStyle(el).fontSize);
      if (shown(el) && px < floor) out.push(`${el.id || el.tagName}: ${px}px`);
    }
    // The range image's intent labels are drawn on its canvas, scaled to how large the image is shown.
    const range = window.heapseg.range;
    if (range.cssPerPixel() > 0 && range.intentLabelCss() < floor) out.push(`range intent label ${range.intentLabelCss().toFixed(1)}px`);
    // A graph's label renders at its font size times the graph's zoom.
    for (const id of ["automaton", "digraph"]) {
      const cy = window.heapseg[id].cy;
      cy.elements(":visible").forEach((e) => {
        const text = String(e.style("label") ?? ""), px = parseFloat(e.style("font-size")) * cy.zoom();
        if (text && px < floor) out.push(`${id} label “${text}” ${px.toFixed(1)}px`);
      });
    }
    return out;
  }, min);
}

/** `small(min)` over every tab of the side column, the help overlay and the automaton with its failures. */
async function everyPanel(min) {
  const found = [];
  for (const tab of await tabs()) {
    await page.click(`.tabs button[data-tab="${tab}"]`);
    await page.waitForTimeout(100);
    found.push(...await small(min));
  }
  await page.click('.tabs button[data-tab="log"]');
  await page.check("#show-patho");
  await page.waitForTimeout(300);
  found.push(...await small(min));
  await page.uncheck("#show-patho");
  await page.keyboard.press("?");
  await page.waitForSelector("dialog#help[open]");
  found.push(...await small(min));
  await page.keyboard.press("Escape");
  await waitFor(() => page.evaluate(() => !document.querySelector("dialog#help").open), 3000, "help closed");
  return [...new Set(found)];
}

test("defect 7: every label reads at >= 10 px, and at >= 12 px in the presentation mode (1280x720, 20 regions)", async () => {
  const labels = await page.evaluate(() => Object.fromEntries(["automaton", "digraph"].map((id) =>
    [id, window.heapseg[id].cy.elements(":visible").filter((e) => String(e.style("label") ?? "") !== "").length])));
  assert.ok(labels.automaton >= 8 && labels.digraph === 20, JSON.stringify(labels));
  assert.deepEqual(await small(10), [], "normal mode: text under 10 px (the graphs, the event log)");
  assert.deepEqual(await everyPanel(10), [], "normal mode: text under 10 px (every tab, failures, the help)");
  await shot(page, "e2e-a-normal-1280");
  await page.keyboard.press("p");
  await waitFor(async () => (await body("presenting")) === "true", 3000, "presentation mode");
  assert.deepEqual(await everyPanel(12), [], "presentation mode: text under 12 px");
  await shot(page, "e2e-a-presenting-1280");
  await page.keyboard.press("p");
  await waitFor(async () => (await body("presenting")) === "false", 3000, "normal mode");
});

test("defect 8: every edge between failure states is drawn, none over another", async () => {
  await page.check("#show-patho");
  await page.waitForTimeout(300);
  const drawn = await settled(() => page.evaluate(() => {
    const cy = window.heapseg.automaton.cy;
    const nodes = cy.nodes(":visible");
    const overlapping = [];
    nodes.forEach((a, i) => nodes.forEach((b, j) => {
      const p = a.boundingBox({ includeLabels: false }), q = b.boundingBox({ includeLabels: false });
      if (j > i && p.x1 < q.x2 && q.x1 < p.x2 && p.y1 < q.y2 && q.y1 < p.y2) overlapping.push(`${a.id()} / ${b.id()}`);
    }));
    const edges = cy.edges(":visible");
    const undrawable = edges.filter((e) => ![e.sourceEndpoint(), e.targetEndpoint()].every((p) => Number.isFinite(p.x) && Number.isFinite(p.y)))
      .map((e) => e.id());
    return { patho: nodes.filter((n) => n.data("kind") === "pathological").length, edges: edges.length, overlapping, undrawable };
  }), (d) => d.patho >= 8 && !d.overlapping.length && !d.undrawable.length);
  await page.uncheck("#show-patho");
  assert.ok(drawn.patho >= 8 && drawn.edges > 40, JSON.stringify(drawn));
  assert.deepEqual(drawn.overlapping, []);
  assert.deepEqual(drawn.undrawable, []);
  assert.deepEqual(warnings.filter((w) => /impossible to draw|deprecated/.test(w)), [], "cytoscape warns of nothing");
});

/** The digraph's drawn edges that pass through a vertex other than their ends (cytoscape's own geometry:
 * a bent edge is a quadratic curve through its control point's pull, a routed one its segments). */
function edgesUnderVertices() {
  return page.evaluate(() => {
    const cy = window.heapseg.digraph.cy, bad = [];
    const points = (e) => {
      const a = e.sourceEndpoint(), b = e.targetEndpoint(), out = [];
      if (String(e.style("curve-style")).includes("segments")) {
        const corners = [a, ...(e.segmentPoints() ?? []), b];
        for (let k = 0; k + 1 < corners.length; k++) {
          for (let i = 0; i < 20; i++) out.push({ x: corners[k].x + (corners[k + 1].x - corners[k].x) * i / 20,
            y: corners[k].y + (corners[k + 1].y - corners[k].y) * i / 20 });
        }
        return out;
      }
      const cps = e.controlPoints();
      const c = cps && cps.length ? cps[0] : { x: (a.x + b.x) / 2, y: (a.y + b.y) / 2 };
      for (let i = 1; i < 40; i++) {
        const t = i / 40, u = 1 - t;
        out.push({ x: u * u * a.x + 2 * t * u * c.x + t * t * b.x, y: u * u * a.y + 2 * t * u * c.y + t * t * b.y });
      }
      return out;
    };
    cy.edges().forEach((e) => {
      const along = points(e);
      cy.nodes().forEach((n) => {
        if (n.same(e.source()) || n.same(e.target())) return;
        const bb = n.boundingBox({ includeLabels: false, includeOverlays: false });
        if (along.some((p) => p.x > bb.x1 + 1 && p.x < bb.x2 - 1 && p.y > bb.y1 + 1 && p.y < bb.y2 - 1)) bad.push(`${e.id()} under ${n.id()}`);
      });
    });
    return bad;
  });
}

test("defect 12: no digraph edge passes under a vertex (the 20-region Look, and random digraphs)", async () => {
  assert.deepEqual(await edgesUnderVertices(), [], "the first Look of paper-heap");
  // A row of three: a straight 1 -> 3 ran under 2 and, with 2 -> 1, read as a two-cycle between 1 and 2.
  const row = { regions: [1, 2, 3].map((id) => ({ id, shape: "box", topmost: id === 2, object_id: 0, pixels: 100,
    centroid: [0, 0, 0], image_centroid: [60 + 70 * id, 120] })), edges: [[1, 3], [2, 1]], cycles: [] };
  const random = (seed) => {
    let s = seed;
    const r = () => ((s = (s * 1103515245 + 12345) % 2147483648) / 2147483648);
    const n = 20, regions = [];
    for (let id = 1; id <= n; id++) regions.push({ id, shape: ["flat", "box", "tube"][id % 3], topmost: r() < 0.3, object_id: 0,
      pixels: 100, centroid: [0, 0, 0], image_centroid: [40 + r() * 240, 30 + r() * 180] });
    const edges = [];
    for (let k = 0; k < 28; k++) {
      const u = 1 + Math.floor(r() * n), v = 1 + Math.floor(r() * n);
      if (u !== v && !edges.some(([a, b]) => a === u && b === v)) edges.push([u, v]);
    }
    return { regions, edges, cycles: [] };
  };
  const bad = [];
  for (const [name, graph] of [["row", row], ...[1, 2, 3, 4, 5].map((k) => [`random ${k}`, random(k)])]) {
    await page.evaluate((g) => window.heapseg.digraph.draw({ ...window.heapseg.state.frame, ...g }), graph);
    bad.push(...(await edgesUnderVertices()).map((x) => `${name}: ${x}`));
  }
  await page.evaluate(() => window.heapseg.digraph.draw(window.heapseg.state.frame));
  assert.deepEqual(bad, []);
});

/** Where the bar's items and the panels' headings are: one row, nothing cut, nothing outside its panel. */
function layoutProblems() {
  return page.evaluate(() => {
    const out = [];
    const bar = document.getElementById("bar").getBoundingClientRect();
    const items = [...document.querySelectorAll("#bar > .inline > *")].filter((e) => e.getClientRects().length);
    for (const el of items) {
      const r = el.getBoundingClientRect();
      if (r.right > bar.right + 0.5 || r.left < bar.left - 0.5) out.push(`bar: ${el.id || el.className || el.tagName} outside (${r.left}-${r.right})`);
      if (r.top < bar.top - 0.5 || r.bottom > bar.bottom + 0.5) out.push(`bar: ${el.id || el.tagName} on a second row`);
    }
    if (bar.height > 48) out.push(`bar: ${bar.height}px tall (wrapped)`);
    for (const h of document.querySelectorAll("section.panel:not([hidden]) > h2, section.panel > .tab:not([hidden]) > h2")) {
      const panel = h.closest("section.panel").getBoundingClientRect();
      for (const el of h.querySelectorAll("*")) {
        if (!el.getClientRects().length || el.closest("[hidden]")) continue;
        const r = el.getBoundingClientRect();
        if (r.right > panel.right + 0.5 || r.bottom > panel.bottom + 0.5) out.push(`${h.parentElement.id}: ${el.id || el.className || el.tagName} cut`);
        if (el.scrollWidth > el.clientWidth + 1 && getComputedStyle(el).overflow === "hidden") out.push(`${h.parentElement.id}: ${el.id || el.className} clipped`);
      }
    }
    const quality = document.getElementById("view3d-quality").getBoundingClientRect();
    if (quality.width < 10 || quality.height < 10) out.push("the 3D quality selector is not shown");
    return { out, bar: bar.height };
  });
}

test("defect 13: one header row that does not jump, headings not cut, at 1280x720 and 1024x768", async () => {
  try {
    for (const [width, height] of [[1280, 720], [1024, 768]]) {
      await page.setViewportSize({ width, height });
      for (const mode of ["false", "true"]) {
        if ((await body("presenting")) !== mode) await page.keyboard.press("p");
        await page.waitForTimeout(300);
        const { out, bar } = await settled(layoutProblems, (p) => !p.out.length);
        assert.deepEqual(out, [], `${width}x${height}, presenting ${mode}`);
        // The bar keeps its height whatever its items say: the speed, a strategy applied for the next Look.
        const speed = mode === "true" ? 20 : 0.3;
        await page.evaluate((v) => fetch("/api/session/speed", { method: "POST", headers: { "Content-Type": "application/json",
          "X-Client-Id": window.heapseg.clientId }, body: JSON.stringify({ speed: v }) }), speed);
        await page.evaluate(() => fetch("/api/strategies/apply", { method: "POST", headers: { "Content-Type": "application/json",
          "X-Client-Id": window.heapseg.clientId }, body: JSON.stringify({ text: window.heapseg.editor.text, name: "strategy-1" }) }));
        await waitFor(() => page.isVisible("#strategy-pending"), 5000, "the pending strategy said");
        await waitFor(async () => (await page.textContent("#speed-label")) === `${speed}×`, 5000, "the speed said");
        const again = await layoutProblems();
        assert.deepEqual(again.out, [], `${width}x${height}, presenting ${mode}, with the bar's longer texts`);
        assert.equal(again.bar, bar, "the bar did not jump");
        await shot(page, `e2e-a-bar-${width}-${mode}`);
      }
      if ((await body("presenting")) === "true") await page.keyboard.press("p");
    }
  } finally {
    await page.setViewportSize({ width: 1280, height: 720 });
  }
});

test("the README's first session: ambiguous projected at 1280x720, the scene-change breakpoint, a primitive, the help", async () => {
  await page.locator("#panel-digraph h2").click();
  if ((await body("presenting")) !== "true") await page.keyboard.press("p");
  await page.selectOption("#scene-select", "ambiguous");
  await waitFor(async () => (await page.evaluate(() => window.heapseg.state.frame?.scene)) === "ambiguous" && (await body("step")) === "0",
    60000, "the ambiguous scene");
  await page.click('.tabs button[data-tab="tools"]');
  await page.check("#bp-scene");
  await page.click("#btn-breakpoints");
  await waitFor(() => page.evaluate(() => window.heapseg.state.frame.breakpoints.scene_change.length === 1), 10000, "the breakpoint");
  await page.locator("#panel-digraph h2").click();
  await page.keyboard.press(" ");
  await waitFor(async () => (await body("step")) === "1", 60000, "the first Look");
  await waitFor(() => page.evaluate(() => window.heapseg.digraph.cy.nodes(".cycle").length > 0), 10000, "the cycle drawn");
  await waitFor(async () => Number(await body("step")) > 1 && (await body("running")) === "false", 120000, "the breakpoint to pause the run");
  const log = await page.evaluate(() => window.heapseg.state.log.filter((e) => e.kind === "breakpoint").map((e) => e.text));
  assert.deepEqual(log, ["breakpoint at step 4: the scene state changed: AMBIGUOUS → OVERLAPPED"], "as the README says");
  await waitFor(() => page.evaluate(() => window.heapseg.digraph.cy.nodes().length > 0 && window.heapseg.digraph.cy.nodes(".cycle").length === 0),
    10000, "the cycle broken");
  assert.deepEqual(await small(12), [], "every label readable, presenting");
  await page.click('.tabs button[data-tab="tools"]');
  await page.uncheck("#bp-scene");
  await page.click("#btn-breakpoints");
  await page.locator("#panel-digraph h2").click();
  await page.keyboard.press("Shift+ArrowRight");
  await waitFor(async () => (await body("held")) !== "", 60000, "one primitive");
  assert.match(await page.textContent("#decision .held"), /^Held inside \w+ .* started by “[^”]+” from OVERLAPPED/);
  await page.keyboard.press("?");
  await page.waitForSelector("dialog#help[open]");
  await shot(page, "e2e-a-readme-session");
  await page.keyboard.press("Escape");
  await page.keyboard.press("ArrowRight");
  await waitFor(async () => (await body("held")) === "" && (await body("step")) === "5", 60000, "the action finished");
  // Step 8: the trace, the digraph's picture and one file that reopens this moment.
  await page.click('.tabs button[data-tab="export"]');
  const save = async (id) => {
    const [d] = await Promise.all([page.waitForEvent("download"), page.click(id)]);
    return readFileSync(await d.path());
  };
  const trace = (await save("#export-trace")).toString().trim().split("\n").map((l) => JSON.parse(l));
  assert.deepEqual(trace.map((l) => l.step), [0, 1, 2, 3, 4]);
  assert.deepEqual([...(await save("#export-digraph")).subarray(0, 4)], [0x89, 0x50, 0x4e, 0x47], "a PNG");
  const scenario = JSON.parse((await save("#scenario-save")).toString());
  assert.deepEqual([scenario.scene_file, scenario.step], ["ambiguous.yaml", 5]);
  await page.keyboard.press("p");
  assert.deepEqual(errors, [], "no uncaught page error");
});

test("presentation mode, maximised panel, full screen, the help and the shortcuts", async () => {
  if ((await body("presenting")) === "true") await page.keyboard.press("p");
  // `?` opens the help, which lists the shortcuts; Esc closes it.
  await page.keyboard.press("?");
  await page.waitForSelector("dialog#help[open]");
  const help = await page.textContent("dialog#help");
  for (const k of ["Space", "→", "Shift + →", "←", "Backspace", "?", "P", "M", "F"]) assert.ok(help.includes(k), `help lists ${k}`);
  await page.keyboard.press("Escape");
  await waitFor(() => page.evaluate(() => !document.querySelector("dialog#help").open), 3000, "closed");
  // P: presentation mode scales text; M maximises the panel under the pointer; Esc goes back.
  const base = await page.evaluate(() => parseFloat(getComputedStyle(document.documentElement).fontSize));
  await page.keyboard.press("p");
  const scaled = await page.evaluate(() => parseFloat(getComputedStyle(document.documentElement).fontSize));
  assert.ok(scaled >= base * 1.25 - 0.01, `${base} -> ${scaled}`);
  const box = await page.locator("#panel-automaton").boundingBox();
  await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
  await page.keyboard.press("m");
  await waitFor(() => page.evaluate(() => document.getElementById("grid").dataset.maximised === "automaton"), 3000, "maximised");
  const big = await page.locator("#panel-automaton").boundingBox();
  assert.ok(big.width > 1200 && (await page.isHidden("#panel-digraph")), `maximised: ${big.width}px wide`);
  await page.waitForTimeout(300);
  const fit = await settled(() => page.evaluate(() => {
    const cy = window.heapseg.automaton.cy, bb = cy.elements(":visible").renderedBoundingBox();
    return bb.x1 >= 0 && bb.y1 >= 0 && bb.x2 <= cy.width() && bb.y2 <= cy.height();
  }), Boolean);
  assert.ok(fit, "the maximised automaton shows all of itself");
  assert.deepEqual(await small(12), [], "maximised, presenting: labels of 12 px and more");
  await shot(page, "e2e-a-maximised");
  await page.keyboard.press("Escape");
  await waitFor(() => page.evaluate(() => !document.getElementById("grid").dataset.maximised), 3000, "back to the grid");
  await page.click("#panel-digraph button.maximise");
  await waitFor(() => page.evaluate(() => document.getElementById("grid").dataset.maximised === "digraph"), 3000, "the corner button");
  await page.click("#panel-digraph button.maximise");
  await page.keyboard.press("f");
  await waitFor(() => page.evaluate(() => document.fullscreenElement !== null), 5000, "full screen");
  await page.keyboard.press("f");
  await waitFor(() => page.evaluate(() => document.fullscreenElement === null), 5000, "full screen left");
  await page.keyboard.press("p");
  // Space runs and pauses (slowly: the run waits 5 s between steps), → steps, ← scrubs back, Backspace resets;
  // nothing fires while typing.
  const speed = (v) => page.evaluate((x) => fetch("/api/session/speed", { method: "POST", headers: { "Content-Type": "application/json",
    "X-Client-Id": window.heapseg.clientId }, body: JSON.stringify({ speed: x }) }), v);
  await speed(0.05);
  await page.keyboard.press(" ");
  await waitFor(async () => (await body("running")) === "true", 20000, "Space ran");
  await page.keyboard.press(" ");
  await waitFor(async () => (await body("running")) === "false", 60000, "Space paused");
  await speed(1);
  const at = Number(await body("step"));
  await page.keyboard.press("ArrowRight");
  await waitFor(async () => Number(await body("step")) === at + 1, 60000, "→ stepped");
  await page.keyboard.press("ArrowLeft");
  await waitFor(async () => Number(await body("step")) === at, 20000, "← scrubbed back");
  await page.keyboard.press("ArrowRight");
  await waitFor(async () => Number(await body("step")) === at + 1, 20000, "→ scrubbed forward (no fork)");
  assert.equal(await page.evaluate(() => window.heapseg.state.frame.history), at + 2);
  await page.click("#seed");
  await page.keyboard.press("Backspace");
  await page.waitForTimeout(300);
  assert.notEqual(await body("step"), "0", "Backspace in the seed input edits it, it does not reset");
  await page.locator("#panel-digraph h2").click();
  await page.keyboard.press("Backspace");
  await waitFor(async () => (await body("step")) === "0", 30000, "Backspace reset");
  await page.fill("#seed", "0");
});

/** The 3D view once it has drawn and holds still: two screenshots 0.5 s apart alike (and `wanted` of it),
 * after at least 2.5 s. A loaded page on a busy machine may take far longer to draw its first scene. */
async function settledView(wanted = () => true) {
  await page.waitForTimeout(2500);
  let last = await page.locator("#viser").screenshot();
  const until = Date.now() + 60000;
  for (;;) {
    await page.waitForTimeout(500);
    const now = await page.locator("#viser").screenshot();
    if ((now.equals(last) && wanted(now)) || Date.now() > until) return now;
    last = now;
  }
}

test("the 3D view: camera presets, and a switch that turns it off", async () => {
  await page.locator("#panel-digraph h2").click();  // the keys go to the page, not to an input
  assert.equal(await page.isHidden("#viser"), true, "off (as the test started it)");
  assert.equal(await page.getAttribute("#viser", "src"), "about:blank");
  await page.keyboard.press("v");
  await waitFor(async () => (await page.getAttribute("#viser", "src")).startsWith("/viser/"), 5000, "on");
  const canvas = page.frameLocator("#viser").locator("canvas").first();
  await canvas.waitFor({ timeout: 60000 });
  const oblique = await settledView();
  await page.selectOption("#camera-preset", "top");
  await waitFor(async () => (await page.getAttribute("#viser", "src")).includes("initialCameraPosition=0%2C-0.02%2C0.95"), 5000, "the preset's camera");
  await page.frameLocator("#viser").locator("canvas").first().waitFor({ timeout: 60000 });
  const top = await settledView((shot) => !shot.equals(oblique));
  assert.notDeepEqual(top, oblique, "the view changed");
  await shot(page, "e2e-a-camera-top");
  await page.keyboard.press("c");
  assert.equal(await page.$eval("#camera-preset", (s) => s.value), "front", "C: the next preset");
  await page.keyboard.press("v");
  await waitFor(async () => (await page.getAttribute("#viser", "src")) === "about:blank", 5000, "off");
  assert.equal(await page.isVisible("#view3d-off"), true);
  await page.selectOption("#camera-preset", "oblique").catch(() => undefined);
  assert.deepEqual(errors, [], "no uncaught page error in the whole file");
});
