// The robot's camera on the operator page, beside the map: opens a session's live page in
// Debian's headless Chromium, waits for camera frames, and reads the capture time painted
// into the last one back from the page's canvas (time_strip.mjs), beside the capture time the
// server sent with it. Prints its findings as JSON.
// Usage: node operator_camera.mjs PAGE_URL SESSION_ID WATCH_TOKEN [SECONDS]
import { launchChromium } from "./chromium.mjs";
import { decodeStrip } from "./time_strip.mjs";

const [url, session, token, secondsArg] = process.argv.slice(2);
const seconds = Number(secondsArg || 3);
const { browser, close } = await launchChromium();
const out = { console_errors: [] };
try {
  const page = await browser.newPage();
  page.on("pageerror", (e) => out.console_errors.push(`uncaught: ${e}`));
  page.on("console", (m) => {
    if (m.type() === "error") out.console_errors.push(`console.error: ${m.text()}`);
  });
  await page.setViewport({ width: 1180, height: 800 });
  await page.goto(`${url}#session=${session}&token=${token}`, { waitUntil: "load" });
  await page.waitForFunction(() => Number(document.getElementById("camera").dataset.frames) > 0,
    { timeout: 30000 });
  const count = () => page.$eval("#camera", (c) => Number(c.dataset.frames));
  const first = await count();
  await new Promise((r) => setTimeout(r, 1000 * seconds));
  out.frames_per_s = (await count() - first) / seconds;
  const last = await page.$eval("#camera", (c) => ({
    hidden: c.hidden, width: c.width, height: c.height, stamp_s: Number(c.dataset.stamp),
    px: Array.from(c.getContext("2d").getImageData(0, 0, 256, 32).data) }));
  out.shown = !last.hidden;
  out.width = last.width;
  out.height = last.height;
  out.header_stamp_s = last.stamp_s;
  out.painted_stamp_us = decodeStrip(last.px, 256);
} catch (e) {
  out.error = String(e && e.stack || e);
} finally {
  await close();
}
console.log(JSON.stringify(out));
