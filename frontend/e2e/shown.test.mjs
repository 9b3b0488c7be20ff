// End-to-end, issue 14 part B: what the page shows beyond the robot's account, in Chromium against a real
// `heapseg serve`: the range image's colour scale and bar (defect 2), lost objects (defect 4), sensors
// sampled through actions (defect 5), what the robot is doing now, failures explained, the run summary,
// the truth beside the vision, export and sharing, slow-motion replay. One server, one page, few loads.
import assert from "node:assert/strict";
import { readFileSync } from "node:fs";
import { after, before, test } from "node:test";
import { launch, shot, startServer, waitFor } from "./harness.mjs";

const PORT = Number(process.env.E2E_SHOWN_PORT ?? 0);  // 0: a free port
let server, browser, page;
const errors = [];

const body = (key) => page.evaluate((k) => document.body.dataset[k], key);
const frame = () => page.evaluate(() => window.heapseg.state.frame);
const post = (path, data = {}) => page.evaluate(async ([p, d]) => {
  const r = await fetch(p, { method: "POST", headers: { "Content-Type": "application/json",
    "X-Client-Id": window.heapseg.clientId ?? "" }, body: JSON.stringify(d) });
  return r.json();
}, [path, data]);
const tab = (id) => page.click(`.tabs button[data-tab="${id}"]`);

async function reset(scene, seed = 0) {
  await post("/api/session/reset", { scene, seed });
  await waitFor(async () => { const f = await frame(); return f && f.step === 0 && f.history === 1 && f.seed === seed; },
    30000, `reset to ${scene}`);
}

async function steps(n) {
  for (let i = 0; i < n; i++) await post("/api/session/step");
  const want = (await fetch(server.base + "/api/session").then((r) => r.json())).step;
  await waitFor(async () => (await frame())?.step === want, 20000, `step ${want} shown`);
}

before(async () => {
  server = await startServer(PORT);
  browser = await launch();
  page = await browser.newPage({ viewport: { width: 1600, height: 950 }, acceptDownloads: true });
  page.on("pageerror", (e) => { errors.push(e.message); console.log("pageerror:", e.message); });
  await page.goto(server.base + "/");
  await page.waitForSelector("#conn.ok");
  await post("/api/session/lease", { client_id: await page.evaluate(() => window.heapseg.clientId), force: true });
});

after(async () => {
  await browser?.close();
  server?.proc.kill();
});

/** A made-up range image: a tray floor 800 mm away (±0.5 mm noise), a flat 3 mm high, a box 70 mm high,
 * and `far` pixels seen 3 m away past the tray's rim. */
function madeUp({ objects, far }) {
  const w = 320, h = 240, depth = new Uint16Array(w * h), labels = new Uint16Array(w * h);
  for (let i = 0; i < w * h; i++) depth[i] = 8000 + ((i * 7919) % 11) - 5;
  if (objects) {
    for (let v = 40; v < 100; v++) for (let u = 40; u < 120; u++) { depth[v * w + u] = 7970; labels[v * w + u] = 1; }
    for (let v = 140; v < 200; v++) for (let u = 180; u < 260; u++) { depth[v * w + u] = 7300; labels[v * w + u] = 2; }
  }
  for (let k = 0; k < far; k++) depth[k * 3] = 30000;
  const b64 = (a) => Buffer.from(a.buffer).toString("base64");
  return { step: 0, width: w, height: h, live: false, depth: b64(depth), labels: b64(labels) };
}

async function paintMadeUp(image) {
  const n = await page.evaluate(() => window.heapseg.range.frames);
  await page.evaluate((img) => {
    const bytes = (b64) => Uint8Array.from(atob(b64), (c) => c.charCodeAt(0));
    window.heapseg.range.show({ ...img, depth: bytes(img.depth), labels: bytes(img.labels) });
  }, image);
  await waitFor(() => page.evaluate((k) => window.heapseg.range.frames > k, n), 5000, "the made-up image painted");
}

const probe = (points) => page.evaluate((p) => window.heapseg.range.probe(p), points);
const distance = (a, b) => Math.hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);

test("defect 2: far pixels do not stretch the range colours; an empty tray is not red; a colour bar", async () => {
  await paintMadeUp(madeUp({ objects: true, far: 40 }));
  const [tray, flat, box] = await probe([[10, 220], [80, 70], [220, 170]]);
  assert.ok(tray[2] > tray[0], `the floor is a far (blue) colour: ${tray}`);
  assert.ok(box[0] > box[2], `the box is a near (red) colour: ${box}`);
  assert.ok(distance(flat, tray) > 60, `a 3 mm flat stands out from the floor: ${flat} vs ${tray}`);
  const scale = await page.evaluate(() => window.heapseg.range.scale);
  assert.ok(scale.hi < 8100, `the far end is the floor, not the far pixels: ${JSON.stringify(scale)}`);
  await paintMadeUp(madeUp({ objects: false, far: 40 }));
  const [empty] = await probe([[160, 120]]);
  assert.ok(empty[2] > empty[0], `an empty tray is the far colour, not red: ${empty}`);
  await paintMadeUp(madeUp({ objects: true, far: 0 }));
  assert.ok(await page.isVisible("#range-bar"), "a colour bar");
  const ticks = await page.textContent("#range-ticks");
  assert.match(ticks, /^0.*7[01]$/, `ticked from the floor (0) to the nearest (70 mm): ${ticks}`);
  assert.match(await page.textContent("#range-unit"), /mm .*floor 80[01] mm/);
  await shot(page, "e2e-b1-colour-bar");
});

test("defect 5 and intent: sensors sampled through a suction pick, threshold lines, cleared on reset; the target drawn", async () => {
  await reset("overlapped.yaml");
  await tab("sensors");
  await steps(1);
  const seen = { live: false, intent: null };
  const watch = setInterval(async () => {
    try {
      const s = await page.evaluate(() => ({ live: window.heapseg.sensors.live, shapes: window.heapseg.range.intentShapes.length,
        line: document.querySelector("#range-intent")?.textContent ?? "" }));
      if (s.live) seen.live = true;
      if (s.shapes && /now:/.test(s.line)) seen.intent = s.line;
    } catch { /* busy */ }
  }, 40);
  await steps(1);
  clearInterval(watch);
  const f = await frame();
  assert.equal(f.request.kind, "pick");
  assert.equal(f.intent.tool, "suction");
  const trace = await page.evaluate(() => window.heapseg.sensors.trace);
  assert.equal(trace.step, f.step);
  assert.ok(trace.times.length > 20, `samples through the action: ${trace.times.length}`);
  assert.ok(Math.max(...trace.readings.vacuum) >= 20, `the cup's vacuum during the pick: ${Math.max(...trace.readings.vacuum)} kPa`);
  assert.ok(trace.times[trace.times.length - 1] > 0.5, "a time axis of the action's seconds");
  const limits = await page.$eval('.chart[data-sensor="vacuum"] canvas', (c) => c.dataset.limits);
  assert.match(limits, /holds an object/);
  assert.ok(seen.live, "live samples came while the action ran");
  assert.match(seen.intent ?? "", /pick with suction/, "the intent was shown while the robot acted");
  const shapes = await page.evaluate(() => window.heapseg.range.intentShapes);
  assert.ok(shapes.some((s) => s.kind === "point" && s.pixels.length === 1), "the target point on the range image");
  assert.match(await page.textContent("#range-intent"), new RegExp(`step ${f.step}: pick with suction region ${f.request.target_region}`));
  // The labels on the range image (readable-sized: see the presentation tests) stay inside it and apart.
  const { boxes, width, height } = await page.evaluate(() => window.heapseg.range.labelBoxes());
  assert.ok(boxes.length >= 2, `labels drawn: ${boxes.length}`);
  const inside = (b) => b.x >= 0 && b.y >= 0 && b.x + b.w <= width && b.y + b.h <= height;
  assert.deepEqual(boxes.filter((b) => !inside(b)), [], `labels inside the ${width}x${height} image`);
  const apart = (a, b) => a.x + a.w <= b.x || b.x + b.w <= a.x || a.y + a.h <= b.y || b.y + b.h <= a.y;
  assert.ok(boxes.every((a, i) => boxes.slice(i + 1).every((b) => apart(a, b))), `labels apart: ${JSON.stringify(boxes)}`);
  await shot(page, "e2e-b2-sensors");
});

test("defect 5 and failures: charts cleared by a reset; a failed pick explained; the run summary", async () => {
  // Defect 4 (an object lost said as simulation truth) is tested on the server (tests/server/test_shown_truth.py):
  // the planned hand no longer drops anything on the shipped heaps' first steps, and a page cannot throw one.
  await reset("porous.yaml", 0);  // step 4: the cup cannot seal on the porous parcel
  await waitFor(() => page.evaluate(() => window.heapseg.sensors.trace.times.length === 0 &&
    document.querySelectorAll("#charts .chart").length === 0), 10000, "the charts cleared by the reset");
  await tab("log");
  await steps(4);
  const f = await frame();
  assert.equal(f.pathological, "unable_to_pick");
  const detail = await page.textContent('#log li.pathological[data-step="4"] .detail');
  assert.match(detail, /primitive vacuum_on in state GRASP gave 'leak'.*vacuum [\d.]+ kPa/);
  await tab("summary");
  await waitFor(() => page.evaluate(() => window.heapseg.summary.summary?.steps === 4), 10000, "the summary");
  const s = await page.evaluate(() => window.heapseg.summary.summary);
  assert.equal(s.objects_lost, 0);
  assert.equal(s.pathological.unable_to_pick, 1);
  assert.match(await page.textContent("#summary"), /picks that succeeded\s*2 of 3/);
  await shot(page, "e2e-b3-failed");
});

test("the truth beside the vision: on flat-over-box the page says vision is wrong", async () => {
  await reset("flat-over-box.yaml", 0);
  await tab("truth");
  await steps(1);
  await waitFor(() => page.evaluate(() => window.heapseg.truth.report?.step === 1), 15000, "the truth report");
  const text = await page.textContent("#truth");
  assert.match(text, /Vision is wrong:\s+vision DISPERSED, truth OVERLAPPED/);
  assert.match(text, /Hidden from the sensor.*hidden-box/s);
  assert.match(text, /covering-flat \(region \d+\) on hidden-box/);
  await shot(page, "e2e-b4-truth");
});

test("export and sharing: trace, pictures, a scenario file and a link reopen the same moment; slow motion", async () => {
  await reset("overlapped.yaml", 2);
  await steps(2);
  const want = await frame();
  await tab("export");
  const save = async (id) => {
    const [d] = await Promise.all([page.waitForEvent("download"), page.click(id)]);
    return { name: d.suggestedFilename(), bytes: readFileSync(await d.path()) };
  };
  const trace = await save("#export-trace");
  const lines = trace.bytes.toString().trim().split("\n").map((l) => JSON.parse(l));
  assert.deepEqual(lines.map((l) => l.step), [0, 1]);
  assert.match(trace.name, /\.jsonl$/);
  for (const id of ["#export-digraph", "#export-automaton", "#export-range"]) {
    const png = await save(id);
    assert.deepEqual([...png.bytes.subarray(0, 4)], [0x89, 0x50, 0x4e, 0x47], `${id} is a PNG`);
    assert.ok(png.bytes.length > 1000, `${id}: ${png.bytes.length} bytes`);
  }
  const file = await save("#scenario-save");
  const scenario = JSON.parse(file.bytes.toString());
  assert.deepEqual([scenario.format, scenario.seed, scenario.step], ["heapseg-scenario/1", 2, 2]);
  await page.click("#scenario-link");
  await waitFor(() => page.evaluate(() => window.heapseg.export.link.includes("#scenario=")), 10000, "the link");
  const link = await page.evaluate(() => window.heapseg.export.link);
  const same = (f) => ({ step: f.step, scene: f.scene, seed: f.seed, state: f.automaton_state, edges: f.edges, request: f.request });
  // Elsewhere: reset to another scene, then open the file; then, back at step 0, the link in a new tab.
  await reset("flat-over-box.yaml", 0);
  await page.setInputFiles("#scenario-open", { name: file.name, mimeType: "application/json", buffer: file.bytes });
  await waitFor(async () => { const f = await frame(); return f.scene === want.scene && f.step === want.step; }, 60000, "the file reopened");
  assert.deepEqual(same(await frame()), same(want));
  await post("/api/session/seek", { step: 0 });
  await waitFor(async () => (await frame()).step === 0, 20000, "back to step 0");
  await page.evaluate(() => fetch("/api/session/lease", { method: "DELETE", headers: { "X-Client-Id": window.heapseg.clientId } }));
  const other = await browser.newPage({ viewport: { width: 1280, height: 720 } });
  other.on("pageerror", (e) => errors.push(e.message));
  await other.goto(link);
  await waitFor(async () => { const f = await other.evaluate(() => window.heapseg.state.frame);
    return f && f.scene === want.scene && f.step === want.step; }, 60000, "the link reopened");
  assert.deepEqual(same(await other.evaluate(() => window.heapseg.state.frame)), same(want));
  assert.ok(!(await other.evaluate(() => location.hash)), "the link's fragment is cleared once opened");
  await other.close();
  await post("/api/session/lease", { client_id: await page.evaluate(() => window.heapseg.clientId), force: true });
  // Slow motion: the step's physics again through the live view (the pacing is checked in pytest at 0.5).
  const sim = want.sensor_trace.times.at(-1);
  const live = { images: 0, samples: false };
  const n0 = await page.evaluate(() => window.heapseg.range.frames);
  const watch = setInterval(async () => {
    try { if (await page.evaluate(() => window.heapseg.sensors.live)) live.samples = true; } catch { /* busy */ }
  }, 50);
  await page.selectOption("#replay-rate", "1");
  const t0 = Date.now();
  await page.click("#replay");
  await waitFor(async () => /Replayed step 2 at ×1/.test(await page.textContent("#message")), 120000, "the replay");
  clearInterval(watch);
  const wall = (Date.now() - t0) / 1000;
  assert.ok(wall >= 0.8 * sim, `${sim.toFixed(2)} s of simulation replayed in ${wall.toFixed(1)} s`);
  assert.ok(live.samples, "the charts followed the replay live");
  assert.ok((await page.evaluate(() => window.heapseg.range.frames)) - n0 >= 3, "live range images during the replay");
  assert.deepEqual(same(await frame()), same(want), "the replay changes nothing");
  assert.deepEqual(errors, []);
  await shot(page, "e2e-b5-share");
});
