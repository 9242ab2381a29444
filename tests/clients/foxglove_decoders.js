// How Foxglove reads a channel's messages: the schema parsed and the CDR decoded by the
// parsers Foxglove itself uses (@foxglove/rosmsg and @foxglove/rosmsg2-serialization for a
// `ros2msg` schema, @foxglove/omgidl-parser and @foxglove/omgidl-serialization for an
// `omgidl` one), and a comparison of what they decoded with the values expected.
"use strict";
const { parse: parseRosmsg } = require("@foxglove/rosmsg");
const { MessageReader: Ros2Reader } = require("@foxglove/rosmsg2-serialization");
const { parseIDL } = require("@foxglove/omgidl-parser");
const { MessageReader: IdlReader } = require("@foxglove/omgidl-serialization");

// A reader of the channel's messages; throws when the schema does not parse.
function channelReader({ encoding, schemaName, schemaEncoding, schema }) {
  if (encoding !== undefined && encoding !== "cdr") throw new Error(`encoding ${encoding}`);
  if (schemaEncoding === "ros2msg") return new Ros2Reader(parseRosmsg(schema, { ros2: true }));
  if (schemaEncoding === "omgidl") return new IdlReader(schemaName, parseIDL(schema));
  throw new Error(`schema encoding ${schemaEncoding}`);
}

// Every field of `expected` in `actual` (fields not named are not compared); a number
// within `tolerance` (relative, and absolute near 0), a string expected for a 64-bit
// integer (decoded as a BigInt) equal to its digits. Returns the differences, [] if none.
function differences(actual, expected, tolerance = 1e-12, path = "") {
  if (Array.isArray(expected)) {
    if (actual === undefined || actual.length !== expected.length)
      return [`${path}: length ${actual && actual.length}, expected ${expected.length}`];
    return expected.flatMap((e, i) => differences(actual[i], e, tolerance, `${path}[${i}]`));
  }
  if (expected !== null && typeof expected === "object") {
    if (actual === null || typeof actual !== "object") return [`${path}: ${actual}, expected an object`];
    return Object.keys(expected).flatMap((k) =>
      differences(actual[k], expected[k], tolerance, path ? `${path}.${k}` : k),
    );
  }
  if (typeof actual === "bigint") {
    return String(actual) === String(expected) ? [] : [`${path}: ${actual}, expected ${expected}`];
  }
  if (typeof expected === "number" && typeof actual === "number") {
    const ok = Math.abs(actual - expected) <= tolerance * Math.max(1, Math.abs(expected));
    return ok ? [] : [`${path}: ${actual}, expected ${expected}`];
  }
  return actual === expected ? [] : [`${path}: ${JSON.stringify(actual)}, expected ${JSON.stringify(expected)}`];
}

module.exports = { channelReader, differences };
