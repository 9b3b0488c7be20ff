// End-to-end: the real page in Chromium against a real `heapseg serve` on scenes/overlapped.yaml.
import assert from "node:assert/strict";
import { after, before, test } from "node:test";
import { launch, shot, startServer, waitFor } from "./harness.mjs";

const PORT = Number(process.env.E2E_PORT ?? 0);  // 0: a free port
let server, browser, page;

const body = (key) => page.evaluate((k) => document.body.dataset[k], key);
const api = (path, init = {}) => fetch(server.base + path, init).then((r) => r.json());
const post = (path, data = {}) => page.evaluate(async ([p, d]) => {
  const r = await fetch(p, { method: "POST", headers: { "Content-Type": "application/json",
    "X-Client-Id": window.heapseg.clientId ?? "" }, body: JSON.stringify(d) });
  return r.json();
}, [path, data]);

before(async () => {
  server = await startServer(PORT);
  browser = await launch();
  page = await browser.newPage({ viewport: { width: 1600, height: 950 } });
  page.on("pageerror", (e) => console.log("pageerror:", e.message));
  await page.goto(server.base + "/");
  await page.waitForSelector("#conn.ok");
});

after(async () => {
  await browser?.close();
  server?.proc.kill();
});

/** Where the first digraph vertex that shows an object is on the page, with its region and object. The
 * digraph is drawn one animation frame after the step's highlight: wait for it. */
async function objectVertex() {
  await waitFor(() => page.evaluate(() => window.heapseg.digraph.cy.nodes().filter((x) => x.data("object") > 0).length > 0),
    10000, "the digraph of the Look");
  return page.evaluate(() => {
    const cy = window.heapseg.digraph.cy;
    const n = cy.nodes().filter((x) => x.data("object") > 0)[0];
    const p = n.renderedPosition();
    const box = cy.container().getBoundingClientRect();
    return { x: box.left + p.x, y: box.top + p.y, region: n.data("region"), object: n.data("object") };
  });
}

async function reset() {
  await page.click("#btn-reset");
  await waitFor(async () => (await body("step")) === "0", 20000, "reset");
}

test("the page loads with every panel", async () => {
  await reset();
  await page.click("#btn-step");
  await waitFor(async () => (await body("step")) === "1", 20000, "first step");
  await waitFor(() => page.evaluate(() => window.heapseg.digraph.cy.nodes().length >= 3), 10000, "the digraph");
  for (const id of ["#viser", "#range", "#digraph canvas", "#automaton canvas", "#log", "#timeline", "#bar"]) {
    assert.ok(await page.$(id), `${id} present`);
  }
  const counts = await page.evaluate(() => ({
    regions: window.heapseg.digraph.cy.nodes().length,
    states: window.heapseg.automaton.cy.nodes().length,
    images: window.heapseg.range.frames,
  }));
  assert.ok(counts.regions >= 3, `digraph vertices: ${counts.regions}`);
  assert.ok(counts.states >= 5, `automaton states: ${counts.states}`);
  assert.ok(counts.images >= 1);
  assert.match(await page.textContent("#scene-state"), /OVERLAPPED|DISPERSED|AMBIGUOUS|UNSTABLE/);
  const frame = page.frameLocator("#viser");
  await frame.locator("canvas").first().waitFor({ timeout: 20000 });
  await page.waitForTimeout(800);
  await shot(page, "e2e-1-loaded");
});

test("every registered panel is mounted where its place says, and the tabs show one at a time", async () => {
  const placed = await page.evaluate(() => window.heapseg.panels.map(({ id, slot }) => {
    const where = { bar: `#bar > [data-panel="${id}"]`, footer: `#timeline-bar > [data-panel="${id}"]`,
      grid: `#grid > section.panel#panel-${id}`, tab: `#panel-side > div.tab#tab-${id}` }[slot];
    const root = document.querySelector(where);
    return { id, slot, mounted: root !== null && root.childElementCount > 0, exposed: window.heapseg[id] !== undefined,
      button: slot !== "tab" || document.querySelector(`#panel-side > nav.tabs > button[data-tab="${id}"]`) !== null };
  }));
  assert.ok(placed.length >= 14, `panels: ${placed.map((p) => p.id).join(", ")}`);
  for (const p of placed) assert.deepEqual(p, { id: p.id, slot: p.slot, mounted: true, exposed: true, button: true });
  // Nothing on the page that no panel owns: every child of a slot is a panel's root.
  const orphans = await page.evaluate(() => [
    ...document.querySelectorAll("#bar > :not([data-panel]), #timeline-bar > :not([data-panel])"),
    ...document.querySelectorAll("#grid > :not(section.panel)"),
  ].length);
  assert.equal(orphans, 0);
  const tabs = placed.filter((p) => p.slot === "tab").map((p) => p.id);
  for (const tab of [...tabs.slice(1), tabs[0]]) {
    await page.click(`.tabs button[data-tab="${tab}"]`);
    const shown = await page.evaluate(() => [...document.querySelectorAll("#panel-side > .tab")].filter((t) => !t.hidden).map((t) => t.id));
    assert.deepEqual(shown, [`tab-${tab}`]);
    assert.deepEqual(await page.evaluate(() => [...document.querySelectorAll(".tabs button.active")].map((b) => b.dataset.tab)), [tab]);
  }
});

test("running overlapped with strategy 1 reaches EMPTY while the automaton highlight moves", async () => {
  await reset();
  await post("/api/session/speed", { speed: 20 });
  const seen = [];
  const watch = setInterval(async () => {
    try {
      const a = await page.evaluate(() => window.heapseg.automaton.active);
      if (seen[seen.length - 1] !== a) seen.push(a);
    } catch { /* page busy */ }
  }, 30);
  await page.click("#btn-run");
  await waitFor(async () => (await page.evaluate(() => window.heapseg.state.frame?.done)) === true, 90000, "the run to end");
  clearInterval(watch);
  const f = await page.evaluate(() => window.heapseg.state.frame);
  assert.equal(f.scene_state, "EMPTY");
  assert.ok(["EMPTY", "STOPPED"].includes(f.automaton_state), f.automaton_state);
  assert.ok(seen.includes("OVERLAPPED") && seen.some((s) => s === "EMPTY" || s === "STOPPED"), seen.join(" > "));
  assert.ok(new Set(seen).size >= 3, `highlight moved through ${seen.join(" > ")}`);
  const fired = await page.evaluate(() => window.heapseg.automaton.cy.edges(".fired").length);
  assert.ok(fired >= 1, "the transition just fired is lit");
  await shot(page, "e2e-2-empty");
});

test("pause, scrub back, resume (a fork)", async () => {
  await reset();
  await post("/api/session/speed", { speed: 1 });
  await page.click("#btn-run");
  await waitFor(async () => Number(await body("step")) >= 2, 30000, "two steps");
  const why = await page.evaluate(() => ({ f: window.heapseg.state.frame, log: window.heapseg.state.log.map((e) => e.text) }));
  if (!why.f.running) console.log("stopped by itself:", why.f.step, why.f.done, why.f.end_reason, why.log.slice(-4));
  await post("/api/session/pause");
  await waitFor(async () => (await body("running")) === "false", 20000, "pause");
  const history = await page.evaluate(() => window.heapseg.state.frame.history);
  await page.$eval("#timeline", (el) => { el.value = "1"; el.dispatchEvent(new Event("change")); });
  await waitFor(async () => (await body("step")) === "1", 20000, "scrub to step 1");
  const scrubbed = await page.evaluate(() => window.heapseg.state.frame);
  assert.equal(scrubbed.history, history, "scrubbing keeps the timeline");
  await page.click("#btn-step");
  await waitFor(async () => (await body("step")) === "2", 20000, "resume one step");
  assert.equal(await page.evaluate(() => window.heapseg.state.frame.history), 3, "forked at step 1");
  assert.ok(await page.$("#log li.fork"), "the fork is in the event log");
  await post("/api/session/speed", { speed: 20 });
  await page.click("#btn-run");
  await waitFor(async () => (await page.evaluate(() => window.heapseg.state.frame?.done)) === true, 90000, "resumed run to end");
  await shot(page, "e2e-3-forked");
});

test("a strategy edit with a mistake shows an inline error; the fixed edit applies", async () => {
  await page.click('.tabs button[data-tab="editor"]');
  await waitFor(() => page.evaluate(() => window.heapseg.editor.text.includes("heapseg-strategy/1")), 10000, "editor text");
  const good = await page.evaluate(() => window.heapseg.editor.text);
  const bad = good.replace("action: shake", "action: shaek");
  assert.notEqual(bad, good);
  await page.evaluate((t) => window.heapseg.editor.setText(t), bad);
  await page.click("#btn-validate");
  await page.waitForSelector(".cm-lint-marker-error", { timeout: 10000 });
  const status = await page.textContent("#editor-status");
  assert.match(status, /line \d+/);
  assert.match(status, /shaek/);
  await shot(page, "e2e-4-strategy-error");
  await page.evaluate((t) => window.heapseg.editor.setText(t), good.replace("max_failures: 4", "max_failures: 5"));
  await page.click("#btn-apply");
  await waitFor(async () => /applied/.test(await page.textContent("#editor-status")), 10000, "applied");
  assert.equal(await page.$(".cm-lint-marker-error"), null);
  await shot(page, "e2e-4-strategy-applied");
});

test("clicking a digraph vertex highlights the object in 3D", async () => {
  await page.click('.tabs button[data-tab="log"]');
  await reset();
  await page.click("#btn-step");
  await waitFor(async () => (await body("step")) === "1", 20000, "a Look");
  const target = await objectVertex();
  await page.mouse.click(target.x, target.y);
  await waitFor(async () => (await api("/api/debug/viewer")).selected === target.object, 10000, "3D selection");
  const viewer = await api("/api/debug/viewer");
  assert.ok(viewer.instances.length >= 1, "an instance is painted as selected");
  assert.equal(await page.evaluate(() => window.heapseg.range.selected), target.region);
  assert.equal(await page.evaluate((r) => window.heapseg.digraph.cy.getElementById(`r${r}`).hasClass("selected"), target.region), true);
  await page.waitForTimeout(1000);
  await shot(page, "e2e-5-selected");
});

test("a breakpoint on a state stops the run there", async () => {
  await page.click('.tabs button[data-tab="log"]');
  await reset();
  await post("/api/session/step");
  const second = await post("/api/session/step");
  const target = second.automaton_state;
  assert.ok(target && !second.done, `a state to stop in: ${target}`);
  await reset();
  await page.click('.tabs button[data-tab="tools"]');
  await page.fill("#bp-states", target);
  await page.click("#btn-breakpoints");
  await waitFor(() => page.evaluate((t) => window.heapseg.state.frame?.breakpoints.states.includes(t), target), 10000, "breakpoint set");
  await post("/api/session/speed", { speed: 20 });
  await page.click("#btn-run");
  await waitFor(async () => Number(await body("step")) >= 1 && (await body("running")) === "false", 60000, "the run to stop");
  const f = await page.evaluate(() => window.heapseg.state.frame);
  assert.equal(f.automaton_state, target, "stopped in the breakpoint's state");
  assert.ok(f.step <= 2, `stopped at the first entry (step ${f.step})`);
  assert.equal(f.done, false);
  assert.ok(await page.$("#log li.breakpoint"), "the breakpoint is in the event log");
  await shot(page, "e2e-6-breakpoint");
  await page.fill("#bp-states", "");
  await page.click("#btn-breakpoints");
  await waitFor(() => page.evaluate(() => window.heapseg.state.frame?.breakpoints.states.length === 0), 10000, "breakpoint cleared");
});

test("a manual push while paused changes the scene", async () => {
  await reset();
  await page.click("#btn-step");
  await waitFor(async () => (await body("step")) === "1" && (await page.evaluate(() => !window.heapseg.range.lastLive)), 20000, "a Look");
  const target = await objectVertex();
  await page.mouse.click(target.x, target.y);
  await waitFor(() => page.evaluate((r) => window.heapseg.state.selectedRegion === r, target.region), 5000, "selection");
  await page.evaluate(() => { window.__depthBefore = Array.from(window.heapseg.range.depth); });
  await page.click('.tabs button[data-tab="tools"]');
  await page.click('[data-manual="push"]');
  await waitFor(async () => (await body("step")) === "2" && (await page.evaluate(() => window.heapseg.range.step === 2 && !window.heapseg.range.lastLive)), 30000, "the push and its Look");
  const f = await page.evaluate(() => window.heapseg.state.frame);
  assert.equal(f.request.kind, "push");
  assert.equal(f.request.target_region, target.region);
  const moved = await page.evaluate(() => {
    const a = window.__depthBefore, b = window.heapseg.range.depth;
    let n = 0;
    for (let i = 0; i < b.length; i++) if (a[i] && b[i] && Math.abs(a[i] - b[i]) > 20) n++;  // > 2 mm
    return n;
  });
  await page.click('.tabs button[data-tab="log"]');
  assert.ok(await page.$("#log li.manual"), "the manual action is in the event log");
  await shot(page, "e2e-7-pushed");
  assert.ok(moved > 300, `range image pixels that changed by more than 2 mm: ${moved} (outcome ${f.pathological})`);
});

test("step one primitive holds the action between primitives; Step finishes it", async () => {
  await reset();
  await page.click("#btn-step");
  await waitFor(async () => (await body("step")) === "1", 20000, "a first step");
  await page.click("#btn-step-primitive");
  await waitFor(async () => (await body("held")) !== "", 20000, "held after a primitive");
  const first = await body("held");
  assert.match(await page.textContent("#held"), /Held inside \w+: state \w+, primitive \w+/);
  assert.equal(await body("step"), "1", "nothing recorded while held");
  await page.click("#btn-step-primitive");
  await waitFor(async () => (await body("held")) !== first || (await body("step")) === "2", 20000, "the next primitive");
  await shot(page, "e2e-8-held");
  await page.click("#btn-step");
  await waitFor(async () => (await body("step")) === "2" && (await body("held")) === "", 20000, "the action finished");
});

test("contact and force overlays switch on and off in the 3D view", async () => {
  await reset();
  await page.click("#btn-step");
  await waitFor(async () => (await body("step")) === "1", 20000, "a Look");
  await page.check("#show-contacts");
  await page.check("#show-forces");
  await waitFor(async () => {
    const o = (await api("/api/debug/viewer")).overlays;
    return o.contacts > 0 && o.forces > 0;
  }, 10000, "contacts and forces drawn");
  await page.waitForTimeout(800);
  await shot(page, "e2e-9-overlays");
  await page.uncheck("#show-contacts");
  await page.uncheck("#show-forces");
  await waitFor(async () => Object.keys((await api("/api/debug/viewer")).overlays).length === 0, 10000, "overlays off");
});

test("defect 14: reloading a tab and closing another (3D view on) logs no traceback", async () => {
  const other = await browser.newPage({ viewport: { width: 1280, height: 720 } });
  await other.goto(server.base + "/");
  await other.waitForSelector("#conn.ok");
  await other.frameLocator("#viser").locator("canvas").first().waitFor({ timeout: 60000 });
  await other.reload();
  await other.waitForSelector("#conn.ok");
  await other.close();
  await page.reload();
  await page.waitForSelector("#conn.ok");
  await page.waitForTimeout(1000);  // the server notices the closed sockets
  assert.doesNotMatch(server.log(), /Traceback/, "the server's log");
});
