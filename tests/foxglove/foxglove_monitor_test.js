// foxglove.monitor (docs/foxglove.md): `ddmr monitor --foxglove 127.0.0.1:0` read by the
// official client, @foxglove/ws-protocol's FoxgloveClient, while `ddmr run` drives the
// simulated robot (config/sim.yaml) on a private domain: every channel of the robot is
// advertised with a schema that Foxglove's own parsers parse, every message decodes (0
// errors), the state, odometry, reference and wheels equal the run's CSV row of the same
// cycle, an operator command's acknowledgement arrives on the events channel, and a second
// robot is advertised when it starts and unadvertised when it is stopped. Then the refusals:
// a client advertise gets an error status, a foreign Origin and a missing subprotocol 403
// and 400.
//   node foxglove_monitor_test.js DDMR SOURCE_DIR CLIENTS_DIR WORK_DIR
"use strict";
const { spawn, execFileSync } = require("child_process");
const fs = require("fs");
const path = require("path");
const http = require("http");

const [ddmr, source, clients, work] = process.argv.slice(2);
if (!work) {
  console.error("usage: foxglove_monitor_test.js DDMR SOURCE_DIR CLIENTS_DIR WORK_DIR");
  process.exit(2);
}
const WebSocket = require(path.resolve(clients, "node_modules/ws"));
const { FoxgloveClient } = require(path.resolve(clients, "node_modules/@foxglove/ws-protocol"));
const { channelReader, differences } = require(path.resolve(clients, "foxglove_decoders.js"));

const DEADLINE_MS = 90_000;  // generous: a loaded machine is slow to start a DDS process
const domain = 210 + (process.pid % 12);  // docs/testing.md: 210..221
const tag = `${process.pid}`;
const alpha = `fox-a${tag}`;
const beta = `fox-b${tag}`;
fs.mkdirSync(work, { recursive: true });
const children = [];

function fail(why) {
  console.log(`FAILED: ${why}`);
  for (const c of children) c.kill("SIGKILL");
  for (const name of fs.readdirSync(work).filter((n) => n.endsWith(".log"))) {
    const text = fs.readFileSync(path.join(work, name), "utf8").split("\n").slice(-15).join("\n");
    console.log(`--- ${name}\n${text}`);
  }
  process.exit(1);
}

function config(robotId) {
  const text = fs.readFileSync(path.join(source, "config/sim.yaml"), "utf8");
  if (!text.includes("\nrun:\n")) fail("config/sim.yaml changed shape: no 'run:' section");
  const file = path.join(work, `${robotId}.yaml`);
  fs.writeFileSync(file, text.replace("\nrun:\n",
    `\ntelemetry:\n  domain_id: ${domain}\n  robot_id: ${robotId}\nrun:\n  unsecured_commands: all\n`));
  return file;
}

function start(name, argv) {
  const log = fs.openSync(path.join(work, `${name}.log`), "w");
  const child = spawn(ddmr, argv, { stdio: ["ignore", "pipe", log] });
  children.push(child);
  return child;
}

// Resolves when `condition()` holds, checked every 50 ms; fails the test after the deadline.
function until(what, condition, ms = DEADLINE_MS) {
  return new Promise((resolve) => {
    const t0 = Date.now();
    const timer = setInterval(() => {
      if (condition()) {
        clearInterval(timer);
        resolve();
      } else if (Date.now() - t0 > ms) {
        clearInterval(timer);
        fail(`after ${ms / 1000} s: ${what}`);
      }
    }, 50);
  });
}

// The monitor's first stdout line: "ddmr monitor: foxglove ws://127.0.0.1:PORT (...)".
function monitorUrl(child) {
  return new Promise((resolve) => {
    let out = "";
    child.stdout.on("data", (d) => {
      out += d;
      const m = out.match(/^ddmr monitor: foxglove (ws:\/\/127\.0\.0\.1:\d+) \(DDS domain \d+\)\n/);
      if (m) resolve(m[1]);
      else if (out.includes("\n")) fail(`the first line is not the ws:// URL: ${out}`);
    });
  });
}

// A FoxgloveClient that subscribes to every channel advertised and decodes every message
// with Foxglove's parsers; what it saw, by topic.
function connect(url) {
  const seen = { channels: new Map(), byTopic: new Map(), errors: [], statuses: [],
    unadvertised: [], messages: 0, times: 0, serverInfo: null, bytes: 0 };
  const subs = new Map();  // subscription id -> channel
  const client = new FoxgloveClient({ ws: new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]) });
  client.on("error", (e) => seen.errors.push(`socket: ${e.message}`));
  client.on("serverInfo", (info) => { seen.serverInfo = info; });
  client.on("status", (s) => seen.statuses.push(s));
  client.on("time", () => { seen.times += 1; });
  client.on("advertise", (channels) => {
    for (const c of channels) {
      try {
        c.reader = channelReader(c);
      } catch (e) {
        seen.errors.push(`${c.topic}: schema ${c.schemaName}: ${e.message}`);
        continue;
      }
      seen.channels.set(c.id, c);
      subs.set(client.subscribe(c.id), c);
    }
  });
  client.on("unadvertise", (ids) => {
    for (const id of ids) {
      const c = seen.channels.get(id);
      if (c) seen.unadvertised.push(c.topic);
      seen.channels.delete(id);
    }
    for (const [sub, c] of subs) if (ids.includes(c.id)) subs.delete(sub);
  });
  client.on("message", ({ subscriptionId, timestamp, data }) => {
    const c = subs.get(subscriptionId);
    if (!c) {  // Foxglove reports it as a problem: no data may follow its channel's Unadvertise
      seen.errors.push(`a message on subscription ${subscriptionId}, not (or no longer) subscribed`);
      return;
    }
    seen.messages += 1;
    seen.bytes += data.byteLength + 13;
    try {
      const m = c.reader.readMessage(new Uint8Array(data.buffer, data.byteOffset, data.byteLength));
      if (!seen.byTopic.has(c.topic)) seen.byTopic.set(c.topic, []);
      seen.byTopic.get(c.topic).push({ m, timestamp });
    } catch (e) {
      seen.errors.push(`${c.topic}: decode: ${e.message}`);
    }
  });
  return { client, seen };
}

function csvRows(file) {
  const lines = fs.readFileSync(file, "utf8").trim().split("\n");
  const header = lines[0].split(",");
  return lines.slice(1).map((l) => {
    const v = l.split(",").map(Number);
    return Object.fromEntries(header.map((h, i) => [h, v[i]]));
  });
}

// Each decoded state against the CSV row of the same cycle (the same t; rows whose t
// repeats, while the reference clock is paused, are left out); each ROS 2 message against
// the row of the state with its header's stamp (they are made from that sample). A run's
// final sample (done, fault, stopped) is left out: it carries the zero command the run ended
// with, which the CSV's row of that t does not.
function compareWithCsv(seen, rows) {
  const byT = new Map();
  const repeated = new Set();
  for (const r of rows) {
    const key = r.t.toFixed(6);
    if (byT.has(key)) repeated.add(key);
    byT.set(key, r);
  }
  const tol = 1e-7;
  const byStamp = new Map();
  const diffs = [];
  let compared = 0;
  for (const { m } of seen.byTopic.get(`/${alpha}/state`) || []) {
    const key = m.t_s.toFixed(6);
    const r = byT.get(key);
    if (!r || repeated.has(key) || [3, 4, 7].includes(m.run_state)) continue;
    compared += 1;
    byStamp.set(String(m.stamp_ns), r);
    diffs.push(...differences(m, { x_m: r.x, y_m: r.y, theta_rad: r.theta, ref_x_m: r.x_ref,
      ref_y_m: r.y_ref, ref_theta_rad: r.theta_ref, e_x_m: r.e_x, e_y_m: r.e_y,
      e_theta_rad: r.e_theta, e_m: r.e, kp: r.kp, ki: r.ki, kd: r.kd, v_m_s: r.v,
      omega_rad_s: r.omega, wheel_left_cmd_rad_s: r.wheel_left_cmd,
      wheel_right_cmd_rad_s: r.wheel_right_cmd, wheel_left_rad_s: r.wheel_left,
      wheel_right_rad_s: r.wheel_right }, tol, `state t=${key}`));
  }
  const expected = {
    odom: (r) => ({ header: { frame_id: "odom" }, child_frame_id: `${alpha}/base_link`,
      pose: { pose: { position: { x: r.x, y: r.y, z: 0 },
        orientation: { z: Math.sin(r.theta / 2), w: Math.cos(r.theta / 2) } } },
      twist: { twist: { linear: { x: r.v }, angular: { z: r.omega } } } }),
    reference_pose: (r) => ({ header: { frame_id: "odom" },
      pose: { position: { x: r.x_ref, y: r.y_ref } } }),
    wheels: (r) => ({ velocity: [r.wheel_left, r.wheel_right, r.wheel_left_cmd,
      r.wheel_right_cmd] }),
    tf: (r) => ({ transforms: [{ header: { frame_id: "odom" },
      child_frame_id: `${alpha}/base_link`, transform: { translation: { x: r.x, y: r.y } } }] }),
  };
  const counts = {};
  for (const [suffix, make] of Object.entries(expected)) {
    counts[suffix] = 0;
    for (const { m } of seen.byTopic.get(`/${alpha}/${suffix}`) || []) {
      const h = suffix === "tf" ? m.transforms[0].header : m.header;
      const key = String(BigInt(h.stamp.sec) * 1000000000n + BigInt(h.stamp.nanosec));
      const r = byStamp.get(key);
      if (!r) continue;
      counts[suffix] += 1;
      diffs.push(...differences(m, make(r), tol, `${suffix} ${key}`));
    }
  }
  return { compared, counts, diffs };
}

const SUFFIXES = ["state", "loop_stats", "events", "odom", "reference_pose", "path", "tf",
  "wheels", "diagnostics"];
const topicsOf = (id) => SUFFIXES.map((s) => `/${id}/${s}`);
const advertised = (seen, t) => [...seen.channels.values()].some((c) => c.topic === t);

function exitOf(child) {
  return new Promise((resolve) => {
    if (child.exitCode !== null) resolve(child.exitCode);
    else child.on("exit", (code, signal) => resolve(code ?? signal));
  });
}

// The handshake's HTTP status for these WebSocket options (0 when it was accepted).
function handshakeStatus(url, protocols, options) {
  return new Promise((resolve) => {
    const ws = new WebSocket(url, protocols, options);
    ws.on("unexpected-response", (_req, res) => resolve(res.statusCode));
    ws.on("open", () => { ws.close(); resolve(0); });
    ws.on("error", () => {});
  });
}

async function refusals(url, client, seen) {
  const foreign = await handshakeStatus(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL],
    { origin: "http://evil.example" });
  if (foreign !== 403) fail(`a foreign Origin got ${foreign}, not 403`);
  const noProtocol = await handshakeStatus(url, [], {});
  if (noProtocol !== 400) fail(`a handshake without foxglove.websocket.v1 got ${noProtocol}, not 400`);
  client.advertise({ topic: "/cmd", encoding: "json", schemaName: "x" });
  await until("an error status for a client advertise",
    () => seen.statuses.some((s) => s.level === 2 && s.message.includes("read-only")));
}

async function main() {
  const monitor = start("monitor", ["monitor", "--foxglove", "127.0.0.1:0", "--domain", `${domain}`]);
  const url = await monitorUrl(monitor);
  const { client, seen } = connect(url);
  await until("Server Info", () => seen.serverInfo !== null);
  if (JSON.stringify(seen.serverInfo.capabilities) !== '["time"]')
    fail(`capabilities ${JSON.stringify(seen.serverInfo.capabilities)}`);

  const csv = path.join(work, "alpha.csv");
  const runA = start("alpha", ["run", "--config", config(alpha), "--quiet", "--no-rt", "--csv", csv]);
  await until("alpha's nine channels advertised", () => topicsOf(alpha).every((t) => advertised(seen, t)));
  await until("a message on every channel of alpha",
    () => topicsOf(alpha).every((t) => seen.byTopic.has(t)));
  const ctl = (action) => exitOf(start(`ctl-${action}`, ["ctl", "--domain", `${domain}`,
    "--robot", alpha, action]));
  for (const action of ["pause", "resume"]) {
    const code = await ctl(action);
    if (code !== 0) fail(`ddmr ctl ${action} exited ${code}`);
  }
  await until("the command acknowledgements on /events (kind EVENT_KIND_COMMAND)",
    () => (seen.byTopic.get(`/${alpha}/events`) || []).filter(({ m }) => m.kind === 9).length >= 2);

  const runB = start("beta", ["run", "--config", config(beta), "--quiet", "--no-rt"]);
  await until("beta advertised", () => topicsOf(beta).every((t) => advertised(seen, t)));
  await until("beta's state", () => seen.byTopic.has(`/${beta}/state`));
  runB.kill("SIGINT");
  await until("beta unadvertised when stopped", () => topicsOf(beta).every((t) => seen.unadvertised.includes(t)));
  if (!topicsOf(alpha).every((t) => advertised(seen, t))) fail("alpha unadvertised with beta");

  await refusals(url, client, seen);

  const code = await exitOf(runA);
  if (code !== 0) fail(`alpha's run exited ${code}`);
  await until("alpha unadvertised when done", () => topicsOf(alpha).every((t) => seen.unadvertised.includes(t)));
  if (seen.times === 0) fail("no Time message");
  const { compared, counts, diffs } = compareWithCsv(seen, csvRows(csv));
  if (seen.errors.length > 0) fail(`${seen.errors.length} errors: ${seen.errors.slice(0, 5).join("; ")}`);
  if (compared < 100) fail(`only ${compared} states matched a CSV row`);
  for (const [suffix, n] of Object.entries(counts))
    if (n < 100) fail(`only ${n} /${suffix} messages matched a state's stamp`);
  if (diffs.length > 0) fail(`${diffs.length} values differ from the CSV: ${diffs.slice(0, 5).join("; ")}`);
  client.close();
  monitor.kill("SIGINT");
  const monitorCode = await exitOf(monitor);
  if (monitorCode !== 0) fail(`the monitor exited ${monitorCode}`);
  console.log(`${seen.messages} messages decoded (${seen.bytes} bytes), 0 errors; ${compared} states ` +
    `and ${JSON.stringify(counts)} equal to the CSV; ${seen.unadvertised.length} channels unadvertised`);
  console.log("1 passed, 0 failed");
}

main().catch((e) => fail(e.stack));
