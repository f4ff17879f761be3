// Reads an MCAP file with Foxglove's own readers, as Foxglove opens it: @mcap/core's
// stream reader takes every record with its CRCs checked, its indexed reader (for a
// closed file) reads the summary, the chunk indexes and every message through them,
// and @foxglove/omgidl-serialization decodes every message from its channel's schema.
// Prints a JSON report on stdout and exits 1 if anything failed.
// usage: node check_mcap.mjs FILE
import { readFileSync } from "node:fs";
import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import { parseIDL } from "@foxglove/omgidl-parser";
import { MessageReader } from "@foxglove/omgidl-serialization";
import { decompress } from "fzstd";

const decompressHandlers = {
  zstd: (buffer, size) => decompress(buffer, new Uint8Array(Number(size))),
};

// JSON for a decoded message: bigints as numbers, long arrays as their length.
function plain(value) {
  if (typeof value === "bigint") return Number(value);
  if (ArrayBuffer.isView(value)) return { length: value.length, first: Array.from(value.slice(0, 3), plain) };
  if (Array.isArray(value)) return value.length > 8 ? { length: value.length } : value.map(plain);
  if (value && typeof value === "object") return Object.fromEntries(Object.entries(value).map(([k, v]) => [k, plain(v)]));
  return value;
}

const path = process.argv[2];
const bytes = new Uint8Array(readFileSync(path));
const report = { file: path, closed: false, records: 0, messages: 0, errors: [], topics: {} };
const schemas = new Map();
const channels = new Map();
const decoders = new Map();

function decoderFor(channel) {
  if (!decoders.has(channel.id)) {
    const schema = schemas.get(channel.schemaId);
    if (!schema) throw new Error(`channel ${channel.topic} has no schema`);
    if (schema.encoding !== "omgidl") throw new Error(`schema ${schema.name} is ${schema.encoding}, not omgidl`);
    if (channel.messageEncoding !== "cdr") throw new Error(`channel ${channel.topic} is ${channel.messageEncoding}, not cdr`);
    const definitions = parseIDL(new TextDecoder().decode(schema.data));
    decoders.set(channel.id, new MessageReader(schema.name, definitions));
  }
  return decoders.get(channel.id);
}

try {
  const stream = new McapStreamReader({ decompressHandlers, validateCrcs: true });
  stream.append(bytes);
  for (let record; (record = stream.nextRecord()); ) {
    report.records++;
    if (record.type === "Schema") schemas.set(record.id, record);
    if (record.type === "Channel") {
      channels.set(record.id, record);
      const schema = schemas.get(record.schemaId);
      report.topics[record.topic] ??= {
        type: schema?.name, metadata: Object.fromEntries(record.metadata), count: 0, decoded: 0,
      };
    }
    if (record.type === "Message") {
      const channel = channels.get(record.channelId);
      const entry = report.topics[channel.topic];
      entry.count++;
      report.messages++;
      try {
        const value = decoderFor(channel).readMessage(record.data);
        entry.decoded++;
        entry.first ??= plain(value);
        entry.last = plain(value);
      } catch (e) {
        report.errors.push(`${channel.topic} #${record.sequence}: ${e.message}`);
      }
    }
  }
  report.closed = stream.done();
} catch (e) {
  report.errors.push(`stream reader: ${e.message}`);
}

if (report.closed) {
  try {
    const readable = {
      size: async () => BigInt(bytes.length),
      read: async (offset, length) => bytes.subarray(Number(offset), Number(offset + length)),
    };
    const indexed = await McapIndexedReader.Initialize({ readable, decompressHandlers });
    report.indexed = {
      messages: 0,
      chunks: indexed.chunkIndexes.length,
      statistics_messages: Number(indexed.statistics?.messageCount ?? -1n),
    };
    for await (const message of indexed.readMessages({ validateCrcs: true })) {
      decoderFor(indexed.channelsById.get(message.channelId)).readMessage(message.data);
      report.indexed.messages++;
    }
  } catch (e) {
    report.errors.push(`indexed reader: ${e.message}`);
  }
}

console.log(JSON.stringify(report, null, 1));
// exitCode, not exit(): exit() may cut off stdout when it is a pipe.
process.exitCode = report.errors.length ? 1 : 0;
