// foxglove.official_decoders: every channel of lib/foxglove (one known message each, from
// ddmr-foxglove-samples) read as Foxglove reads it: its schema parses with Foxglove's own
// parsers (tests/clients, installed from the npm registry by scripts/install-deps) and its
// CDR decodes to the values the message was made from.
//   node official_decoders_test.js DDMR_FOXGLOVE_SAMPLES CLIENTS_DIR
"use strict";
const { execFileSync } = require("child_process");
const path = require("path");
const [tool, clients] = process.argv.slice(2);
if (!tool || !clients) {
  console.error("usage: official_decoders_test.js DDMR_FOXGLOVE_SAMPLES CLIENTS_DIR");
  process.exit(2);
}
const { channelReader, differences } = require(path.resolve(clients, "foxglove_decoders.js"));

const lines = execFileSync(tool, { encoding: "utf8" }).trim().split("\n");
let failed = 0;
const topics = [];
for (const line of lines) {
  const c = JSON.parse(line);
  topics.push(c.topic);
  try {
    const reader = channelReader(c);
    const bytes = Buffer.from(c.data, "base64");
    const message = reader.readMessage(bytes);
    const diffs = differences(message, c.expected, 1e-12);
    if (diffs.length > 0) throw new Error(diffs.join("; "));
    console.log(`ok ${c.topic} (${c.schemaName}, ${bytes.length} bytes)`);
  } catch (e) {
    failed += 1;
    console.log(`FAILED ${c.topic} (${c.schemaName}): ${e.message}`);
  }
}
const wanted = ["state", "loop_stats", "events", "odom", "reference_pose", "path", "tf",
  "wheels", "diagnostics"].map((s) => `/r1/${s}`);
for (const t of wanted) {
  if (!topics.includes(t)) {
    failed += 1;
    console.log(`FAILED ${t}: no sample`);
  }
}
console.log(`${lines.length - Math.min(failed, lines.length)} passed, ${failed} failed`);
process.exit(failed === 0 ? 0 : 1);
