// The independent reader of a run's run.mcap: Foxglove's own packages read and validate the file
// and decode every message, which must equal log.csv (every row, every mapped column, exact to
// the double) and summary.json. Then the file cut at random offsets must be rejected.
//
//   node tests/js/mcap_check.mjs RUN_DIR [--compression zstd|lz4|none] [--cuts N]
//
// Exit 0 when every check passed; 1 with the failures on stderr. Node 18 or later.

import { readFileSync } from "node:fs";
import { join } from "node:path";

import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import { loadDecompressHandlers } from "@mcap/support";
import { parse as parseMessageDefinition } from "@foxglove/rosmsg";
import rosmsg2 from "@foxglove/rosmsg2-serialization";

const { MessageReader } = rosmsg2;

const args = process.argv.slice(2);
const runDir = args[0];
const option = (name, fallback) => {
  const i = args.indexOf(name);
  return i >= 0 ? args[i + 1] : fallback;
};
const expectedCompression = option("--compression", "zstd");
const cuts = Number(option("--cuts", "200"));

const failures = [];
function check(ok, what) {
  if (!ok) {
    failures.push(what);
    if (failures.length <= 30) console.error(`FAIL ${what}`);
  }
}
const same = (a, b) => Object.is(a, b);

// ---- inputs ---------------------------------------------------------------------------------

function readCsv(path) {
  const lines = readFileSync(path, "utf8").split("\n").filter((l) => l.length > 0);
  const columns = lines[0].split(",");
  const number = (text) =>
    text === "nan" ? NaN : text === "inf" ? Infinity : text === "-inf" ? -Infinity : Number(text);
  const rows = lines.slice(1).map((l) => l.split(",").map(number));
  return { columns, rows };
}

const bytes = new Uint8Array(readFileSync(join(runDir, "run.mcap")));
const log = readCsv(join(runDir, "log.csv"));
const summaryJson = JSON.parse(readFileSync(join(runDir, "summary.json"), "utf8"));
const col = (name) => {
  const i = log.columns.indexOf(name);
  if (i < 0) throw new Error(`log.csv has no column ${name}`);
  return i;
};
const jointNames = log.columns.filter((c) => c.startsWith("q/")).map((c) => c.slice(2));
const decompressHandlers = await loadDecompressHandlers();

function readableOf(data) {
  return {
    size: async () => BigInt(data.byteLength),
    read: async (offset, size) => {
      if (offset + size > BigInt(data.byteLength)) throw new Error("read past the end");
      return data.subarray(Number(offset), Number(offset + size));
    },
  };
}

// ---- the indexed reader: magic, footer, summary CRC, indexes, chunk CRCs ----------------------

const reader = await McapIndexedReader.Initialize({ readable: readableOf(bytes), decompressHandlers });
check(reader.header.profile === "ros2", `header profile ${reader.header.profile}`);
check(reader.header.library.startsWith("teleop "), `header library ${reader.header.library}`);

const topics = [...reader.channelsById.values()].map((c) => c.topic).sort();
const expectedTopics = [
  "/contact/wrench", "/ee/pose", "/feedback/wrench", "/joint_commands", "/joint_states",
  "/robot_description", "/stylus/pose", "/target/pose", "/tf",
].sort();
check(JSON.stringify(topics) === JSON.stringify(expectedTopics), `topics ${topics}`);

const readers = new Map();  // channel id -> MessageReader
for (const channel of reader.channelsById.values()) {
  check(channel.messageEncoding === "cdr", `${channel.topic}: encoding ${channel.messageEncoding}`);
  const schema = reader.schemasById.get(channel.schemaId);
  check(schema.encoding === "ros2msg", `${channel.topic}: schema encoding ${schema.encoding}`);
  const definitions = parseMessageDefinition(new TextDecoder().decode(schema.data), { ros2: true });
  readers.set(channel.id, new MessageReader(definitions));
  const qos = channel.metadata.get("offered_qos_profiles");
  check(qos !== undefined && qos.startsWith("- history: "), `${channel.topic}: offered_qos_profiles`);
  const durability = channel.topic === "/robot_description" ? 1 : 2;  // transient_local, volatile
  check(qos.includes(`durability: ${durability}\n`), `${channel.topic}: durability ${qos}`);
}
for (const chunk of reader.chunkIndexes) {
  check(chunk.compression === (expectedCompression === "none" ? "" : expectedCompression),
        `chunk compression ${chunk.compression}`);
}

const rows = log.rows.length;
const stats = reader.statistics;
check(stats !== undefined, "no Statistics record");
// /joint_commands: the first row's command, then each change (bit for bit)
const commandColumns = jointNames.map((j) => col(`q_cmd/${j}`));
const bitsOf = (v) => { const b = new DataView(new ArrayBuffer(8)); b.setFloat64(0, v, true); return b.getBigUint64(0, true); };
let commands = 0;
for (let i = 0; i < rows; ++i) {
  if (i === 0 || commandColumns.some((c) => bitsOf(log.rows[i][c]) !== bitsOf(log.rows[i - 1][c]))) ++commands;
}
const expectedCount = (topic) => topic === "/robot_description" ? 1 : topic === "/joint_commands" ? commands : rows;
const totalMessages = 7 * rows + commands + 1;
check(stats.messageCount === BigInt(totalMessages), `messageCount ${stats.messageCount} for ${rows} rows`);
check(stats.channelCount === 9 && stats.schemaCount === 5, `channels ${stats.channelCount} schemas ${stats.schemaCount}`);
check(stats.chunkCount === reader.chunkIndexes.length, `chunkCount ${stats.chunkCount}`);
for (const [id, count] of stats.channelMessageCounts) {
  const topic = reader.channelsById.get(id).topic;
  check(count === BigInt(expectedCount(topic)), `${topic}: ${count} messages`);
}

// the metadata: rosbag2's and the summary
const metadata = new Map();
for await (const m of reader.readMetadata()) metadata.set(m.name, m.metadata);
check(metadata.get("rosbag2")?.get("ROS_DISTRO") !== undefined, "no rosbag2 ROS_DISTRO metadata");
const summary = metadata.get("teleop.summary");
check(summary !== undefined, "no teleop.summary metadata");
if (summary) {
  check(summary.get("scenario") === summaryJson.scenario, `summary scenario ${summary.get("scenario")}`);
  check(summary.get("interrupted") === String(summaryJson.interrupted), "summary interrupted");
  const skip = new Set(["scenario", "version", "commit", "duration_s", "interrupted", "warnings",
                        "variants", "expectations"]);
  const figures = new Map();
  for (const [key, value] of Object.entries(summaryJson)) {
    if (skip.has(key)) continue;
    if (value !== null && typeof value === "object") {
      for (const [k, v] of Object.entries(value)) figures.set(`${key}.${k}`, v);
    } else {
      figures.set(key, value);
    }
  }
  let count = 0;
  for (const [name, text] of summary) {
    if (name === "scenario" || name === "interrupted" || name === "version") continue;
    ++count;
    const json = figures.get(name);
    const value = Number(text === "nan" ? NaN : text === "inf" ? Infinity : text === "-inf" ? -Infinity : text);
    const ok = json === null ? !Number.isFinite(value) : same(json, value);
    check(figures.has(name) && ok, `summary ${name} = ${text}, summary.json ${json}`);
  }
  check(count === figures.size, `summary: ${count} figures, summary.json ${figures.size}`);
}

// ---- every message, decoded, against log.csv --------------------------------------------------

const byTopic = new Map(expectedTopics.map((t) => [t, []]));
let lastLogTime = -1n;
for await (const message of reader.readMessages({ validateCrcs: true })) {
  const channel = reader.channelsById.get(message.channelId);
  check(message.logTime >= lastLogTime, "messages out of log-time order");
  lastLogTime = message.logTime;
  const decoded = readers.get(message.channelId).readMessage(message.data);
  byTopic.get(channel.topic).push({ message, decoded });
}

const nsOf = (t) => BigInt(Math.round(t * 1e9));
const vec = (row, group, axes) => axes.map((a) => row[col(`${group}/${a}`)]);
const cmpVec = (got, want, what) => {
  for (let k = 0; k < want.length; ++k) check(same(got[k], want[k]), `${what}[${k}] ${got[k]} != ${want[k]}`);
};
function checkStamp(entry, t, what) {
  const ns = nsOf(t);
  check(entry.message.logTime === ns && entry.message.publishTime === ns, `${what}: log time`);
  const stamp = entry.decoded.header ? entry.decoded.header.stamp : entry.decoded.transforms[0].header.stamp;
  check(BigInt(stamp.sec) * 1000000000n + BigInt(stamp.nanosec ?? stamp.nsec) === ns, `${what}: stamp`);
}
function quatRotate(q, v) {  // q = {x,y,z,w}
  const { x, y, z, w } = q;
  const tx = 2 * (y * v[2] - z * v[1]), ty = 2 * (z * v[0] - x * v[2]), tz = 2 * (x * v[1] - y * v[0]);
  return [v[0] + w * tx + (y * tz - z * ty), v[1] + w * ty + (z * tx - x * tz), v[2] + w * tz + (x * ty - y * tx)];
}
function quatMul(a, b) {
  return {
    w: a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z,
    x: a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
    y: a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x,
    z: a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w,
  };
}

for (const topic of expectedTopics) {
  const n = expectedCount(topic);
  check(byTopic.get(topic).length === n, `${topic}: ${byTopic.get(topic).length} messages, expected ${n}`);
}
const description = byTopic.get("/robot_description")[0];
check(description?.message.logTime === 0n && description.decoded.data.includes("<robot"),
      "/robot_description: the URDF at t = 0");

const xyz = ["x", "y", "z"];
let maxTfError = 0;
let command = -1;  // the /joint_commands message in force
for (let i = 0; i < rows; ++i) {
  const row = log.rows[i];
  const t = row[col("t")];
  const get = (topic) => byTopic.get(topic)[i];
  const commandsSoFar = byTopic.get("/joint_commands");
  if (command + 1 < commandsSoFar.length && commandsSoFar[command + 1].message.logTime === nsOf(t)) ++command;
  for (const topic of expectedTopics) {
    if (topic === "/robot_description" || topic === "/joint_commands") continue;
    const e = get(topic);
    if (!e) continue;
    checkStamp(e, t, `${topic} row ${i}`);
    check(e.message.sequence === i, `${topic} row ${i}: sequence ${e.message.sequence}`);
  }
  const js = get("/joint_states")?.decoded;
  if (js) {
    check(JSON.stringify(js.name) === JSON.stringify(jointNames), `/joint_states names ${js.name}`);
    cmpVec(Array.from(js.position), jointNames.map((j) => row[col(`q/${j}`)]), `/joint_states ${i} position`);
    cmpVec(Array.from(js.velocity), jointNames.map((j) => row[col(`qd/${j}`)]), `/joint_states ${i} velocity`);
    cmpVec(Array.from(js.effort), jointNames.map((j) => row[col(`effort/${j}`)]), `/joint_states ${i} effort`);
  }
  const jc = commandsSoFar[command]?.decoded;
  check(jc !== undefined, `/joint_commands: none in force at row ${i}`);
  if (jc) {
    cmpVec(Array.from(jc.position), jointNames.map((j) => row[col(`q_cmd/${j}`)]), `/joint_commands ${i}`);
    check(jc.velocity.length === 0 && jc.effort.length === 0, `/joint_commands ${i}: velocity, effort empty`);
  }
  for (const [topic, group] of [["/stylus/pose", "stylus"], ["/target/pose", "target"], ["/ee/pose", "ee"]]) {
    const p = get(topic)?.decoded;
    if (!p) continue;
    cmpVec([p.pose.position.x, p.pose.position.y, p.pose.position.z], vec(row, group, xyz), `${topic} ${i}`);
    const o = p.pose.orientation;
    if (topic !== "/ee/pose") {
      cmpVec([o.x, o.y, o.z, o.w], [0, 0, 0, 1], `${topic} ${i} orientation`);
    } else {
      check(Math.abs(Math.hypot(o.x, o.y, o.z, o.w) - 1) < 1e-10, `/ee/pose ${i}: unit quaternion`);
    }
  }
  for (const [topic, values] of [["/contact/wrench", vec(row, "contact", ["fx", "fy", "fz"])],
                                 ["/feedback/wrench", vec(row, "feedback", xyz)]]) {
    const w = get(topic)?.decoded;
    if (!w) continue;
    cmpVec([w.wrench.force.x, w.wrench.force.y, w.wrench.force.z], values, `${topic} ${i}`);
    cmpVec([w.wrench.torque.x, w.wrench.torque.y, w.wrench.torque.z], [0, 0, 0], `${topic} ${i} torque`);
  }
  check(get("/stylus/pose")?.decoded.header.frame_id !== get("/target/pose")?.decoded.header.frame_id,
        "the stylus has a frame of its own");
  check(get("/feedback/wrench")?.decoded.header.frame_id === get("/stylus/pose")?.decoded.header.frame_id,
        "the feedback is in the stylus's frame");
  // /tf: a chain from the base to the tip whose composition is the end effector
  const tf = get("/tf")?.decoded.transforms;
  const ee = get("/ee/pose")?.decoded.pose;
  if (tf && ee) {
    check(tf.length === 7, `/tf ${i}: ${tf.length} transforms`);
    check(tf[0].header.frame_id === get("/ee/pose").decoded.header.frame_id, `/tf ${i}: from the base`);
    let p = [0, 0, 0];
    let q = { x: 0, y: 0, z: 0, w: 1 };
    for (let k = 0; k < tf.length; ++k) {
      if (k > 0) check(tf[k].header.frame_id === tf[k - 1].child_frame_id, `/tf ${i}: chain at ${k}`);
      const tr = tf[k].transform;
      const d = quatRotate(q, [tr.translation.x, tr.translation.y, tr.translation.z]);
      p = [p[0] + d[0], p[1] + d[1], p[2] + d[2]];
      q = quatMul(q, tr.rotation);
    }
    if (jointNames.every((j) => Number.isFinite(row[col(`q/${j}`)]))) {
      const error = Math.hypot(p[0] - ee.position.x, p[1] - ee.position.y, p[2] - ee.position.z);
      maxTfError = Math.max(maxTfError, error);
      const dq = Math.abs(q.x * ee.orientation.x + q.y * ee.orientation.y + q.z * ee.orientation.z +
                          q.w * ee.orientation.w);
      check(dq > 1 - 1e-9, `/tf ${i}: the composed rotation is /ee/pose's (|<q, q_ee>| = ${dq})`);
    }
  }
}
// the measured end effector (MuJoCo's site) and the URDF chain's FK agree to a millimetre
check(maxTfError < 1e-3, `/tf composed to ${maxTfError} m from /ee/pose`);

// ---- the stream reader over the whole file ----------------------------------------------------

function streamRead(data) {
  const stream = new McapStreamReader({ decompressHandlers, validateCrcs: true });
  stream.append(data);
  let messages = 0;
  let footer = false;
  for (let record; (record = stream.nextRecord()) !== undefined;) {
    if (record.type === "Message") ++messages;
    if (record.type === "Footer") footer = true;
  }
  return { messages, footer, done: stream.done() };
}
const whole = streamRead(bytes);
check(whole.done && whole.footer && whole.messages === totalMessages,
      `stream reader: done ${whole.done}, ${whole.messages} messages`);

// ---- a cut file is rejected, never read as a shorter valid file -------------------------------

let seed = 12345;
const random = () => ((seed = (seed * 1103515245 + 12345) % 2147483648) / 2147483648);
for (let k = 0; k < cuts; ++k) {
  const at = Math.floor(random() * bytes.byteLength);
  const cut = bytes.subarray(0, at);
  let rejected = false;
  try {
    const r = await McapIndexedReader.Initialize({ readable: readableOf(cut), decompressHandlers });
    for await (const m of r.readMessages({ validateCrcs: true })) void m;
  } catch {
    rejected = true;
  }
  check(rejected, `indexed reader accepted the file cut at ${at} of ${bytes.byteLength}`);
  if (k % 4 === 0) {
    let streamRejected = false;
    try {
      streamRejected = !streamRead(cut).done;
    } catch {
      streamRejected = true;
    }
    check(streamRejected, `stream reader accepted the file cut at ${at}`);
  }
}

if (failures.length > 0) {
  console.error(`${failures.length} check(s) failed`);
  process.exit(1);
}
console.log(`${runDir}/run.mcap: ${rows} rows, ${stats.messageCount} messages in ` +
            `${reader.chunkIndexes.length} chunks (${expectedCompression}) equal log.csv and ` +
            `summary.json; ${cuts} cuts rejected; /tf vs /ee/pose ${maxTfError.toExponential(2)} m`);
