// conav's operator page: the session list, and one session live over a WebSocket.
// It draws what the server describes (a drawing of layers of shapes, server/report/
// scene_json.h): the drawing rules are the server's, this file only renders them.
"use strict";

const SVG = "http://www.w3.org/2000/svg";
const PLOT_WINDOW_S = 30;
const $ = (id) => document.getElementById(id);

// Credentials stay in the fragment or in this tab's session storage: never in a URL the
// server sees.
function fragment() {
  const p = new URLSearchParams(location.hash.slice(1));
  return { session: p.get("session"), token: p.get("token") };
}
function apiKey() { return sessionStorage.getItem("conav.api_key") || ""; }

function showError(message) {
  const e = $("error");
  e.textContent = message;
  e.hidden = false;
  $("status").dataset.state = "error";
}
function clearError() { $("error").hidden = true; $("error").textContent = ""; }

// ---- the session list ----

let listTimer = null;

async function refreshList() {
  const headers = {};
  if (apiKey()) headers.Authorization = "Bearer " + apiKey();
  let body;
  try {
    const r = await fetch("/api/sessions", { headers, cache: "no-store" });
    body = await r.json();
    if (!r.ok) throw new Error(body.error || r.statusText);
  } catch (err) {
    showError("Cannot list sessions: " + err.message);
    $("sessions").tBodies[0].replaceChildren();
    return;
  }
  clearError();
  $("status").dataset.state = "list";
  $("replica").textContent = "served by replica " + body.replica;
  const rows = body.sessions.map((s) => {
    const tr = document.createElement("tr");
    tr.className = "session";
    tr.dataset.sessionId = s.session_id;
    tr.dataset.state = s.state;
    const p = s.robot_pose;
    const cells = [s.session_id, s.state.replace("SESSION_STATE_", "").toLowerCase(),
      `${p.x.toFixed(2)}, ${p.y.toFixed(2)}, ${p.theta.toFixed(2)}`,
      s.pilot_connected ? "yes" : "no", s.robot_connected ? "yes" : "no",
      String(s.tree_nodes), s.plan_time_s.toFixed(2)];
    const names = ["id", "state", "pose", "pilot", "robot", "tree-nodes", "plan-time"];
    cells.forEach((text, i) => {
      const td = document.createElement("td");
      td.className = names[i] + (text === "yes" ? " yes" : text === "no" ? " no" : "");
      td.textContent = text;
      tr.appendChild(td);
    });
    tr.addEventListener("click", () => { location.hash = "session=" + s.session_id; });
    return tr;
  });
  $("sessions").tBodies[0].replaceChildren(...rows);
}

function showList() {
  $("title").textContent = "sessions";
  $("list-view").hidden = false;
  $("session-view").hidden = true;
  $("api-key").value = apiKey();
  refreshList();
  listTimer = setInterval(refreshList, 1000);
}

$("key-form").addEventListener("submit", (ev) => {
  ev.preventDefault();
  sessionStorage.setItem("conav.api_key", $("api-key").value);
  refreshList();
});

// ---- drawing ----

let view = null;  // { px_per_m, margin_px, bounds }

function px(x) { return view.margin_px + (x - view.bounds[0]) * view.px_per_m; }
function py(y) { return view.margin_px + (view.bounds[3] - y) * view.px_per_m; }
function pointsText(points) { return points.map((p) => px(p[0]).toFixed(1) + "," + py(p[1]).toFixed(1)).join(" "); }

function element(item) {
  let e;
  switch (item.shape) {
    case "rect": {
      const b = item.b;
      e = document.createElementNS(SVG, "rect");
      e.setAttribute("x", px(b[0])); e.setAttribute("y", py(b[3]));
      e.setAttribute("width", (b[2] - b[0]) * view.px_per_m);
      e.setAttribute("height", (b[3] - b[1]) * view.px_per_m);
      break;
    }
    case "circle": case "dot":
      e = document.createElementNS(SVG, "circle");
      e.setAttribute("cx", px(item.c[0])); e.setAttribute("cy", py(item.c[1]));
      e.setAttribute("r", item.shape === "circle" ? item.r * view.px_per_m : item.r_px);
      break;
    case "polyline":
      e = document.createElementNS(SVG, "polyline");
      e.setAttribute("points", pointsText(item.points));
      e.setAttribute("fill", "none");
      break;
    case "paths": {
      e = document.createElementNS(SVG, "path");
      const d = item.paths.map((line) => line.map((p, i) => (i ? "L" : "M") + px(p[0]).toFixed(1) + "," + py(p[1]).toFixed(1)).join(" "));
      e.setAttribute("d", d.join(" "));
      e.setAttribute("fill", "none");
      break;
    }
    case "line":
      e = document.createElementNS(SVG, "line");
      e.setAttribute("x1", px(item.a[0])); e.setAttribute("y1", py(item.a[1]));
      e.setAttribute("x2", px(item.b[0])); e.setAttribute("y2", py(item.b[1]));
      break;
    case "cross": {
      const x = px(item.c[0]), y = py(item.c[1]), s = item.size_px;
      e = document.createElementNS(SVG, "path");
      e.setAttribute("d", `M${x - s},${y - s} L${x + s},${y + s} M${x - s},${y + s} L${x + s},${y - s}`);
      e.setAttribute("fill", "none");
      break;
    }
    case "image": {  // A grid map: its picture in its frame (scene_json.h).
      const [cx, cy] = item.corner, [w, h] = item.size;
      e = document.createElementNS(SVG, "image");
      e.setAttribute("x", px(cx)); e.setAttribute("y", py(cy + h));
      e.setAttribute("width", w * view.px_per_m); e.setAttribute("height", h * view.px_per_m);
      e.setAttribute("preserveAspectRatio", "none");
      e.setAttribute("style", "image-rendering: pixelated");
      e.setAttribute("transform", `rotate(${-item.yaw * 180 / Math.PI} ${px(cx)} ${py(cy)})`);
      e.setAttribute("href", item.href);
      break;
    }
    default:
      throw new Error("unknown shape " + item.shape);
  }
  if (item.id) e.id = item.id;
  if (item.class) e.setAttribute("class", item.class);
  for (const [k, v] of Object.entries(item.data || {})) e.dataset[k] = v;
  for (const [k, v] of Object.entries(item.attrs || {})) e.setAttribute(k, v);
  return e;
}

function drawLayer(layer) {
  let g = $("layer-" + layer.id);
  if (!g) {
    g = document.createElementNS(SVG, "g");
    g.id = "layer-" + layer.id;
    $("scene").appendChild(g);
  }
  g.replaceChildren(...layer.items.map(element));
}

function drawScene(drawing) {
  view = drawing;
  const w = (drawing.bounds[2] - drawing.bounds[0]) * drawing.px_per_m + 2 * drawing.margin_px;
  const h = (drawing.bounds[3] - drawing.bounds[1]) * drawing.px_per_m + 2 * drawing.margin_px;
  const svg = $("scene");
  svg.setAttribute("width", w); svg.setAttribute("height", h);
  svg.setAttribute("viewBox", `0 0 ${w} ${h}`);
  const live = $("layer-live");
  svg.replaceChildren();
  drawing.layers.forEach(drawLayer);
  if (live) svg.appendChild(live);  // The robot stays on top until the next frame.
}

// ---- time plots (the last 30 s) ----

const series = { force: [], speed: [], clearance: [], "round-trip": [] };

function plot(name, t, value, digits) {
  const s = series[name];
  s.push([t, value]);
  while (s.length && s[0][0] < t - PLOT_WINDOW_S) s.shift();
  const box = $("plot-" + name);
  box.querySelector(".value").textContent = value.toFixed(digits);
  const svg = box.querySelector("svg");
  const w = +svg.getAttribute("width"), h = +svg.getAttribute("height");
  let lo = Math.min(0, ...s.map((p) => p[1])), hi = Math.max(...s.map((p) => p[1]));
  if (hi - lo < 1e-9) hi = lo + 1;
  let line = svg.querySelector("polyline");
  if (!line) { line = document.createElementNS(SVG, "polyline"); svg.appendChild(line); }
  line.setAttribute("points", s.map((p) => ((w * (p[0] - (t - PLOT_WINDOW_S))) / PLOT_WINDOW_S).toFixed(1) + "," + (h - 2 - ((h - 4) * (p[1] - lo)) / (hi - lo)).toFixed(1)).join(" "));
  box.dataset.samples = s.length;
  box.dataset.max = hi;
}

// ---- one session live ----

let socket = null;
let frames = 0, frameTimes = [], firstT = null;

function showInfo(s) {
  const p = s.robot_pose;
  const rows = [["state", s.state.replace("SESSION_STATE_", "").toLowerCase()],
    ["robot", `${p.x.toFixed(2)}, ${p.y.toFixed(2)}, ${p.theta.toFixed(2)}`],
    ["pilot connected", s.pilot_connected ? "yes" : "no"],
    ["robot connected", s.robot_connected ? "yes" : "no"],
    ["tree", `${s.tree_nodes} nodes, planned in ${s.plan_time_s.toFixed(2)} s`],
    ["path", s.path_id === null ? "none" : "from node " + s.path_id]];
  $("info").replaceChildren(...rows.flatMap(([k, v]) => {
    const dt = document.createElement("dt"); dt.textContent = k;
    const dd = document.createElement("dd"); dd.textContent = v;
    dd.id = "info-" + k.replace(/ /g, "-");
    return [dt, dd];
  }));
  $("status").dataset.sessionState = s.state;
}

function addEvents(events) {
  const list = $("events");
  for (const e of events) {
    const li = document.createElement("li");
    li.className = "event event-" + e.kind;
    li.dataset.kind = e.kind;
    const t = document.createElement("span");
    t.className = "t";
    t.textContent = firstT === null ? "" : (e.t - firstT).toFixed(1) + " s";
    li.append(t, e.text);
    list.prepend(li);
  }
}

function onFrame(m) {
  if (firstT === null) firstT = m.t;
  drawLayer(m.live);
  if (m.path) drawLayer(m.path);
  const trail = $("trail");
  if (trail && m.trail_add.length) {
    const more = pointsText(m.trail_add);
    trail.setAttribute("points", (trail.getAttribute("points") + " " + more).trim());
  }
  showInfo(m.session);
  addEvents(m.events);
  const t = m.t - firstT;
  plot("force", t, m.plot.force_n, 2);
  plot("speed", t, m.plot.speed_mps, 2);
  plot("clearance", t, m.plot.clearance_m, 2);
  plot("round-trip", t, m.plot.round_trip_ms, 1);
  // The rate the page sees: frames over the last 2 s of its own clock.
  const now = performance.now();
  frameTimes.push(now);
  while (frameTimes[0] < now - 2000) frameTimes.shift();
  frames += 1;
  const st = $("status");
  st.dataset.frames = frames;
  st.dataset.fps = (frameTimes.length / Math.min(2, (now - frameTimes[0]) / 1000 || 1)).toFixed(1);
  st.textContent = `${st.dataset.fps} updates/s`;
}

// The session's camera, as the server sends it (binary: the frame's number and capture time,
// 16 bytes, then the JPEG): the newest is decoded and drawn, older ones waiting are dropped.
let cameraPending = null;
let cameraBusy = false;
async function showCamera(buffer) {
  cameraPending = buffer;
  if (cameraBusy) return;
  cameraBusy = true;
  const canvas = $("camera");
  while (cameraPending) {
    const b = cameraPending;
    cameraPending = null;
    let bitmap;
    try {
      bitmap = await createImageBitmap(new Blob([new Uint8Array(b, 16)], { type: "image/jpeg" }));
    } catch (err) {
      continue;  // Not an image this browser decodes: wait for the next.
    }
    if (canvas.width !== bitmap.width || canvas.height !== bitmap.height) {
      canvas.width = bitmap.width;
      canvas.height = bitmap.height;
    }
    canvas.getContext("2d").drawImage(bitmap, 0, 0);
    bitmap.close();
    canvas.hidden = false;
    canvas.dataset.frames = Number(canvas.dataset.frames) + 1;
    canvas.dataset.stamp = new DataView(b).getFloat64(8, true);
  }
  cameraBusy = false;
}

function showSession(id, token) {
  $("title").textContent = "session " + id;
  $("list-view").hidden = true;
  $("session-view").hidden = false;
  $("status").dataset.state = "connecting";
  const ws = new WebSocket((location.protocol === "https:" ? "wss://" : "ws://") + location.host + "/api/live");
  socket = ws;
  ws.binaryType = "arraybuffer";
  ws.onopen = () => ws.send(JSON.stringify(token ? { session: id, token } : { session: id, api_key: apiKey() }));
  ws.onmessage = (ev) => {
    if (typeof ev.data !== "string") {
      showCamera(ev.data);
      return;
    }
    const m = JSON.parse(ev.data);
    if (m.type === "error") {
      $("scene").replaceChildren();
      showError("The server refused: " + m.message);
    } else if (m.type === "scene") {
      clearError();
      $("status").dataset.state = "live";
      drawScene(m.drawing);
      showInfo(m.session);
    } else if (m.type === "frame") {
      onFrame(m);
    } else if (m.type === "end") {
      $("status").dataset.state = "ended";
      addEvents([{ kind: "ended", text: m.reason, t: firstT === null ? 0 : firstT }]);
    }
  };
  ws.onclose = () => {
    if (socket === ws && $("status").dataset.state === "live") $("status").dataset.state = "closed";
  };
}

function route() {
  clearInterval(listTimer);
  if (socket) { socket.close(); socket = null; }
  const f = fragment();
  if (f.session) {
    showSession(f.session, f.token);
  } else {
    showList();
  }
}

window.addEventListener("hashchange", () => location.reload());
route();
