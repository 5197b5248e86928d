// Reads a conav recording with an independent MCAP reader (npm's @mcap/core, its
// McapIndexedReader: summary, chunk indexes and message indexes) and decodes every message
// with the protobuf schema embedded in the file (protobufjs, from the FileDescriptorSet),
// then prints what it found as JSON for the test to check.
// Usage: node read_mcap.mjs FILE.mcap
import { openIndexed } from "./mcap_file.mjs";
import protobuf from "protobufjs";
import descriptor from "protobufjs/ext/descriptor/index.js";

const { reader, close } = await openIndexed(process.argv[2]);

const types = new Map();
const schemas = [];
for (const [id, schema] of reader.schemasById) {
  if (schema.encoding !== "protobuf") throw new Error(`schema ${schema.name}: encoding ${schema.encoding}`);
  const root = protobuf.Root.fromDescriptor(descriptor.FileDescriptorSet.decode(schema.data));
  types.set(id, root.lookupType(schema.name));
  schemas.push(schema.name);
}

const counts = {};
const out = {
  messages: 0,
  statistics_messages: Number(reader.statistics?.messageCount ?? -1n),
  chunks: reader.chunkIndexes.length,
  schemas,
  channels: [...reader.channelsById.values()].map((c) => ({ topic: c.topic, encoding: c.messageEncoding, schema: reader.schemasById.get(c.schemaId).name })),
  counts,
  robot_x_min: Infinity, robot_x_max: -Infinity,
  replies_at_goal: 0, new_path_replies: 0, tree_nodes: 0, snapshot_events: [],
  pilot_seq_increasing: true,
};
// Field names as the schema has them (protobufjs keeps a descriptor's snake_case).
const field = (m, name) => m[name];
let lastSeq = -1;
for await (const m of reader.readMessages()) {
  const channel = reader.channelsById.get(m.channelId);
  const type = types.get(channel.schemaId);
  const msg = type.toObject(type.decode(m.data), { defaults: true, longs: Number });
  out.messages += 1;
  counts[channel.topic] = (counts[channel.topic] || 0) + 1;
  switch (channel.topic) {
    case "/robot/state":
      out.robot_x_min = Math.min(out.robot_x_min, field(msg.pose, "x_m"));
      out.robot_x_max = Math.max(out.robot_x_max, field(msg.pose, "x_m"));
      break;
    case "/pilot/guidance":
      if (field(msg, "at_goal")) out.replies_at_goal += 1;
      if (field(msg, "new_path")) out.new_path_replies += 1;
      break;
    case "/pilot/command":
      if (msg.seq <= lastSeq) out.pilot_seq_increasing = false;
      lastSeq = msg.seq;
      break;
    case "/session/tree":
      out.tree_nodes = msg.nodes.length;
      break;
    case "/session/snapshot":
      out.snapshot_events.push(...msg.events);
      break;
  }
}
await close();
console.log(JSON.stringify(out));
