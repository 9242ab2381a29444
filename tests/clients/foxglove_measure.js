// Measures what one Foxglove client costs `ddmr monitor --foxglove` (docs/foxglove.md): it
// subscribes to every channel as Foxglove's panels would, decodes every message with
// Foxglove's parsers, and after WARMUP_S seconds counts, over SECONDS, the messages and bytes
// received (WebSocket payloads) and the monitor's CPU time (utime + stime of PID from /proc).
//   node foxglove_measure.js WS_URL MONITOR_PID SECONDS [WARMUP_S]
"use strict";
const fs = require("fs");
const path = require("path");
const WebSocket = require(path.join(__dirname, "node_modules/ws"));
const { FoxgloveClient } = require(path.join(__dirname, "node_modules/@foxglove/ws-protocol"));
const { channelReader } = require(path.join(__dirname, "foxglove_decoders.js"));

const [url, pid, seconds, warmup = "5"] = process.argv.slice(2);
if (!seconds) {
  console.error("usage: foxglove_measure.js WS_URL MONITOR_PID SECONDS [WARMUP_S]");
  process.exit(2);
}
const ticks = () => {
  const f = fs.readFileSync(`/proc/${pid}/stat`, "utf8").split(") ")[1].split(" ");
  return Number(f[11]) + Number(f[12]);  // utime, stime (fields 14, 15)
};
const hz = 100;  // USER_HZ on Linux
const client = new FoxgloveClient({ ws: new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]) });
const subs = new Map();
const robots = new Set();
let counting = false;
let messages = 0, bytes = 0, errors = 0;
client.on("advertise", (channels) => {
  for (const c of channels) {
    c.reader = channelReader(c);
    subs.set(client.subscribe(c.id), c);
    robots.add(c.topic.split("/")[1]);
  }
});
client.on("message", ({ subscriptionId, data }) => {
  try {
    subs.get(subscriptionId).reader.readMessage(new Uint8Array(data.buffer, data.byteOffset, data.byteLength));
  } catch (e) {
    errors += 1;
  }
  if (counting) {
    messages += 1;
    bytes += data.byteLength + 13;
  }
});
let t0 = 0, cpu0 = 0;
setTimeout(() => {
  counting = true;
  t0 = Date.now();
  cpu0 = ticks();
}, Number(warmup) * 1000);
setTimeout(() => {
  const s = (Date.now() - t0) / 1000;
  const cpu = (ticks() - cpu0) / hz / s;
  console.log(JSON.stringify({ robots: robots.size, channels: subs.size, seconds: s,
    messages_per_s: messages / s, bytes_per_s: bytes / s, monitor_cpu_percent: 100 * cpu,
    decode_errors: errors }));
  process.exit(errors === 0 ? 0 : 1);
}, (Number(warmup) + Number(seconds)) * 1000);
