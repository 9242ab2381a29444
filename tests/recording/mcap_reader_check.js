// Reads a ddmr MCAP recording with the official MCAP readers (@mcap/core and @mcap/nodejs,
// tests/clients' lockfile) and decodes its messages with the parsers Foxglove uses
// (tests/clients/foxglove_decoders.js). Chunks are zstd: decompressed by Debian's zstd tool,
// the reference implementation (@mcap/core brings no decompressor of its own).
//
//   node mcap_reader_check.js sim FILE.mcap RUN.csv ROBOT   a closed recording (`ddmr sim`, or
//     a `ddmr run` that stopped) and the CSV written beside it:
//     the indexed reader (it needs the footer and summary); every per-sample channel has one
//     message per CSV row, and each decodes to that row's values
//   node mcap_reader_check.js cut FILE.mcap ROBOT MIN_ROWS  a recording cut by SIGKILL: the
//     indexed reader refuses it (no footer); the streaming reader reads it to its last complete
//     chunk: at least MIN_ROWS run-log rows, in order, each decoding; prints the row count
//
// Prints one line per check; exits 1 on the first failure.
"use strict";
const path = require("path");
const fs = require("fs");
const { execFileSync } = require("child_process");
const clients = process.env.DDMR_TEST_CLIENTS;
const { McapIndexedReader, McapStreamReader } = require(path.join(clients, "node_modules/@mcap/core"));
const { FileHandleReadable } = require(path.join(clients, "node_modules/@mcap/nodejs"));
const { channelReader, differences } = require(path.join(clients, "foxglove_decoders.js"));

const decompressHandlers = {
  zstd: (buffer, size) => {
    const out = execFileSync("zstd", ["-d", "-c", "-q"], { input: buffer, maxBuffer: 1 << 28 });
    if (BigInt(out.length) !== size) throw new Error(`zstd: ${out.length} bytes, not ${size}`);
    return new Uint8Array(out.buffer, out.byteOffset, out.length);
  },
};

function fail(msg) {
  console.log(`FAIL: ${msg}`);
  process.exit(1);
}

function readCsv(file) {
  const lines = fs.readFileSync(file, "utf8").trim().split("\n");
  const header = lines[0].split(",");
  const rows = lines.slice(1).map((l) => {
    const v = l.split(",").map(Number);
    return Object.fromEntries(header.map((h, i) => [h, v[i]]));
  });
  return { header, rows };
}

// What each per-sample channel must decode to, from a CSV row (the IDL's and the ROS 2
// messages' field names; values within the CSV's 9 significant digits; its t has 6 decimals,
// compared apart).
const fromRow = {
  state: (r) => ({
    x_m: r.x, y_m: r.y, theta_rad: r.theta, v_m_s: r.v, omega_rad_s: r.omega,
    ref_x_m: r.x_ref, ref_y_m: r.y_ref, ref_theta_rad: r.theta_ref, ref_v_m_s: r.v_ref,
    ref_omega_rad_s: r.omega_ref, e_x_m: r.e_x, e_y_m: r.e_y, e_theta_rad: r.e_theta, e_m: r.e,
    kp: r.kp, ki: r.ki, kd: r.kd, wheel_left_cmd_rad_s: r.wheel_left_cmd,
    wheel_right_cmd_rad_s: r.wheel_right_cmd, wheel_left_rad_s: r.wheel_left,
    wheel_right_rad_s: r.wheel_right,
  }),
  odom: (r) => ({
    pose: { pose: { position: { x: r.x, y: r.y, z: 0 },
                    orientation: { z: Math.sin(r.theta / 2), w: Math.cos(r.theta / 2) } } },
    twist: { twist: { linear: { x: r.v }, angular: { z: r.omega } } },
  }),
  reference_pose: (r) => ({
    pose: { position: { x: r.x_ref, y: r.y_ref },
            orientation: { z: Math.sin(r.theta_ref / 2), w: Math.cos(r.theta_ref / 2) } },
  }),
  tf: (r) => ({ transforms: [{ transform: { translation: { x: r.x, y: r.y } } }] }),
  wheels: (r) => ({ velocity: [r.wheel_left, r.wheel_right, r.wheel_left_cmd, r.wheel_right_cmd] }),
};

async function checkSim(file, csvFile, robot) {
  const { header, rows } = readCsv(csvFile);
  const handle = await fs.promises.open(file, "r");
  const reader = await McapIndexedReader.Initialize({
    readable: new FileHandleReadable(handle), decompressHandlers });
  const byTopic = new Map();
  for (const [id, ch] of reader.channelsById) {
    const schema = reader.schemasById.get(ch.schemaId);
    byTopic.set(ch.topic, { id, ch, decode: channelReader({
      encoding: ch.messageEncoding, schemaName: schema.name, schemaEncoding: schema.encoding,
      schema: new TextDecoder().decode(schema.data) }), seen: 0 });
  }
  const want = ["run_log", ...Object.keys(fromRow)].map((s) => `/${robot}/${s}`);
  for (const t of want) if (!byTopic.has(t)) fail(`no channel ${t} (has ${[...byTopic.keys()]})`);
  const counts = reader.statistics.channelMessageCounts;
  for (const t of want) {
    const n = Number(counts.get(byTopic.get(t).id) ?? 0n);
    if (n !== rows.length) fail(`${t}: ${n} messages, the CSV ${rows.length} rows`);
  }
  console.log(`ok: ${want.length} per-sample channels, ${rows.length} messages each (the CSV's rows)`);
  const suffix = new Map([...byTopic].map(([t, c]) => [c.id, t.slice(robot.length + 2)]));
  let decoded = 0;
  for await (const m of reader.readMessages()) {
    const s = suffix.get(m.channelId);
    const c = byTopic.get(`/${robot}/${s}`);
    const msg = c.decode.readMessage(m.data);
    const row = rows[c.seen++];
    let diff;
    if (s === "run_log") {
      diff = differences(msg, Object.fromEntries(header.map((h) => [h, row[h]])), 0);
    } else if (fromRow[s]) {
      diff = differences(msg, fromRow[s](row), 1e-8);
      // Half the CSV's last decimal, and the rounding of that difference itself: 1.3601995
      // prints as 1.360200, and |1.3601995 - 1.3602| is a hair over 5e-7 in doubles (CI,
      // 2026-12-22).
      if (s === "state" && !(Math.abs(msg.t_s - row.t) <= 5e-7 + 1e-12)) diff.push(`t_s: ${msg.t_s}, expected ${row.t}`);
    } else {
      continue;
    }
    if (diff.length > 0) fail(`${robot}/${s} message ${c.seen - 1}: ${diff.slice(0, 3).join("; ")}`);
    decoded++;
  }
  console.log(`ok: ${decoded} messages decode to the CSV's values (run_log exactly)`);
  await handle.close();
}

async function checkCut(file, robot, minRows) {
  const data = fs.readFileSync(file);
  const handle = await fs.promises.open(file, "r");
  let refused = "";
  try {
    await McapIndexedReader.Initialize({ readable: new FileHandleReadable(handle), decompressHandlers });
  } catch (e) {
    refused = String(e.message);
  }
  await handle.close();
  if (!refused) fail("the indexed reader opened a cut file (it has a footer?)");
  console.log(`ok: the indexed reader needs the footer: "${refused}"`);
  const reader = new McapStreamReader({ decompressHandlers, validateCrcs: true });
  reader.append(new Uint8Array(data.buffer, data.byteOffset, data.length));
  const channels = new Map();
  const schemas = new Map();
  let rows = 0;
  let lastT = -Infinity;
  let rec;
  while ((rec = reader.nextRecord()) !== undefined) {
    if (rec.type === "Schema") schemas.set(rec.id, rec);
    if (rec.type === "Channel") {
      const s = schemas.get(rec.schemaId);
      channels.set(rec.id, { topic: rec.topic, decode: channelReader({
        encoding: rec.messageEncoding, schemaName: s.name, schemaEncoding: s.encoding,
        schema: new TextDecoder().decode(s.data) }) });
    }
    if (rec.type === "Message") {
      const c = channels.get(rec.channelId);
      const msg = c.decode.readMessage(rec.data);
      if (c.topic === `/${robot}/run_log`) {
        // In order; equal t is a period held (a link lost for a moment on a loaded machine:
        // the trajectory's time stands while the rows go on; CI, 2026-12-22).
        if (!(msg.t >= lastT)) fail(`run_log row ${rows}: t ${msg.t} after ${lastT}`);
        lastT = msg.t;
        rows++;
      }
    }
  }
  if (reader.done()) fail("the streaming reader found a footer in a cut file");
  if (rows < minRows) fail(`only ${rows} run_log rows before the cut, expected >= ${minRows}`);
  console.log(`ok: the streaming reader read ${rows} run_log rows (t to ${lastT} s), ` +
              `${reader.bytesRemaining()} bytes of an incomplete chunk left`);
  console.log(`rows ${rows}`);
}

const [mode, ...args] = process.argv.slice(2);
(mode === "sim" ? checkSim(...args) : checkCut(args[0], args[1], Number(args[2]))).catch((e) =>
  fail(e.stack || String(e)));
