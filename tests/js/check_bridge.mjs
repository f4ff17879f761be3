// Connects to an exgrasp Foxglove bridge with Foxglove's own client (@foxglove/ws-protocol,
// over Node's WebSocket) and reports what a Foxglove user would get: serverInfo, the
// channels advertised, and messages of the asked-for topics decoded from their schemas
// (@foxglove/omgidl-serialization for omgidl/cdr, JSON.parse for json).
//
//   node --experimental-websocket check_bridge.mjs URL [--topic T]... [--count N]
//        [--stall S] [--timeout S]
//   node --experimental-websocket check_bridge.mjs URL --all   (until SIGTERM or --timeout)
//
// --all: subscribe to every channel as it comes and count what arrives (the bridge
// bench's client); the report then has `received` messages and bytes.
// --stall S: after subscribing, keep the event loop busy for S seconds, reading
// nothing (a client too slow for the data), then wait for the bridge's status saying
// what it dropped. Prints one JSON object; exits 1 when something did not arrive.
import wsProtocol from "@foxglove/ws-protocol";  // CommonJS: no named exports
import { parseIDL } from "@foxglove/omgidl-parser";
import { MessageReader } from "@foxglove/omgidl-serialization";

const { FoxgloveClient } = wsProtocol;
const args = process.argv.slice(2);
const url = args.shift();
const topics = [];
let count = 2, stall = 0, timeout = 30, all = false;
while (args.length) {
  const a = args.shift();
  if (a === "--topic") topics.push(args.shift());
  else if (a === "--count") count = Number(args.shift());
  else if (a === "--stall") stall = Number(args.shift());
  else if (a === "--timeout") timeout = Number(args.shift());
  else if (a === "--all") all = true;
  else throw new Error(`unknown argument ${a}`);
}

// What a decoded message shows: numbers' arrays by their length, long strings by their
// start and length, 64-bit integers as text.
function summary(value) {
  if (typeof value === "bigint") return value.toString();
  if (typeof value === "string" && value.length > 64) return `${value.slice(0, 16)}... (${value.length} characters)`;
  if (ArrayBuffer.isView(value)) return { length: value.length };
  if (Array.isArray(value)) return value.length > 16 ? { length: value.length } : value.map(summary);
  if (value && typeof value === "object") return Object.fromEntries(Object.entries(value).map(([k, v]) => [k, summary(v)]));
  return value;
}

const report = { server: null, channels: [], messages: Object.fromEntries(topics.map((t) => [t, []])), statuses: [],
                 received: { messages: 0, bytes: 0 } };
const client = new FoxgloveClient({ ws: new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]) });
const decoders = new Map();  // subscription id -> [topic, decode]
let stalled = stall === 0;

function finish(code) {
  client.close();
  // Exit once the report is written: a pipe takes it asynchronously.
  process.stdout.write(JSON.stringify(report) + "\n", () => process.exit(code));
}
function done() {
  if (all) return false;  // until SIGTERM or the timeout
  const every = topics.every((t) => report.messages[t].length >= count);
  const told = stall === 0 || report.statuses.some((s) => s.message.includes("dropped"));
  return every && told && stalled;
}

client.on("error", (e) => { report.error = String(e.message ?? e); finish(1); });
client.on("serverInfo", (info) => { report.server = info.name; });
client.on("status", (s) => { report.statuses.push({ level: s.level, message: s.message }); if (done()) finish(0); });
client.on("advertise", (channels) => {
  for (const c of channels) {
    report.channels.push({ topic: c.topic, encoding: c.encoding, schemaName: c.schemaName, schemaEncoding: c.schemaEncoding });
    if (all) {
      decoders.set(client.subscribe(c.id), [c.topic, null]);
      continue;
    }
    if (!topics.includes(c.topic)) continue;
    let decode;
    if (c.encoding === "cdr" && c.schemaEncoding === "omgidl") {
      const reader = new MessageReader(c.schemaName, parseIDL(c.schema));
      decode = (view) => reader.readMessage(new Uint8Array(view.buffer, view.byteOffset, view.byteLength));
    } else if (c.encoding === "json") {
      decode = (view) => {
        const m = JSON.parse(new TextDecoder().decode(view));
        if (typeof m.data === "string") m.data = { base64_bytes: Buffer.from(m.data, "base64").length };
        return m;
      };
    } else {
      report.error = `${c.topic}: cannot decode ${c.encoding} with a ${c.schemaEncoding} schema`;
      finish(1);
    }
    decoders.set(client.subscribe(c.id), [c.topic, decode]);
  }
  if (!stalled && !all && decoders.size === topics.length) {
    const until = Date.now() + stall * 1000;
    while (Date.now() < until) {}  // reading nothing: the bridge's queues for us fill
    stalled = true;
  }
});
client.on("message", ({ subscriptionId, timestamp, data }) => {
  report.received.messages += 1;
  report.received.bytes += data.byteLength;
  if (all) return;
  const [topic, decode] = decoders.get(subscriptionId);
  const list = report.messages[topic];
  if (list.length < count) list.push({ timestamp: timestamp.toString(), message: summary(decode(data)) });
  if (done()) finish(0);
});
process.on("SIGTERM", () => finish(all ? 0 : 1));
setTimeout(() => {
  if (all) return finish(0);
  report.error = `timed out after ${timeout} s`;
  finish(1);
}, timeout * 1000);
