// End-to-end: a server bound with an access token; the page asks for it, refuses a wrong one, works after.
import assert from "node:assert/strict";
import { after, before, test } from "node:test";
import { launch, shot, startServer, waitFor } from "./harness.mjs";

const PORT = Number(process.env.E2E_TOKEN_PORT ?? 0);  // 0: a free port
const TOKEN = "e2e-token-7Qx";
let server, browser, page;

before(async () => {
  server = await startServer(PORT, "scenes/overlapped.yaml", ["--token", TOKEN]);
  browser = await launch();
  page = await browser.newPage({ viewport: { width: 1600, height: 950 } });
  page.on("pageerror", (e) => console.log("pageerror:", e.message));
});

after(async () => {
  await browser?.close();
  server?.proc.kill();
});

test("without the token nothing but the config answers", async () => {
  const cfg = await (await fetch(`${server.base}/api/config`)).json();
  assert.deepEqual([cfg.token_required, cfg.authorized], [true, false]);
  assert.equal((await fetch(`${server.base}/api/session`)).status, 401);
  assert.equal((await fetch(`${server.base}/viser/`)).status, 401);
  const ok = await fetch(`${server.base}/api/session`, { headers: { Authorization: `Bearer ${TOKEN}` } });
  assert.equal(ok.status, 200);
});

test("the page asks for the token, refuses a wrong one, and works with the right one", async () => {
  await page.goto(server.base + "/");
  await page.waitForSelector("#token-dialog[open]", { timeout: 10000 });
  assert.equal(await page.textContent("#conn"), "connecting…", "no websocket before the token");
  await page.fill("#token-input", "wrong");
  await page.click('#token-form button[type="submit"]');
  await waitFor(async () => (await page.textContent("#token-error")) === "wrong token", 5000, "the refusal");
  assert.ok(await page.$("#token-dialog[open]"), "the dialog stays open");
  await shot(page, "e2e-token-1-asked");
  await page.fill("#token-input", TOKEN);
  await page.click('#token-form button[type="submit"]');
  await page.waitForSelector("#conn.ok", { timeout: 10000 });
  assert.equal(await page.$("#token-dialog[open]"), null, "the dialog closed");
  await waitFor(async () => (await page.evaluate(() => document.body.dataset.step)) === "0", 10000, "the first frame");
  await page.click("#btn-step");
  await waitFor(async () => (await page.evaluate(() => document.body.dataset.step)) === "1", 20000, "a step");
  await page.frameLocator("#viser").locator("canvas").first().waitFor({ timeout: 20000 });
  await page.reload();
  await page.waitForSelector("#conn.ok", { timeout: 10000 });
  assert.equal(await page.$("#token-dialog[open]"), null, "the cookie keeps the token across a reload");
  await page.waitForTimeout(800);
  await shot(page, "e2e-token-2-in");
});
