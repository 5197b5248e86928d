// The pilot's screen: the robot's latest camera frame, filling the window, and one status line.
// Frames come over /ws as binary messages (16 bytes: the frame's number and capture time, then
// the JPEG); the page decodes the newest, paints it at the next animation frame, and only then
// says {"painted": N}, so the station sends at most one frame ahead of the screen.
'use strict';

const view = document.getElementById('view');
const viewCtx = view.getContext('2d');
const pathCanvas = document.getElementById('path');
const statusLine = document.getElementById('status');
let pending = null;     // The newest frame not yet painted (older ones are dropped).
let painting = false;
let showPath = false;
let lastFrameAt = 0;    // performance.now() of the last frame painted.
let status = null;

function connect() {
  const ws = new WebSocket(`${location.protocol === 'https:' ? 'wss' : 'ws'}://${location.host}/ws`);
  ws.binaryType = 'arraybuffer';
  ws.onmessage = (e) => {
    if (typeof e.data !== 'string') {
      // Answered on the socket it came by: after a reconnect, a late answer goes nowhere.
      pending = {buffer: e.data, received: performance.now(), from: ws};
      if (!painting) paintNext();
      return;
    }
    const m = JSON.parse(e.data);
    if (m.type === 'hello') {
      showPath = m.show_path === true;
      pathCanvas.hidden = !showPath;
    } else if (m.type === 'status') {
      status = m.status;
      showStatus();
      if (showPath) drawPath(status.path || []);
    }
  };
  ws.onclose = () => {
    status = null;
    statusLine.textContent = 'no link to the station: reconnecting…';
    statusLine.className = 'warn';
    setTimeout(connect, 1000);
  };
}

async function paintNext() {
  painting = true;
  while (pending) {
    const {buffer, received, from} = pending;
    pending = null;
    const number = Number(new DataView(buffer).getBigUint64(0, true));
    const painted = () => {
      if (from.readyState === WebSocket.OPEN) from.send(JSON.stringify({painted: number}));
    };
    let bitmap;
    try {
      bitmap = await createImageBitmap(new Blob([new Uint8Array(buffer, 16)], {type: 'image/jpeg'}));
    } catch (err) {
      painted();  // Not an image this browser can decode: done with it, the next can come.
      continue;
    }
    const decoded = performance.now();
    await new Promise((resolve) => requestAnimationFrame(resolve));
    if (view.width !== bitmap.width || view.height !== bitmap.height) {
      view.width = bitmap.width;
      view.height = bitmap.height;
    }
    viewCtx.drawImage(bitmap, 0, 0);
    bitmap.close();
    lastFrameAt = performance.now();
    // For whoever measures the screen (tests/browser/pilot_screen.mjs): drawn, now; and when
    // the frame came and was decoded (performance.now()).
    window.dispatchEvent(new CustomEvent('conav-painted', {detail: {number, received, decoded}}));
    painted();
  }
  painting = false;
}

function showStatus() {
  const s = status;
  const parts = [];
  let warn = false;
  if (!s.link) {
    parts.push('no link to the server');
    warn = true;
  } else {
    parts.push(`link ${s.round_trip_ms.toFixed(0)} ms`);
  }
  if (s.setpoint_age_ms !== null) parts.push(`set-point ${s.setpoint_age_ms.toFixed(0)} ms old`);
  if (s.fading) {
    parts.push('force fading');
    warn = true;
  }
  if (s.planning) parts.push('planning');
  if (s.robot_lost) {
    parts.push('robot not heard');
    warn = true;
  }
  if (s.at_goal) parts.push('at goal');
  if (lastFrameAt === 0 || performance.now() - lastFrameAt > 2000) {
    parts.push('no camera');
    warn = true;
  }
  statusLine.textContent = parts.join(' · ');
  statusLine.className = warn ? 'warn' : '';
}

// The suggested path from above, the robot at the bottom centre facing up (training only).
function drawPath(points) {
  const c = pathCanvas.getContext('2d');
  const w = pathCanvas.width, h = pathCanvas.height, scale = h / 5;  // 5 m ahead fills it.
  c.clearRect(0, 0, w, h);
  c.fillStyle = 'rgba(0, 0, 0, 0.5)';
  c.fillRect(0, 0, w, h);
  c.strokeStyle = '#4cf';
  c.lineWidth = 3;
  c.beginPath();
  points.forEach(([ahead, left], i) => {
    const x = w / 2 - left * scale, y = h - 10 - ahead * scale;
    if (i === 0) c.moveTo(x, y); else c.lineTo(x, y);
  });
  c.stroke();
  pathCanvas.dataset.points = points.length;
  c.fillStyle = '#fff';
  c.beginPath();
  c.moveTo(w / 2, h - 18);
  c.lineTo(w / 2 - 6, h - 4);
  c.lineTo(w / 2 + 6, h - 4);
  c.fill();
}

connect();
