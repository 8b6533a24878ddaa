// Independent check of the MCAP files Saviour writes: Foxglove's @mcap/core reads each file
// (stream reader with chunk CRCs, indexed reader through the summary, chunk and message
// indexes), this script checks the data-section and summary CRCs and that every summary
// offset and message index points where it says, and every message is decoded from the schema
// embedded in the file — @foxglove/rosmsg2-serialization for ros2msg, @foxglove/omgidl-
// serialization for omgidl — and compared with what the test sent. None of this shares code
// with ours.
//
//   node check_mcap.mjs FILE.mcap EXPECTED.jsonl   (or - : decode every message, compare none)
//
// EXPECTED.jsonl: one line per message sent, {"topic": ..., "expected": {...}} (the
// wire_fixture manifest format; other lines are ignored). The i-th line of a topic must equal
// the i-th message of that topic in the file, and every topic named has exactly that many.
import { readFileSync } from "node:fs";
import { crc32 } from "@foxglove/crc";
import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import { loadDecompressHandlers } from "@mcap/support";
import { parse as parseRos2Msg } from "@foxglove/rosmsg";
import { MessageReader as Ros2Reader } from "@foxglove/rosmsg2-serialization";
import omgidlParser from "@foxglove/omgidl-parser";
import omgidlSerialization from "@foxglove/omgidl-serialization";

const { parseIDL: parseIdl } = omgidlParser;
const { MessageReader: IdlReader } = omgidlSerialization;

const [file, expectedPath] = process.argv.slice(2);
if (!file || !expectedPath) {
  console.error("usage: node check_mcap.mjs FILE.mcap EXPECTED.jsonl");
  process.exit(2);
}

// A reader that throws on this file is a failure like any other.
process.on("uncaughtException", (e) => {
  console.error(`FAIL ${file}: ${e.message}`);
  process.exit(1);
});

const errors = [];
const fail = (message) => {
  if (errors.length < 50) errors.push(message);
};

const bytes = new Uint8Array(readFileSync(file));
const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
const decompressHandlers = await loadDecompressHandlers();

// 1. The whole file through the stream reader: every record, chunk CRCs validated.
const stream = new McapStreamReader({ includeChunks: true, decompressHandlers, validateCrcs: true });
stream.append(bytes);
const records = [];
for (let r; (r = stream.nextRecord()); ) records.push(r);
if (!stream.done()) fail("the stream reader did not reach the end magic");
const streamMessages = records.filter((r) => r.type === "Message");
const chunks = records.filter((r) => r.type === "Chunk");
const footer = records.find((r) => r.type === "Footer");
const dataEnd = records.find((r) => r.type === "DataEnd");
if (!footer) fail("no Footer");
if (!dataEnd) fail("no DataEnd");

// 2. CRCs the readers do not check themselves.
const summaryStart = Number(footer?.summaryStart ?? 0n);
if (summaryStart === 0) fail("no summary section");
const dataEndOffset = summaryStart - 13;
if (bytes[dataEndOffset] !== 0x0f) fail(`no DataEnd record right before the summary`);
if (dataEnd && dataEnd.dataSectionCrc !== 0 &&
    crc32(bytes.subarray(0, dataEndOffset)) !== dataEnd.dataSectionCrc) {
  fail("data section CRC mismatch");
}
if (footer && footer.summaryCrc !== 0 &&
    crc32(bytes.subarray(summaryStart, bytes.length - 8 - 4)) !== footer.summaryCrc) {
  fail("summary CRC mismatch");
}

// 3. The summary through the indexed reader.
const readable = {
  size: async () => BigInt(bytes.length),
  read: async (offset, length) => bytes.subarray(Number(offset), Number(offset + length)),
};
const indexed = await McapIndexedReader.Initialize({ readable, decompressHandlers });
const stats = indexed.statistics;
if (!stats) fail("no Statistics record");
if (stats && Number(stats.messageCount) !== streamMessages.length) {
  fail(`Statistics says ${stats.messageCount} messages, the file holds ${streamMessages.length}`);
}
if (stats && stats.chunkCount !== chunks.length) {
  fail(`Statistics says ${stats.chunkCount} chunks, the file holds ${chunks.length}`);
}
if (indexed.chunkIndexes.length !== chunks.length) {
  fail(`${indexed.chunkIndexes.length} chunk indexes for ${chunks.length} chunks`);
}
if (stats) {
  const perChannel = new Map();
  for (const m of streamMessages) perChannel.set(m.channelId, (perChannel.get(m.channelId) ?? 0) + 1);
  for (const [channel, count] of stats.channelMessageCounts) {
    if ((perChannel.get(channel) ?? 0) !== Number(count)) {
      fail(`channel ${channel}: Statistics counts ${count}, the file holds ${perChannel.get(channel) ?? 0}`);
    }
  }
}
const opcodeOf = { Schema: 0x03, Channel: 0x04, Statistics: 0x0b, ChunkIndex: 0x08 };
for (const [opcode, group] of indexed.summaryOffsetsByOpcode) {
  if (bytes[Number(group.groupStart)] !== opcode) {
    fail(`summary offset for opcode ${opcode} points at opcode ${bytes[Number(group.groupStart)]}`);
  }
}
for (const name of ["Schema", "Channel", "Statistics", "ChunkIndex"]) {
  const present = records.some((r) => r.type === name);
  if (present && !indexed.summaryOffsetsByOpcode.has(opcodeOf[name])) {
    fail(`no summary offset for the ${name} group`);
  }
}

// 4. Chunk indexes and message indexes point at what they claim.
for (const ci of indexed.chunkIndexes) {
  const at = Number(ci.chunkStartOffset);
  if (bytes[at] !== 0x06) {
    fail(`chunk index points at offset ${at}, which is not a Chunk`);
    continue;
  }
  const chunk = chunks.find((c) => c.messageStartTime === ci.messageStartTime &&
                                   c.uncompressedSize === ci.uncompressedSize &&
                                   c.records.byteLength === Number(ci.compressedSize));
  if (!chunk) {
    fail(`no chunk matches the index at offset ${at}`);
    continue;
  }
  const records = chunk.compression === ""
    ? chunk.records
    : decompressHandlers[chunk.compression](chunk.records, chunk.uncompressedSize);
  const rview = new DataView(records.buffer, records.byteOffset, records.byteLength);
  for (const [channelId, offset] of ci.messageIndexOffsets) {
    const o = Number(offset);
    if (bytes[o] !== 0x07 || view.getUint16(o + 9, true) !== channelId) {
      fail(`message index offset ${o} (channel ${channelId}) is not that channel's MessageIndex`);
      continue;
    }
    const n = view.getUint32(o + 11, true) / 16;
    for (let i = 0; i < n; ++i) {
      const time = view.getBigUint64(o + 15 + 16 * i, true);
      const recordOffset = Number(view.getBigUint64(o + 15 + 16 * i + 8, true));
      if (records[recordOffset] !== 0x05 || rview.getUint16(recordOffset + 9, true) !== channelId ||
          rview.getBigUint64(recordOffset + 9 + 6, true) !== time) {
        fail(`message index entry ${i} of channel ${channelId} does not point at its message`);
      }
    }
  }
  const end = at + Number(ci.chunkLength) + Number(ci.messageIndexLength);
  if (end > bytes.length) fail("chunk index lengths run past the end of the file");
}

// 5. Every message decodes from the schema in the file.
const decoders = new Map();
function decoderFor(channelId) {
  if (decoders.has(channelId)) return decoders.get(channelId);
  const channel = indexed.channelsById.get(channelId);
  const schema = channel && indexed.schemasById.get(channel.schemaId);
  let decoder = null;
  if (!schema) {
    fail(`channel ${channelId} (${channel?.topic}) has no schema`);
  } else if (channel.messageEncoding !== "cdr") {
    fail(`${channel.topic}: message encoding ${channel.messageEncoding}, expected cdr`);
  } else {
    const text = new TextDecoder().decode(schema.data);
    try {
      if (schema.encoding === "ros2msg") {
        decoder = new Ros2Reader(parseRos2Msg(text, { ros2: true }));
      } else if (schema.encoding === "omgidl") {
        decoder = new IdlReader(schema.name, parseIdl(text));
      } else {
        fail(`${channel.topic}: unexpected schema encoding ${schema.encoding}`);
      }
    } catch (e) {
      fail(`${channel.topic}: schema ${schema.name} (${schema.encoding}) does not parse: ${e.message}`);
    }
  }
  decoders.set(channelId, decoder);
  return decoder;
}

// Float32 fields lose precision; compare what the wire can carry.
function equal(decoded, expected, path) {
  if (typeof decoded === "bigint") decoded = Number(decoded);
  if (ArrayBuffer.isView(decoded)) decoded = Array.from(decoded);
  // rosmsg2 gives builtin Time/Duration as {sec, nsec}; ROS 2 (and the IDL) names it nanosec.
  if (decoded !== null && typeof decoded === "object" && !Array.isArray(decoded) &&
      "sec" in decoded && "nsec" in decoded) {
    decoded = { sec: decoded.sec, nanosec: decoded.nsec };
  }
  if (Array.isArray(expected)) {
    if (!Array.isArray(decoded) || decoded.length !== expected.length) {
      fail(`${path}: expected ${expected.length} elements, got ${JSON.stringify(decoded)?.slice(0, 80)}`);
      return;
    }
    expected.forEach((e, i) => equal(decoded[i], e, `${path}[${i}]`));
  } else if (expected !== null && typeof expected === "object") {
    for (const key of Object.keys(expected)) {
      if (decoded === null || typeof decoded !== "object" || !(key in decoded)) {
        fail(`${path}.${key}: missing in the decoded message`);
        continue;
      }
      equal(decoded[key], expected[key], `${path}.${key}`);
    }
    for (const key of Object.keys(decoded ?? {})) {
      if (!(key in expected)) fail(`${path}.${key}: decoded but never sent`);
    }
  } else if (typeof expected === "number") {
    const ok = decoded === expected || Math.fround(decoded) === Math.fround(expected);
    if (!ok) fail(`${path}: expected ${expected}, got ${decoded}`);
  } else if (expected === "nan" || expected === "inf" || expected === "-inf") {
    const value = { nan: NaN, inf: Infinity, "-inf": -Infinity }[expected];
    if (!(Object.is(decoded, value))) fail(`${path}: expected ${expected}, got ${decoded}`);
  } else if (decoded !== expected) {
    fail(`${path}: expected ${JSON.stringify(expected)}, got ${JSON.stringify(decoded)}`);
  }
}

const expectedByTopic = new Map();
const expectedText = expectedPath === "-" ? "" : readFileSync(expectedPath, "utf8");
for (const line of expectedText.split("\n")) {
  if (!line.startsWith("{")) continue;
  const { topic, expected } = JSON.parse(line);
  if (!expectedByTopic.has(topic)) expectedByTopic.set(topic, []);
  expectedByTopic.get(topic).push(expected);
}
const seen = new Map();
let decodedCount = 0;
let indexedCount = 0;
for await (const message of indexed.readMessages()) {
  ++indexedCount;
  const channel = indexed.channelsById.get(message.channelId);
  const decoder = decoderFor(message.channelId);
  if (!decoder) continue;
  let value;
  try {
    value = decoder.readMessage(message.data);
  } catch (e) {
    fail(`${channel.topic}: message at ${message.logTime} does not decode: ${e.message}`);
    continue;
  }
  ++decodedCount;
  const i = seen.get(channel.topic) ?? 0;
  seen.set(channel.topic, i + 1);
  const expected = expectedByTopic.get(channel.topic);
  if (expected && i < expected.length) equal(value, expected[i], `${channel.topic}#${i}`);
}
if (indexedCount !== streamMessages.length) {
  fail(`the indexed reader found ${indexedCount} messages, the stream reader ${streamMessages.length}`);
}
for (const [topic, expected] of expectedByTopic) {
  if ((seen.get(topic) ?? 0) !== expected.length) {
    fail(`${topic}: ${expected.length} messages sent, ${seen.get(topic) ?? 0} in the file`);
  }
}

const schemas = [...indexed.schemasById.values()];
const summary = `${file}: ${streamMessages.length} messages in ${chunks.length} chunks, ` +
  `${indexed.channelsById.size} channels, ${schemas.filter((s) => s.encoding === "ros2msg").length} ` +
  `ros2msg + ${schemas.filter((s) => s.encoding === "omgidl").length} omgidl schemas, ` +
  `${decodedCount} decoded, ${expectedByTopic.size} topics compared`;
if (errors.length > 0) {
  for (const e of errors) console.error(`FAIL ${e}`);
  console.error(summary);
  process.exit(1);
}
console.log(`OK ${summary}`);
