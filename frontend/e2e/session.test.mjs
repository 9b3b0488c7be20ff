// End-to-end, issue 14 (part A): stepping, scrubbing, holding, saving, the running strategy, the log, the
// breakpoints and manual actions, in Chromium at 1280x720 against `heapseg serve` on scenes/overlapped.yaml.
// One server and one page for the whole file (a reload or a second tab where the test is about that).
import assert from "node:assert/strict";
import { after, before, test } from "node:test";
import { launch, shot, startServer, waitFor } from "./harness.mjs";

let server, browser, context, page;
const errors = [];

const body = (key) => page.evaluate((k) => document.body.dataset[k], key);
const frame = () => page.evaluate(() => window.heapseg.state.frame);
const get = (path) => fetch(server.base + path).then((r) => r.json());
const post = (path, data = {}) => page.evaluate(async ([p, d]) => {
  const r = await fetch(p, { method: "POST", headers: { "Content-Type": "application/json",
    "X-Client-Id": window.heapseg.clientId ?? "" }, body: JSON.stringify(d) });
  return r.json();
}, [path, data]);

async function open(p) {
  p.on("pageerror", (e) => errors.push(e.message));
  await p.goto(server.base + "/");
  await p.waitForSelector("#conn.ok");
  await p.waitForFunction(() => window.heapseg.editor.text.includes("heapseg-strategy/1"));
}

async function reset() {
  await post("/api/session/lease", { client_id: await page.evaluate(() => window.heapseg.clientId), force: true });
  await page.click("#btn-reset");
  await waitFor(async () => (await body("step")) === "0" && (await frame())?.history === 1, 20000, "reset");
}

async function step(n = 1) {
  for (let i = 0; i < n; i++) {
    const before = Number(await body("step"));
    await page.click("#btn-step");
    await waitFor(async () => Number(await body("step")) === before + 1, 30000, `step ${before + 1}`);
  }
}

async function scrub(to) {
  await page.$eval("#timeline", (el, v) => { el.value = String(v); el.dispatchEvent(new Event("input")); el.dispatchEvent(new Event("change")); }, to);
  await waitFor(async () => (await body("step")) === String(to), 20000, `scrub to ${to}`);
}

async function tab(name) {
  await page.click(`.tabs button[data-tab="${name}"]`);
}

before(async () => {
  server = await startServer(Number(process.env.E2E_SESSION_PORT ?? 0), "scenes/overlapped.yaml");
  browser = await launch();
  context = await browser.newContext({ viewport: { width: 1280, height: 720 } });
  // The 3D view off (its switch): software WebGL would take the CPU the simulation needs; view3d.test.mjs
  // and workbench.test.mjs test it.
  await context.addInitScript(() => { if (!localStorage.getItem("heapseg.view3d.on")) localStorage.setItem("heapseg.view3d.on", "off"); });
  page = await context.newPage();
  await open(page);
});

after(async () => {
  await browser?.close();
  server?.proc.kill();
});

test("stepping: numbers after a scrub (defect 1), a held action's cause (3), a manual pick's line (15), the names of transitions, the log following the step (11), Reset clearing the selection (15)", async () => {
  await page.setViewportSize({ width: 1280, height: 480 });  // a short log tab: the log must scroll
  try {
    await reset();
    await step();
    // Defect 3: held inside the next step's action, the decision names that step's transition.
    const looked = await frame();
    await page.click("#btn-step-primitive");
    await waitFor(async () => (await body("held")) !== "", 30000, "a held primitive");
    const held = (await frame()).held;
    assert.notEqual(held.transition, looked.fired_transition);
    const [cause, before] = await page.evaluate(([a, b]) => [window.heapseg.automaton.name(a), window.heapseg.automaton.name(b)],
      [held.transition, looked.fired_transition]);
    const line = await page.textContent("#decision .held");
    assert.ok(line.includes(`started by “${cause}” from ${looked.automaton_state}`), line);
    assert.ok(!line.includes(before), `the held line does not name the step before's “${before}”: ${line}`);
    await page.click("#btn-step");
    await waitFor(async () => (await body("step")) === "2" && (await body("held")) === "", 30000, "the action finished");
    assert.equal((await frame()).fired_transition, held.transition, "the step recorded is the one the held line named");

    // Defect 15: a manual pick's log line says what, with what, and what came of it.
    const region = (await frame()).regions.find((r) => r.object_id > 0);
    assert.ok(region, "a region to pick");
    await post("/api/session/select", { object_id: region.object_id, region_id: region.id });
    await waitFor(() => page.evaluate((r) => window.heapseg.state.selectedRegion === r, region.id), 5000, "selected");
    await tab("tools");
    await page.click('[data-manual="pick"]');
    await waitFor(async () => (await body("step")) === "3", 30000, "the manual pick");
    await tab("log");
    const manual = await page.textContent("#log li.manual");
    assert.match(manual, new RegExp(`manual pick of region ${region.id} with \\w+ → \\w+`));

    // Defect 1: scrub back, then forward to the end, and step: the numbers hold.
    await scrub(1);
    await scrub(3);
    await step();
    assert.match(await page.textContent("#timeline-label"), /^step 4 \/ 4/);
    const last = page.locator("#log li").last();
    assert.match(await last.textContent(), /^step 4 /, "the new log entry is step 4");
    await scrub(2);
    await last.locator("a").click();
    await waitFor(async () => (await body("step")) === "4", 20000, "the entry's step");
    assert.equal((await get("/api/session/summary")).steps, 4);

    // Defect 11: the log follows the newest entry, the current step after a scrub, and catches up on the
    // newest after its tab was hidden. Applying the running text again adds a log line each time.
    const text = await page.evaluate(() => window.heapseg.editor.text);
    const notes = async (k) => { for (let i = 0; i < k; i++) await post("/api/strategies/apply", { text, name: "strategy-1" }); };
    const inView = (sel) => page.$eval(sel, (li) => {
      const box = li.closest(".tab").getBoundingClientRect(), r = li.getBoundingClientRect();
      return r.top >= box.top - 1 && r.bottom <= box.bottom + 1;
    });
    await notes(12);
    await waitFor(() => page.evaluate(() => document.querySelectorAll("#log li").length >= 16), 10000, "the log filled");
    assert.ok(await page.$eval("#tab-log", (t) => t.scrollHeight > t.clientHeight + 100), "the log scrolls");
    await waitFor(() => inView("#log li:last-child"), 5000, "the newest entry in view");
    await scrub(1);
    await waitFor(() => inView("#log li.current"), 5000, "step 1's entry in view after the scrub");
    await scrub(4);
    await tab("sensors");
    await notes(6);
    await waitFor(() => page.evaluate(() => document.querySelectorAll("#log li").length >= 22), 10000, "more lines");
    await tab("log");
    await waitFor(() => inView("#log li:last-child"), 5000, "the newest entry in view after the tab was hidden");

    // The fired edge and the decision say the transition's name from the file (its note here), not a number.
    await scrub(1);
    const fired = await page.evaluate(() => window.heapseg.automaton.cy.edges(".fired").map((e) => e.style("label")));
    assert.deepEqual(fired, ["the first Look"]);
    assert.match(await page.textContent("#decision .cause"), /by “the first Look”/);

    // Defect 15: Reset clears the selection (region ids name nothing in a new episode).
    await post("/api/session/select", { object_id: region.object_id, region_id: 0 });
    await waitFor(() => page.evaluate(() => window.heapseg.state.selectedObject > 0), 5000, "selected again");
    await reset();
    await waitFor(() => page.evaluate(() => window.heapseg.state.selectedObject === 0 && window.heapseg.state.selectedRegion === 0), 5000, "cleared");
    assert.equal(await page.evaluate(() => window.heapseg.digraph.cy.nodes(".selected").length), 0);
  } finally {
    await page.setViewportSize({ width: 1280, height: 720 });
  }
});

test("defect 6: a bad file name is refused before anything is asked or sent; a failed overwrite is said", async () => {
  const asked = [], saves = [];
  const onDialog = async (d) => {
    asked.push(d.type());
    if (d.type() === "prompt") await d.accept(answer);
    else await d.accept();
  };
  let answer = "bad name!";
  page.on("dialog", onDialog);
  const onRequest = (r) => { if (r.url().includes("/save")) saves.push(r.url()); };
  page.on("request", onRequest);
  try {
    await page.click("#btn-save-scene");
    await waitFor(async () => /cannot name a file in scenes/.test(await page.textContent("#message")), 5000, "the scene name refused");
    await tab("editor");
    await page.click("#btn-save-strategy");
    await waitFor(async () => /cannot name a file in strategies/.test(await page.textContent("#editor-status")), 5000, "the strategy name refused");
    assert.deepEqual(asked, ["prompt", "prompt"], "no Overwrite? for a name that cannot be a file");
    assert.deepEqual(saves, [], "nothing sent");
    // An existing file: the page asks, and when the overwrite fails it says so (it threw, uncaught).
    let n = 0;
    await page.route("**/api/scenes/save", (route) => route.fulfill({ status: n++ === 0 ? 409 : 500, contentType: "application/json",
      body: JSON.stringify({ detail: n === 1 ? "overlapped.yaml is a shipped file: confirm to overwrite it" : "disk full" }) }));
    answer = "overlapped";
    const before = errors.length;
    await page.click("#btn-save-scene");
    await waitFor(async () => /not saved: disk full/.test(await page.textContent("#message")), 5000, "the failed overwrite said");
    assert.deepEqual(asked, ["prompt", "prompt", "prompt", "confirm"]);
    assert.deepEqual(errors.slice(before), [], "no uncaught page error");
  } finally {
    page.off("dialog", onDialog);
    page.off("request", onRequest);
    await page.unroute("**/api/scenes/save");
  }
});

test("defect 9: the header, a reloaded page and another tab show the strategy the session runs", async () => {
  await reset();
  await step();
  await tab("editor");
  const disk = await page.evaluate(() => window.heapseg.editor.text);
  const edited = disk.replace("max_failures: 4 ", "max_failures: 3 ");
  assert.notEqual(edited, disk);
  await page.evaluate((t) => window.heapseg.editor.setText(t), edited);
  await page.click("#btn-apply");
  await waitFor(async () => /applied/.test(await page.textContent("#editor-status")), 10000, "applied");
  await waitFor(() => page.isVisible("#strategy-pending"), 5000, "the header says what comes next");
  assert.match(await page.textContent("#strategy-pending"), /^next: strategy-1$/);
  assert.match(await page.getAttribute("#strategy-pending", "title"), /runs strategy-1 until the next Look/);
  await step();
  await waitFor(async () => !(await page.isVisible("#strategy-pending")), 5000, "applied at the Look");
  assert.match(await page.$eval("#strategy-switch", (s) => s.selectedOptions[0].textContent), /strategy-1 \(edited\)/);
  // A second tab and a reloaded one open the running text, not the file on disk.
  const other = await context.newPage();
  await open(other);
  assert.equal(await other.evaluate(() => window.heapseg.editor.text), edited);
  await other.close();
  await page.reload();
  await open(page);
  assert.equal(await page.evaluate(() => window.heapseg.editor.text), edited);
  // Unsaved edits: leaving asks first, and a reload brings them back.
  const draft = edited.replace("max_tool_retries: 2 ", "max_tool_retries: 1 ");
  await page.evaluate((t) => window.heapseg.editor.setText(t), draft);
  const asked = [];
  page.once("dialog", async (d) => { asked.push(d.type()); await d.accept(); });
  await page.reload();
  await open(page);
  assert.deepEqual(asked, ["beforeunload"]);
  assert.equal(await page.evaluate(() => window.heapseg.editor.text), draft, "the draft is back");
  assert.match(await page.textContent("#editor-status"), /unsaved edits/);
  // The switcher: another file, applied, runs from the next Look (here: Reset).
  await tab("editor");
  await page.click("#btn-revert");
  await page.selectOption("#strategy-switch", "strategy-2");
  await waitFor(async () => /strategy strategy-2 applied/.test(await page.textContent("#message")), 10000, "switched");
  await reset();
  await waitFor(async () => (await frame()).strategy === "strategy-2", 10000, "strategy-2 runs");
  assert.equal(await page.$eval("#strategy-switch", (s) => s.value), "strategy-2");
  assert.match(await page.evaluate(() => window.heapseg.editor.text), /name: strategy-2/);
  await page.selectOption("#strategy-switch", "strategy-1");
  await waitFor(async () => /strategy strategy-1 applied/.test(await page.textContent("#message")), 10000, "switched back");
  await reset();
  await waitFor(async () => (await frame()).strategy === "strategy-1", 10000, "strategy-1 runs again");
});

test("defect 10: overlay checkboxes show what the 3D view draws, after a reload too", async () => {
  await page.check("#show-contacts");
  await waitFor(async () => (await get("/api/debug/viewer")).overlays.contacts !== undefined, 10000, "contacts drawn");
  await page.reload();
  await open(page);
  assert.equal(await page.isChecked("#show-contacts"), true);
  assert.equal(await page.isChecked("#show-forces"), false);
  await page.uncheck("#show-contacts");
  await waitFor(async () => Object.keys((await get("/api/debug/viewer")).overlays).length === 0, 10000, "overlays off");
});

test("defect 15: the editor jumps to the error line", async () => {
  await tab("editor");
  const good = await page.evaluate(() => window.heapseg.editor.text);
  const lines = good.split("\n");
  const at = lines.findLastIndex((l) => l.includes("action: look"));
  assert.ok(at > 60, `an error far down the file (line ${at + 1})`);
  lines[at] = lines[at].replace("action: look", "action: lookk");
  await page.evaluate((t) => { window.heapseg.editor.setText(t); window.heapseg.editor.view.scrollDOM.scrollTop = 0; }, lines.join("\n"));
  await page.click("#btn-validate");
  await page.waitForSelector(".cm-lint-marker-error", { timeout: 10000 });
  const where = await page.evaluate(() => {
    const v = window.heapseg.editor.view;
    const head = v.state.selection.main.head;
    const coords = v.coordsAtPos(head);
    const box = v.scrollDOM.getBoundingClientRect();
    return { line: v.state.doc.lineAt(head).number, visible: !!coords && coords.top >= box.top && coords.bottom <= box.bottom };
  });
  assert.deepEqual(where, { line: at + 1, visible: true });
  await page.evaluate((t) => window.heapseg.editor.setText(t), good);
  await page.evaluate(() => { window.heapseg.editor.clean = window.heapseg.editor.text; });
});

test("defect 15: the scene-change breakpoint stops at a change, not at the first Look", async () => {
  await reset();
  await tab("tools");
  await page.check("#bp-scene");
  await page.click("#btn-breakpoints");
  await waitFor(async () => (await frame()).breakpoints.scene_change.length === 1, 10000, "set");
  await post("/api/session/speed", { speed: 20 });
  await page.click("#btn-run");
  await waitFor(async () => (await frame()).step >= 1 && (await body("running")) === "false", 60000, "the run to stop");
  const f = await frame();
  const log = await page.evaluate(() => window.heapseg.state.log.filter((e) => e.kind === "breakpoint").map((e) => e.text));
  assert.ok(f.step >= 2, `not at the first Look (stopped at step ${f.step}: ${log.join("; ")})`);
  assert.match(log.at(-1) ?? "", new RegExp(`^breakpoint at step ${f.step}: the scene state changed: OVERLAPPED → ${f.scene_state}$`));
  await page.uncheck("#bp-scene");
  await page.click("#btn-breakpoints");
  await waitFor(async () => (await frame()).breakpoints.scene_change.length === 0, 10000, "cleared");
});

test("one breakpoint on an @any entry of the file catches every copy of it", async () => {
  await tab("tools");
  const labels = await page.$$eval("#bp-transition-list label", (ls) => ls.map((l) => l.textContent.trim()));
  assert.equal(labels.filter((l) => l.startsWith("action budget spent")).length, 1, "one line for the @any entry");
  const box = '#bp-transition-list input[data-entry="transitions[2]"]';
  await page.check(box);
  await page.click("#btn-breakpoints");
  await waitFor(async () => (await frame()).breakpoints.transitions.length > 1, 10000, "set");
  const set = (await frame()).breakpoints.transitions.map(Number).sort((a, b) => a - b);
  const expected = await page.evaluate(() => window.heapseg.automaton.copiesOf("transitions[2]"));
  assert.deepEqual(set, expected);
  assert.ok(expected.length >= 8, `every state's copy: ${expected}`);
  await page.uncheck(box);
  await page.click("#btn-breakpoints");
  await waitFor(async () => (await frame()).breakpoints.transitions.length === 0, 10000, "cleared");
  await shot(page, "e2e-a-session");
  assert.deepEqual(errors, [], "no uncaught page error in the whole file");
});
