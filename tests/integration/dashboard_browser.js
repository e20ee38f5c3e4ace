// Drives the dashboard's page in headless Chromium (Debian's /usr/bin/chromium through
// playwright-core) while the main scenario runs without its verifier (issue 11):
//   1. every component of the scenario shows, each with its state, all connected;
//   2. the segmenter's host, SIGKILLed here, turns failed, then connected again after its restart;
//   3. the picture of the LCCP labels changes when the scene does: the verifier, started here,
//      pushes an object (before it the picture of consecutive frames is compared too);
//   4. the evaluator's report (the dashboard's --report) shows its table of pushes.
// Screenshots go to OUT_DIR. Exit 0 when all hold, else 1 with the reason.
// Usage: node dashboard_browser.js URL SMX_BIN SCENARIO DOMAIN OUT_DIR EVAL_DIR
"use strict";
const { chromium } = require("playwright-core");
const { spawn } = require("child_process");
const path = require("path");

const [url, smx, scenario, domain, outDir, evalDir] = process.argv.slice(2);
const expected = ["simulator", "segmenter", "evaluator"];
const kLabels = "/perception/lccp/labels";

function fail(why) {
  console.error("dashboard_browser: " + why);
  process.exit(1);
}

// The states the page shows, by component name.
async function states(page) {
  return page.evaluate(() => {
    const out = {};
    for (const c of document.querySelectorAll(".component")) out[c.dataset.component] = c.dataset.state;
    return out;
  });
}

async function waitFor(page, what, pred, seconds) {
  const deadline = Date.now() + seconds * 1000;
  let last;
  while (Date.now() < deadline) {
    last = await pred();
    if (last) return last;
    await page.waitForTimeout(100);
  }
  fail(what + " within " + seconds + " s (page shows " + JSON.stringify(await states(page)) + ")");
}

// The <img> of the picture panel, drawn into a canvas: RGBA bytes.
async function pixels(page) {
  return page.evaluate(() => {
    const img = document.getElementById("pic");
    const c = document.createElement("canvas");
    c.width = img.naturalWidth;
    c.height = img.naturalHeight;
    const ctx = c.getContext("2d");
    ctx.drawImage(img, 0, 0);
    return Array.from(ctx.getImageData(0, 0, c.width, c.height).data);
  });
}

// The fraction of pixels that differ between two pictures of the same size.
function differing(a, b) {
  if (a.length !== b.length) return 1;
  let n = 0;
  for (let i = 0; i < a.length; i += 4) if (a[i] !== b[i] || a[i + 1] !== b[i + 1] || a[i + 2] !== b[i + 2]) ++n;
  return n / (a.length / 4);
}

async function nextPicture(page, seconds) {
  const before = await page.evaluate(() => window.smxPictures || 0);
  await waitFor(page, "a new picture of " + kLabels, async () => (await page.evaluate(() => window.smxPictures || 0)) > before, seconds);
  return pixels(page);
}

(async () => {
  const browser = await chromium.launch({ executablePath: "/usr/bin/chromium", args: ["--no-sandbox"] });
  const page = await browser.newPage({ viewport: { width: 1280, height: 1400 } });
  page.on("pageerror", (e) => fail("script error on the page: " + e));
  await page.goto(url);

  // 1. Every component with its state.
  await waitFor(page, "every component connected", async () => {
    const s = await states(page);
    return expected.every((n) => s[n] === "connected");
  }, 30);
  const shown = await states(page);
  for (const n of expected) if (!(n in shown)) fail("component " + n + " not on the page");
  await page.screenshot({ path: path.join(outDir, "1_connected.png"), fullPage: true });
  console.log("page shows " + JSON.stringify(shown));

  // 2. Killed: failed, then connected again (a new pid) after the restart.
  const status = await (await page.request.get(url + "api/status")).json();
  const seg = status.components.find((c) => c.name === "segmenter");
  if (!seg) fail("no segmenter in /api/status");
  process.kill(seg.pid, "SIGKILL");
  await waitFor(page, "segmenter failed after SIGKILL of pid " + seg.pid, async () => (await states(page)).segmenter === "failed", 10);
  await page.screenshot({ path: path.join(outDir, "2_failed.png"), fullPage: true });
  const error = await page.textContent('[data-component="segmenter"] .error');
  console.log("segmenter failed: " + error);
  if (!/killed by signal 9/.test(error)) fail("the failed segmenter's error does not say it was killed: " + error);
  await waitFor(page, "segmenter connected again", async () => (await states(page)).segmenter === "connected", 30);
  await page.screenshot({ path: path.join(outDir, "3_restarted.png"), fullPage: true });
  console.log("segmenter connected again");

  // 3. The labels' picture: consecutive frames of a still scene, then after the verifier's pushes.
  await page.selectOption("#pic-topic", kLabels);
  const first = await nextPicture(page, 20);
  const still = differing(first, await nextPicture(page, 10));
  await page.screenshot({ path: path.join(outDir, "4_labels_before.png"), fullPage: true });
  const verifier = spawn(smx, ["run", scenario, "--processes", "verifier", "--keep-running", "--domain", domain,
                               "--set", "evaluator.output_dir=" + evalDir], { stdio: "ignore" });
  await waitFor(page, "the verifier connected too (every component of the scenario)", async () => {
    const s = await states(page);
    return expected.concat(["verifier"]).every((n) => s[n] === "connected");
  }, 40);
  console.log("page shows all four: " + JSON.stringify(await states(page)));
  let moved = 0;
  const deadline = Date.now() + 60000;
  while (moved < Math.max(0.01, 3 * still) && Date.now() < deadline) moved = differing(first, await nextPicture(page, 10));
  await page.screenshot({ path: path.join(outDir, "5_labels_after_push.png"), fullPage: true });
  console.log(`labels picture: ${(100 * still).toFixed(2)} % of pixels differ between two frames before the push, ` +
              `${(100 * moved).toFixed(2)} % after it`);
  if (moved < Math.max(0.01, 3 * still)) fail("the labels' picture did not change when the verifier pushed");

  // 4. The evaluator's report (--report): its push table once the verifier's object came.
  await waitFor(page, "the report's table of pushes", async () => (await page.$('[data-table="pushes"] tbody tr')) !== null, 40);
  await page.screenshot({ path: path.join(outDir, "6_report.png"), fullPage: true });
  console.log("report shows " + (await page.$$('[data-table="pushes"] tbody tr')).length + " push rows");
  verifier.kill("SIGINT");
  await browser.close();
  console.log("dashboard_browser: ok, screenshots in " + outDir);
})().catch((e) => fail(e.stack || String(e)));
