// Reads a cohelm MCAP recording with independent implementations and checks it against
// what the test published:
//   @mcap/core McapIndexedReader (footer, summary CRC, chunk indexes, chunk CRCs) and
//   McapStreamReader (every record in order, chunk and data-section CRCs);
//   @foxglove/omgidl-parser on every schema, @foxglove/omgidl-serialization decoding every
//   message, compared field for field with the expected samples.
// Usage: node check_mcap.js FILE EXPECTED.json [--truncated]
//   EXPECTED.json: {"<topic>": [sample as cohelm's to_json, ...], ...} in publication order.
//   --truncated: the file was cut (SIGKILL): no summary expected; what was read must be an
//   exact prefix of the expected samples per topic.
// Prints one JSON line {"<topic>": messages read, ...}; exit 0 when everything matched.
"use strict";
const fs = require("fs");
const { McapIndexedReader, McapStreamReader } = require("@mcap/core");
const { parseIDL } = require("@foxglove/omgidl-parser");
const { MessageReader } = require("@foxglove/omgidl-serialization");

const args = process.argv.slice(2);
const truncated = args.includes("--truncated");
const [file, expectedPath] = args.filter((a) => !a.startsWith("--"));
const bytes = new Uint8Array(fs.readFileSync(file));
// int64 values (stamps in ns) do not survive JSON.parse as numbers: keep long integers as text.
const expected = JSON.parse(
  fs.readFileSync(expectedPath, "utf8").replace(/([:\[,]\s*)(-?\d{16,})(?=\s*[,\]}])/g, '$1"$2"'),
);
let failures = 0;
let fieldsCompared = 0;
function fail(msg) {
  failures += 1;
  if (failures <= 20) console.error("MISMATCH " + msg);
}

// One decoder per schema, and the definitions to walk fields with.
const decoders = new Map();  // schema id -> {reader, defs, name}
function addSchema(schema) {
  if (schema.encoding !== "omgidl") fail(`schema ${schema.name}: encoding ${schema.encoding}`);
  const text = new TextDecoder().decode(schema.data);
  const defs = parseIDL(text);
  const byName = new Map(defs.map((d) => [d.name, d]));
  if (!byName.has(schema.name) || byName.get(schema.name).aggregatedKind !== "struct")
    fail(`schema ${schema.name}: no such struct in its IDL`);
  decoders.set(schema.id, { reader: new MessageReader(schema.name, defs), byName, name: schema.name });
}

function compare(got, want, typeName, byName, where) {
  const def = byName.get(typeName);
  for (const f of def.definitions) {
    if (f.isConstant) continue;
    const g = got[f.name];
    const w = want[f.name];
    const at = `${where}.${f.name}`;
    if (w === undefined) {
      fail(`${at}: not in the expected sample`);
      continue;
    }
    if (f.isArray) {
      const ga = Array.from(g);
      if (!Array.isArray(w) || ga.length !== w.length) {
        fail(`${at}: length ${ga.length} vs ${Array.isArray(w) ? w.length : "?"}`);
        continue;
      }
      for (let i = 0; i < ga.length; i++) leaf(ga[i], w[i], f, byName, `${at}[${i}]`);
    } else {
      leaf(g, w, f, byName, at);
    }
  }
}

function leaf(g, w, f, byName, at) {
  if (f.isComplex) return compare(g, w, f.type, byName, at);
  fieldsCompared += 1;
  if (f.enumType) {
    const e = byName.get(f.enumType).definitions.find((c) => c.value === g);
    const name = e ? e.name : g;
    if (name !== w) fail(`${at}: ${name} vs ${w}`);
  } else if (typeof g === "bigint") {
    if (g !== BigInt(w)) fail(`${at}: ${g} vs ${w}`);
  } else if (typeof g === "number") {
    const wn = w === "nan" ? NaN : w === "inf" ? Infinity : w === "-inf" ? -Infinity : Number(w);
    if (!(Object.is(g, wn) || g === wn)) fail(`${at}: ${g} vs ${w}`);
  } else if (g !== w) {
    fail(`${at}: ${JSON.stringify(g)} vs ${JSON.stringify(w)}`);
  }
}

// Types that @foxglove/omgidl-serialization 1.0.3 cannot decode although Cyclone's bytes follow
// XTypes 1.3 (7.4.3.5.3): in XCDR2 a sequence of non-primitive elements (PathMap's segments,
// gaps, tags, targets: sequences of @appendable structs) starts with a DHEADER, which that
// reader does not read. For these the decoder must still fail (so that a fixed release is
// noticed and the gap entry removed); their fields are compared up to the first such sequence.
const KNOWN_DECODER_GAPS = new Set(["cohelm::mission::PathMap"]);
const gaps = {};

const counts = {};
function checkMessage(channel, msg) {
  const d = decoders.get(channel.schemaId);
  const topic = channel.topic;
  const list = expected[topic];
  const i = counts[topic] || 0;
  counts[topic] = i + 1;
  if (channel.messageEncoding !== "cdr") fail(`${topic}: message encoding ${channel.messageEncoding}`);
  if (!list || i >= list.length) return fail(`${topic}: message ${i} beyond the ${list ? list.length : 0} published`);
  let got;
  try {
    got = d.reader.readMessage(msg.data);
  } catch (e) {
    if (!KNOWN_DECODER_GAPS.has(d.name)) return fail(`${topic}[${i}]: cannot decode: ${e.message}`);
    gaps[d.name] = (gaps[d.name] || 0) + 1;
    // The fields before the first sequence of structs, decoded with a truncated definition.
    const def = d.byName.get(d.name);
    const cut = def.definitions.findIndex((f) => f.isArray && f.isComplex);
    const head = { ...def, definitions: def.definitions.slice(0, cut) };
    const byName = new Map(d.byName);
    byName.set(d.name, head);
    const defs = Array.from(byName.values());
    got = new MessageReader(d.name, defs).readMessage(msg.data.subarray(0, msg.data.length));
    compare(got, list[i], d.name, byName, `${topic}[${i}]`);
    if (msg.publishTime !== BigInt(list[i].stamp_ns)) fail(`${topic}[${i}]: publish time ${msg.publishTime}`);
    return;
  }
  if (KNOWN_DECODER_GAPS.has(d.name)) fail(`${d.name} now decodes: remove it from KNOWN_DECODER_GAPS`);
  compare(got, list[i], d.name, d.byName, `${topic}[${i}]`);
  // publish time = the sample's stamp_ns; log time = receive time, not before it.
  if (msg.publishTime !== BigInt(list[i].stamp_ns)) fail(`${topic}[${i}]: publish time ${msg.publishTime}`);
  if (msg.logTime < msg.publishTime) fail(`${topic}[${i}]: log time before publish time`);
}

async function main() {
  // 1. Streaming: every record in file order, CRCs of chunks and of the data section.
  const stream = new McapStreamReader({ validateCrcs: true, includeChunks: false });
  stream.append(bytes);
  const channels = new Map();
  let footer = false;
  for (;;) {
    let rec;
    try {
      rec = stream.nextRecord();
    } catch (e) {
      fail(`stream reader: ${e.message}`);
      break;
    }
    if (rec === undefined) break;
    if (rec.type === "Schema") addSchema(rec);
    else if (rec.type === "Channel") channels.set(rec.id, rec);
    else if (rec.type === "Message") checkMessage(channels.get(rec.channelId), rec);
    else if (rec.type === "Footer") footer = true;
  }
  if (!truncated) {
    if (!stream.done() || !footer) fail("stream reader: file incomplete");
    for (const [topic, list] of Object.entries(expected))
      if ((counts[topic] || 0) !== list.length) fail(`${topic}: ${counts[topic] || 0} of ${list.length} messages`);
    // 2. Indexed: footer, summary (CRC), chunk indexes; messages through the index.
    const readable = {
      size: async () => BigInt(bytes.length),
      read: async (offset, size) => bytes.subarray(Number(offset), Number(offset + size)),
    };
    const reader = await McapIndexedReader.Initialize({ readable });
    if (reader.chunkIndexes.length === 0) fail("no chunk index");
    const stats = reader.statistics;
    const total = Object.values(expected).reduce((a, l) => a + l.length, 0);
    if (!stats || stats.messageCount !== BigInt(total)) fail(`statistics: ${stats && stats.messageCount} messages`);
    const indexed = {};
    for await (const m of reader.readMessages({ validateCrcs: true })) {
      const t = reader.channelsById.get(m.channelId).topic;
      indexed[t] = (indexed[t] || 0) + 1;
    }
    for (const [topic, list] of Object.entries(expected))
      if ((indexed[topic] || 0) !== list.length) fail(`indexed ${topic}: ${indexed[topic] || 0} of ${list.length}`);
    // Seeking: a time window through the chunk indexes returns only messages inside it.
    const start = reader.chunkIndexes[0].messageStartTime;
    const end = reader.chunkIndexes[reader.chunkIndexes.length - 1].messageEndTime;
    const mid = start + (end - start) / 2n;
    for await (const m of reader.readMessages({ startTime: mid, validateCrcs: true }))
      if (m.logTime < mid) fail("seek: message before the start time");
  } else if (footer) {
    fail("--truncated, but the file has a footer");
  }
  console.log(JSON.stringify(counts));
  if (failures > 0) {
    console.error(`${failures} mismatches, ${fieldsCompared} fields compared`);
    process.exit(1);
  }
  for (const [name, n] of Object.entries(gaps))
    console.error(`known decoder gap: ${name}: ${n} messages compared up to the first sequence of structs`);
  console.error(`ok: ${fieldsCompared} fields compared, ${decoders.size} schemas`);
}

main().catch((e) => {
  console.error("error: " + (e && e.stack ? e.stack : e));
  process.exit(1);
});
