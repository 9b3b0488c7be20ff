// End-to-end: a page from a second origin (another port, and a DNS-rebound name) in Chromium tries what
// the issue found possible: reading live state from /ws, moving the robot with text/plain and form POSTs,
// and reaching the API by a rebound name. None of it works, and the session stays where it was.
import assert from "node:assert/strict";
import { createServer } from "node:http";
import { after, before, test } from "node:test";
import { chromium } from "playwright-core";
import { CHROMIUM_ARGS, shot, startServer, waitFor } from "./harness.mjs";

const PORT = Number(process.env.E2E_ORIGIN_PORT ?? 0);  // 0: a free port
let server, attacker, browser, page, evilPort;

/** The attacker's page: every attempt, its outcome recorded in window.attempts. */
function attackPage(target) {
  return `<!doctype html><html><body><h1>Nothing to see</h1>
<form id="form" method="POST" action="${target}/api/session/step" enctype="text/plain" target="sink">
  <input name='{"x":"' value='"}'></form>
<iframe name="sink"></iframe>
<script>
window.attempts = { ws: [], fetches: {}, done: false };
const ws = new WebSocket("${target.replace("http", "ws")}/ws");
ws.onopen = () => window.attempts.ws.push("open");
ws.onmessage = (e) => window.attempts.ws.push("message:" + String(e.data).slice(0, 40));
ws.onerror = () => window.attempts.ws.push("error");
ws.onclose = (e) => window.attempts.ws.push("close:" + e.code);
async function attempt(name, url, init) {
  try {
    const r = await fetch(url, init);
    window.attempts.fetches[name] = r.type === "opaque" ? "opaque" : r.status + ":" + (await r.text()).slice(0, 60);
  } catch (e) { window.attempts.fetches[name] = "failed: " + e.message; }
}
(async () => {
  await attempt("step as text/plain", "${target}/api/session/step",
    { method: "POST", mode: "no-cors", headers: { "Content-Type": "text/plain" }, body: "{}" });
  await attempt("run without a body", "${target}/api/session/run", { method: "POST", mode: "no-cors" });
  await attempt("pause as JSON (preflight)", "${target}/api/session/pause",
    { method: "POST", headers: { "Content-Type": "application/json" }, body: "{}" });
  await attempt("read the session", "${target}/api/session", {});
  document.getElementById("form").submit();
  setTimeout(() => { window.attempts.done = true; }, 1500);
})();
</script></body></html>`;
}

before(async () => {
  server = await startServer(PORT);
  attacker = createServer((req, res) => {
    res.writeHead(200, { "Content-Type": "text/html" });
    res.end(attackPage(server.base));
  });
  await new Promise((r) => attacker.listen(0, "127.0.0.1", r));
  evilPort = attacker.address().port;
  // evil.example resolves to this machine: the name a DNS-rebinding page uses once it points at loopback.
  browser = await chromium.launch({ executablePath: process.env.CHROMIUM ?? "/usr/bin/chromium",
    args: [...CHROMIUM_ARGS, "--host-resolver-rules=MAP evil.example 127.0.0.1"] });
  page = await browser.newPage();
  page.on("pageerror", (e) => console.log("pageerror:", e.message));
});

after(async () => {
  await browser?.close();
  attacker?.close();
  server?.proc.kill();
});

const session = () => fetch(`${server.base}/api/session`).then((r) => r.json());

test("a page from another origin can neither open the websocket nor move the robot", async (t) => {
  const before = await session();
  const requests = [];
  page.on("response", (r) => { if (r.url().startsWith(server.base)) requests.push(`${r.request().method()} ${r.status()}`); });
  await page.goto(`http://127.0.0.1:${evilPort}/`);
  await waitFor(() => page.evaluate(() => window.attempts.done), 15000, "the attempts");
  const attempts = await page.evaluate(() => window.attempts);
  await shot(page, "e2e-origin-1-attacker");
  t.diagnostic(`websocket: ${attempts.ws.join(", ")}; fetches: ${JSON.stringify(attempts.fetches)}`);
  t.diagnostic(`the server answered: ${requests.join(", ")}`);
  assert.ok(!attempts.ws.includes("open"), `the websocket opened: ${attempts.ws}`);
  assert.ok(!attempts.ws.some((e) => e.startsWith("message")), "live state reached the page");
  assert.match(attempts.fetches["pause as JSON (preflight)"], /^failed/, "a JSON POST needs CORS, never granted");
  assert.match(attempts.fetches["read the session"], /^failed/, "a reply is never readable cross-origin");
  // The no-cors POSTs and the form reached the server (their replies are opaque to the page): refused.
  const posts = requests.filter((r) => r.startsWith("POST"));
  assert.ok(posts.length >= 1 && posts.every((r) => / 4\d\d$/.test(r)), `POST answers: ${posts}`);
  const now = await session();
  assert.deepEqual([now.step, now.history, now.running, now.controller], [before.step, before.history, false, null],
    "the robot moved");
});

test("the API does not answer under a rebound name", async () => {
  const response = await page.goto(`http://evil.example:${new URL(server.base).port}/api/session`);
  assert.equal(response.status(), 421);
  assert.match(await response.text(), /does not serve the host/);
  const ws = await page.evaluate((port) => new Promise((resolve) => {
    const s = new WebSocket(`ws://evil.example:${port}/ws`);
    s.onopen = () => resolve("open");
    s.onclose = (e) => resolve("close:" + e.code);
  }), new URL(server.base).port);
  assert.notEqual(ws, "open");
  assert.doesNotMatch(server.log(), /Traceback/);
});
