// Reads a ros2-profile conav recording as ROS 2's own tools would: npm's @mcap/core (indexed
// reader) for the file, @foxglove/rosmsg to parse each schema's ros2msg text (the file's own,
// with its dependencies) and @foxglove/rosmsg2-serialization to decode every CDR message
// with it and to write it again (the bytes must come back the same: nothing left unread,
// nothing misaligned). Checks the rosbag2 metadata record's YAML parses and holds what
// rosbag2's reader asks of it. Prints what it found as JSON for the test to check.
// Usage: node read_ros2_bag.mjs FILE.mcap
import { openIndexed } from "./mcap_file.mjs";
import { parse as parseMsg } from "@foxglove/rosmsg";
import { MessageReader, MessageWriter } from "@foxglove/rosmsg2-serialization";
import YAML from "yaml";

const { reader, close } = await openIndexed(process.argv[2]);

const codecs = new Map();
const schemas = {};
for (const [id, schema] of reader.schemasById) {
  const text = new TextDecoder().decode(schema.data);
  const definitions = parseMsg(text, { ros2: true });
  codecs.set(id, { read: new MessageReader(definitions), write: new MessageWriter(definitions) });
  schemas[schema.name] = { encoding: schema.encoding, dependencies: (text.match(/^MSG: /gm) || []).length };
}

// The rosbag2 record: its YAML as rosbag2's BagMetadata decoder reads it.
const records = {};
for await (const m of reader.readMetadata()) records[m.name] = Object.fromEntries(m.metadata);
const rosbag2 = records.rosbag2 || {};
let bag = null, bagError = null;
try {
  bag = YAML.parse(rosbag2.serialized_metadata || "");
} catch (e) {
  bagError = String(e);
}
const required = ["version", "storage_identifier", "duration", "starting_time", "message_count",
  "topics_with_message_count", "relative_file_paths", "compression_format", "compression_mode",
  "files", "custom_data", "ros_distro"];

const channels = [];
const qos = {};
for (const c of reader.channelsById.values()) {
  const meta = Object.fromEntries(c.metadata);
  let profiles = null;
  try {
    profiles = YAML.parse(meta.offered_qos_profiles);
  } catch (e) {
    profiles = String(e);
  }
  qos[c.topic] = profiles;
  channels.push({ topic: c.topic, encoding: c.messageEncoding, schema: reader.schemasById.get(c.schemaId).name,
    has_type_hash: "topic_type_hash" in meta });
}

const counts = {};
const out = {
  profile: reader.header.profile, library: reader.header.library,
  messages: 0, statistics_messages: Number(reader.statistics?.messageCount ?? -1n),
  schemas, channels, qos, counts,
  rosbag2_distro: rosbag2.ROS_DISTRO ?? null,
  bag: bag && { missing: required.filter((k) => !(k in bag)), version: bag.version,
    storage_identifier: bag.storage_identifier, message_count: bag.message_count,
    ros_distro: bag.ros_distro, topics: (bag.topics_with_message_count || []).map((t) => ({
      name: t.topic_metadata.name, type: t.topic_metadata.type, count: t.message_count,
      qos_history: t.topic_metadata.offered_qos_profiles?.[0]?.history })) },
  bag_error: bagError,
  roundtrip_mismatches: 0, first_mismatch: null,
  odom_last: null, odom_frames: null, odom_stamp_matches_log_time: true,
  force_max: 0, path_poses: 0, tree_points: 0, obstacle_namespaces: [], tf_children: [],
  map: null, scan: null,
};
const namespaces = new Set(), tfChildren = new Set();
for await (const m of reader.readMessages()) {
  const channel = reader.channelsById.get(m.channelId);
  const codec = codecs.get(channel.schemaId);
  const msg = codec.read.readMessage(m.data);
  const again = codec.write.writeMessage(msg);
  if (Buffer.compare(Buffer.from(again), Buffer.from(m.data)) !== 0) {
    out.roundtrip_mismatches += 1;
    out.first_mismatch ??= { topic: channel.topic, read: m.data.length, written: again.length };
  }
  out.messages += 1;
  counts[channel.topic] = (counts[channel.topic] || 0) + 1;
  switch (channel.topic) {
    case "/odom": {
      const p = msg.pose.pose;
      out.odom_last = { x: p.position.x, y: p.position.y, qz: p.orientation.z, qw: p.orientation.w,
        v: msg.twist.twist.linear.x };
      out.odom_frames = [msg.header.frame_id, msg.child_frame_id];
      const stamp = BigInt(msg.header.stamp.sec) * 1000000000n + BigInt(msg.header.stamp.nanosec);
      if (stamp !== m.logTime) out.odom_stamp_matches_log_time = false;
      break;
    }
    case "/tf":
      for (const t of msg.transforms) tfChildren.add(`${t.header.frame_id}->${t.child_frame_id}`);
      break;
    case "/conav/force":
      out.force_max = Math.max(out.force_max, Math.hypot(msg.wrench.force.x, msg.wrench.force.y));
      break;
    case "/conav/path":
      out.path_poses = msg.poses.length;
      break;
    case "/conav/tree":
      out.tree_points = msg.markers.reduce((n, k) => n + k.points.length, 0);
      break;
    case "/conav/obstacles":
      for (const k of msg.markers) namespaces.add(k.ns);
      break;
    case "/scan": {
      const stamp = BigInt(msg.header.stamp.sec) * 1000000000n + BigInt(msg.header.stamp.nanosec);
      const s = (out.scan ??= { frame: msg.header.frame_id, beams: 0, stamp_matches_log_time: true });
      s.beams = msg.ranges.length;
      if (stamp !== m.logTime) s.stamp_matches_log_time = false;
      break;
    }
    case "/map": {
      const data = msg.data;
      out.map = { width: msg.info.width, height: msg.info.height, resolution: msg.info.resolution,
        cells: data.length, occupied: data.filter((v) => v === 100).length,
        unknown: data.filter((v) => v === -1).length };
      break;
    }
  }
}
out.obstacle_namespaces = [...namespaces].sort();
out.tf_children = [...tfChildren].sort();
await close();
console.log(JSON.stringify(out));
