// Drives conav's operator page in Debian's headless Chromium (puppeteer-core; nothing
// downloads a browser) and prints what it saw as JSON for the test to check.
// Usage: node operator_page.mjs PAGE_URL SESSION_ID WATCH_TOKEN SCREENSHOT.png [TIMEOUT_S]
// It prints "live" on a line of its own once the session's page is up (the test starts the
// robot and the station then, so the whole drive is seen), and its findings at the end.
import { launchChromium } from "./chromium.mjs";

const [url, session, token, screenshot, timeoutArg] = process.argv.slice(2);
const timeoutMs = 1000 * Number(timeoutArg || 90);
const { browser, close } = await launchChromium();
const out = { console_errors: [] };
// Every page fails the run on an uncaught exception, on an unhandled promise rejection and on
// anything written to console.error (a failed fetch, a refused resource included).
const watchErrors = async (page, name) => {
  page.on("pageerror", (e) => out.console_errors.push(`${name}: uncaught: ${e}`));
  page.on("console", (m) => {
    if (m.type() === "error") out.console_errors.push(`${name}: console.error: ${m.text()}`);
  });
  await page.evaluateOnNewDocument(() => {
    window.addEventListener("unhandledrejection", (e) =>
      console.error(`unhandled rejection: ${(e.reason && e.reason.stack) || e.reason}`));
  });
};
try {
  // 1. The session list.
  const list = await browser.newPage();
  await watchErrors(list, "list");
  await list.goto(url, { waitUntil: "load" });
  const row = `tr.session[data-session-id="${session}"]`;
  await list.waitForSelector(row, { timeout: 15000 });
  out.listed = await list.$eval(row, (tr) => ({
    state: tr.dataset.state, cells: [...tr.cells].map((c) => c.textContent) }));
  await list.close();

  // 2. The session, live, opened with its watch token in the fragment.
  const live = await browser.newPage();
  await watchErrors(live, "live");
  await live.setViewport({ width: 1180, height: 800 });
  await live.goto(`${url}#session=${session}&token=${token}`, { waitUntil: "load" });
  await live.waitForSelector("#robot", { timeout: 30000 });
  console.log("live");
  const read = () => live.evaluate(() => {
    const r = document.getElementById("robot");
    return {
      t: performance.now(), frames: Number(document.getElementById("status").dataset.frames),
      x: Number(r.dataset.x), y: Number(r.dataset.y),
      state: document.getElementById("status").dataset.sessionState,
      events: [...document.querySelectorAll("#events li.event")].map((li) => li.dataset.kind),
      tree: !!document.getElementById("tree"), path: !!document.getElementById("path"),
      obstacles: document.querySelectorAll("#layer-map .obstacle").length,
      rings: document.querySelectorAll("#layer-map .obstacle-ring").length,
      vectors: document.querySelectorAll("#layer-live .vector").length,
      trail_points: (document.getElementById("trail")?.getAttribute("points") || "").trim().split(/\s+/).length,
      plot_samples: Number(document.getElementById("plot-force").dataset.samples || 0),
    };
  });
  const samples = [];
  const start = Date.now();
  let shot = false;
  for (;;) {
    const s = await read();
    samples.push(s);
    if (!shot && s.x > 5.0) {
      // Half way across the default map: the tree, the path, the vectors and the plots all show.
      await live.screenshot({ path: screenshot });
      shot = true;
    }
    if (s.state === "at_goal" || Date.now() - start > timeoutMs) break;
    await new Promise((r) => setTimeout(r, 250));
  }
  await new Promise((r) => setTimeout(r, 500));  // The trail's last points.
  const last = await read();
  samples.push(last);
  // The update rate the page saw: frames counted by the page over the whole drive.
  const first = samples.find((s) => s.frames > 0) || samples[0];
  out.updates_per_s = (1000 * (last.frames - first.frames)) / (last.t - first.t);
  out.positions = samples.map((s) => [s.x, s.y]);
  out.last = last;
  out.seconds = (Date.now() - start) / 1000;
  if (!shot) await live.screenshot({ path: screenshot });

  // 3. A wrong token: an error, and nothing of the session drawn.
  const bad = await browser.newPage();
  await watchErrors(bad, "bad token");
  await bad.goto(`${url}#session=${session}&token=not-the-token`, { waitUntil: "load" });
  await bad.waitForFunction(() => !document.getElementById("error").hidden, { timeout: 10000 });
  out.bad_token = await bad.evaluate(() => ({
    error: document.getElementById("error").textContent,
    robot_drawn: !!document.getElementById("robot"),
    obstacles_drawn: document.querySelectorAll(".obstacle").length,
  }));
} finally {
  await close();
}
console.log(JSON.stringify(out));
