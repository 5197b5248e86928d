// A Foxglove client on conav-server's Foxglove WebSocket endpoint, with Foxglove's own
// reference client (npm @foxglove/ws-protocol's FoxgloveClient over npm ws). It connects
// with the subprotocol it is given, subscribes to every channel as it is advertised, decodes
// every message with the channel's own schema (protobufjs, from the base64
// FileDescriptorSet), and stops once a session it saw is unadvertised (or at the time limit).
// Prints "ready" once it has the server's first advertise, then what it saw as one line of
// JSON. Usage: node foxglove_client.mjs URL SUBPROTOCOL SECONDS [--slow | --garbage]
// --slow: subscribes to everything, then never reads again (a client on a dead link).
// --garbage: sends what the protocol does not allow, and reports the statuses it gets.
// A refused handshake prints {"refused": HTTP_STATUS, "body": ...} instead.
import wsProtocol from "@foxglove/ws-protocol";
import WebSocket from "ws";
import protobuf from "protobufjs";
import descriptor from "protobufjs/ext/descriptor/index.js";

const { FoxgloveClient } = wsProtocol;  // A CommonJS package: its default export.

const [url, subprotocol, seconds, mode] = process.argv.slice(2);
const ws = new WebSocket(url, [subprotocol]);
const client = new FoxgloveClient({ ws });
const out = {
  subprotocol: null, server_info: null, statuses: [], channels: {}, counts: {},
  decode_errors: [], robot: {}, scene_entities: [], tf_children: [], unadvertised: [],
  guidance_at_goal: 0, command_seq_max: 0, errors: [],
};
const channels = new Map();   // channel id -> {topic, type}
const subscriptions = new Map();  // subscription id -> channel id
const sessionsSeen = new Set();
const entities = new Set(), tfChildren = new Set();
let done = null;
const finished = new Promise((resolve) => (done = resolve));
setTimeout(() => done("timeout"), Number(seconds) * 1000);

ws.on("upgrade", (res) => (out.subprotocol = res.headers["sec-websocket-protocol"] ?? null));
ws.on("unexpected-response", (req, res) => {
  let body = "";
  res.on("data", (d) => (body += d));
  res.on("end", () => {
    console.log(JSON.stringify({ refused: res.statusCode, body }));
    process.exit(0);
  });
});
client.on("error", (e) => out.errors.push(String(e?.message ?? e)));
client.on("close", () => done("closed"));
client.on("serverInfo", (info) => (out.server_info = info));
client.on("status", (s) => out.statuses.push({ level: s.level, message: s.message }));
client.on("advertise", (list) => {
  for (const c of list) {
    const root = protobuf.Root.fromDescriptor(descriptor.FileDescriptorSet.decode(Buffer.from(c.schema, "base64")));
    channels.set(c.id, { topic: c.topic, type: root.lookupType(c.schemaName) });
    out.channels[c.topic] = { id: c.id, encoding: c.encoding, schemaName: c.schemaName, schemaEncoding: c.schemaEncoding };
    const m = /^\/conav\/([^/]+)\//.exec(c.topic);
    if (m) sessionsSeen.add(m[1]);
    subscriptions.set(client.subscribe(c.id), c.id);
  }
  if (out.ready) return;
  out.ready = true;
  console.log("ready");
  if (mode === "--slow") ws._socket.pause();  // Never reads again: the server's queue fills.
  if (mode === "--garbage") {
    ws.send("this is not JSON");
    ws.send(JSON.stringify({ op: "subscribe", subscriptions: [{ id: 999, channelId: 4000000 }] }));
    ws.send(JSON.stringify({ op: "subscribe", subscriptions: [{ id: 1 }] }));
    ws.send(JSON.stringify({ op: "getParameters", parameterNames: [] }));
    ws.send(new Uint8Array([1, 2, 3]));
    setTimeout(() => done("garbage sent"), 1000);
  }
});
client.on("unadvertise", (ids) => {
  for (const id of ids) {
    const c = channels.get(id);
    if (c) out.unadvertised.push(c.topic);
    channels.delete(id);
  }
  if (out.unadvertised.some((t) => t.endsWith("/robot"))) done("unadvertised");
});
client.on("message", ({ subscriptionId, timestamp, data }) => {
  const channelId = subscriptions.get(subscriptionId);
  const c = channels.get(channelId);
  if (!c) {
    out.errors.push(`a message for subscription ${subscriptionId}, which has no channel`);
    return;
  }
  out.counts[c.topic] = (out.counts[c.topic] || 0) + 1;
  let msg;
  try {
    msg = c.type.toObject(c.type.decode(new Uint8Array(data.buffer, data.byteOffset, data.byteLength)),
      { defaults: true, longs: Number, enums: String });
  } catch (e) {
    out.decode_errors.push(`${c.topic}: ${e.message}`);
    return;
  }
  const kind = c.topic.split("/").pop();
  if (kind === "robot") {
    const r = (out.robot[c.topic] ??= { n: 0, first_ns: Number(timestamp), last_ns: 0, x: 0, y: 0, frame: msg.frame_id });
    r.n += 1;
    r.last_ns = Number(timestamp);
    r.x = msg.pose.position.x;
    r.y = msg.pose.position.y;
  } else if (kind === "scene" || kind === "force") {
    for (const e of msg.entities) entities.add(e.id);
  } else if (c.topic === "/tf") {
    for (const t of msg.transforms) tfChildren.add(`${t.parent_frame_id}->${t.child_frame_id}`);
  } else if (kind === "guidance") {
    if (msg.at_goal) out.guidance_at_goal += 1;
  } else if (kind === "command") {
    out.command_seq_max = Math.max(out.command_seq_max, msg.seq);
  } else if (kind === "scan") {
    const s = (out.scan ??= { n: 0, frame: msg.frame_id, beams: 0, hits: 0 });
    s.n += 1;
    s.beams = msg.ranges.length;
    s.hits = msg.ranges.filter((r) => Number.isFinite(r)).length;
  }
});

out.ended = await finished;
out.scene_entities = [...entities].sort();
out.tf_children = [...tfChildren].sort();
out.sessions_seen = [...sessionsSeen];
client.close();
console.log(JSON.stringify(out));
process.exit(0);
