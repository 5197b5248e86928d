// Opens conav-station's pilot screen in Debian's headless Chromium (puppeteer-core) and, for
// every frame the page paints, reads the capture time the simulated camera painted into the
// image back from the canvas's pixels (time_strip.mjs), and records capture -> painted.
// Usage: node pilot_screen.mjs SCREEN_URL SECONDS SCREENSHOT.png
// Prints its findings as JSON after SECONDS (measured from the first frame painted).
import { launchChromium } from "./chromium.mjs";
import WebSocket from "ws";
import { decodeStrip } from "./time_strip.mjs";

const [url, secondsArg, screenshot] = process.argv.slice(2);
const seconds = Number(secondsArg || 10);
const { browser, close } = await launchChromium();
const out = { console_errors: [] };
const percentile = (sorted, p) =>
  sorted.length ? sorted[Math.min(sorted.length - 1, Math.floor(p * sorted.length))] : null;
try {
  const page = await browser.newPage();
  page.on("pageerror", (e) => out.console_errors.push(`uncaught: ${e}`));
  page.on("console", (m) => {
    if (m.type() === "error") out.console_errors.push(`console.error: ${m.text()}`);
  });
  await page.evaluateOnNewDocument(`window.decodeStrip = ${decodeStrip};`);
  await page.evaluateOnNewDocument(() => {
    window.__painted = [];
    window.__misread = 0;
    window.addEventListener("conav-painted", (e) => {
      // Now, in Unix microseconds, as the page paints: the clock the camera stamped with.
      const nowUs = (performance.timeOrigin + performance.now()) * 1000;
      const canvas = document.getElementById("view");
      const px = canvas.getContext("2d").getImageData(0, 0, 256, 32).data;
      const stamp = window.decodeStrip(px, 256);
      if (stamp === null) {
        ++window.__misread;
        return;
      }
      const now = performance.now();
      window.__painted.push({ number: e.detail.number, stamp_us: stamp,
        latency_ms: (nowUs - stamp) / 1000,
        // Where the time went: capture -> the page has the message, -> decoded, -> painted.
        arrived_ms: (nowUs - stamp) / 1000 - (now - e.detail.received),
        decode_ms: e.detail.decoded - e.detail.received, paint_ms: now - e.detail.decoded });
    });
  });
  await page.setViewport({ width: 960, height: 720 });
  await page.goto(url, { waitUntil: "load" });
  await page.waitForFunction(() => window.__painted.length > 0, { timeout: 30000 });
  const startedAt = await page.evaluate(() => {
    window.__painted = [];
    window.__misread = 0;
    return performance.now();
  });
  const statusLines = [];
  for (let t = 0; t < seconds; t += 0.5) {
    await new Promise((r) => setTimeout(r, 500));
    statusLines.push(await page.$eval("#status", (s) => s.textContent));
  }
  const seen = await page.evaluate(() => ({ painted: window.__painted, misread: window.__misread,
    now: performance.now(), path_shown: !document.getElementById("path").hidden }));
  const spanS = (seen.now - startedAt) / 1000;
  const latencies = seen.painted.map((p) => p.latency_ms).sort((a, b) => a - b);
  let increasing = true;
  for (let i = 1; i < seen.painted.length; ++i) {
    increasing = increasing && seen.painted[i].number > seen.painted[i - 1].number &&
      seen.painted[i].stamp_us > seen.painted[i - 1].stamp_us;
  }
  const stamps = seen.painted.map((p) => p.stamp_us);
  out.painted = seen.painted.length;
  out.misread = seen.misread;
  out.seconds = spanS;
  out.painted_per_s = seen.painted.length / spanS;
  // The camera's own rate over the frames painted: their capture times' span.
  out.captured_span_s = stamps.length > 1 ? (stamps[stamps.length - 1] - stamps[0]) / 1e6 : 0;
  out.numbers_increasing = increasing;
  out.frames_skipped = seen.painted.length > 1
    ? seen.painted[seen.painted.length - 1].number - seen.painted[0].number + 1 -
      seen.painted.length : 0;
  out.latency_ms = { p50: percentile(latencies, 0.5), p99: percentile(latencies, 0.99),
    min: latencies[0] ?? null, max: latencies[latencies.length - 1] ?? null };
  const p50 = (key) => percentile(seen.painted.map((p) => p[key]).sort((a, b) => a - b), 0.5);
  out.parts_p50_ms = { arrived: p50("arrived_ms"), decode: p50("decode_ms"), paint: p50("paint_ms") };
  out.status_lines = statusLines;
  out.path_shown = seen.path_shown;
  out.path_points = await page.$eval("#path", (c) => Number(c.dataset.points || 0));
  if (screenshot) await page.screenshot({ path: screenshot });
  // A page from another site in the pilot's browser must not get the camera: its Origin is
  // refused before any frame goes.
  out.foreign_origin_status = await new Promise((resolve) => {
    const ws = new WebSocket(url.replace(/^http/, "ws") + "ws", { origin: "http://elsewhere.example" });
    ws.on("unexpected-response", (req, res) => { resolve(res.statusCode); ws.terminate(); });
    ws.on("open", () => { resolve(101); ws.terminate(); });
    ws.on("error", () => resolve(-1));
  });
} catch (e) {
  out.error = String(e && e.stack || e);
} finally {
  await close();
}
console.log(JSON.stringify(out));
