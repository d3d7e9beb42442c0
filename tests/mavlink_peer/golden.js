// Golden frames both ways between our codec (mavlink_golden, the C++ of
// services/vehicle_io/core/mavlink) and npm's node-mavlink, an independent implementation:
//  1. the table: for every message we use, CRC_EXTRA (stated and derived), lengths and the
//     wire-order field list equal node-mavlink's;
//  2. node-mavlink encodes -> we decode, field for field (and header);
//  3. we encode -> node-mavlink decodes, field for field; the bytes are identical too
//     (same truncation of trailing zeros);
//  4. a frame with a flipped byte: both reject it; a frame node-mavlink signs: we reject it
//     as signed.
// usage: node golden.js BUILD/bin/mavlink_golden        exit 0 when everything agrees
'use strict';
const { execFileSync } = require('child_process');
const peer = require('./peer_common');

const tool = process.argv[2];
if (!tool) { console.error('usage: node golden.js PATH/mavlink_golden'); process.exit(2); }
const failures = [];
const fail = (m) => failures.push(m);

// --- 1. the table ---
const table = JSON.parse(execFileSync(tool, ['table']).toString());
const baseType = (t) => t.replace('[]', '').replace('uint8_t_mavlink_version', 'uint8_t');
const typeSize = { char: 1, uint8_t: 1, int8_t: 1, uint16_t: 2, int16_t: 2, uint32_t: 4, int32_t: 4, float: 4, uint64_t: 8, int64_t: 8, double: 8 };
for (const m of table) {
  const C = peer.classOf(m.id);
  if (C.MSG_NAME !== m.name) fail(`table ${m.id}: name ${m.name} vs node ${C.MSG_NAME}`);
  if (C.MAGIC_NUMBER !== m.crc_extra) fail(`table ${m.name}: CRC_EXTRA ${m.crc_extra} vs node ${C.MAGIC_NUMBER}`);
  if (m.computed_crc_extra !== m.crc_extra) fail(`table ${m.name}: derived CRC_EXTRA ${m.computed_crc_extra} vs stated ${m.crc_extra}`);
  if (C.PAYLOAD_LENGTH !== m.max_len) fail(`table ${m.name}: max_len ${m.max_len} vs node ${C.PAYLOAD_LENGTH}`);
  const nodeBase = C.FIELDS.filter((f) => !f.extension).reduce((s, f) => s + f.size * (f.length || 1), 0);
  if (nodeBase !== m.base_len) fail(`table ${m.name}: base_len ${m.base_len} vs node ${nodeBase}`);
  const ours = m.fields.map((f) => `${f.name}:${f.type}${f.array_len ? `[${f.array_len}]` : ''}${f.extension ? '+ext' : ''}`);
  // HEARTBEAT.mavlink_version is typed uint8_t_mavlink_version in the XML; the CRC uses uint8_t.
  const theirs = C.FIELDS.map((f) => `${f.source}:${baseType(f.type)}${f.length ? `[${f.length}]` : ''}${f.extension ? '+ext' : ''}`);
  if (ours.join(',') !== theirs.join(',')) fail(`table ${m.name}: fields\n  ours  ${ours}\n  node  ${theirs}`);
  for (const f of C.FIELDS) {
    if (!typeSize[baseType(f.type)]) fail(`table ${m.name}: unexpected type ${f.type}`);
    const offset = C.FIELDS.slice(0, C.FIELDS.indexOf(f)).reduce((s, g) => s + g.size * (g.length || 1), 0);
    if (offset !== f.offset) fail(`table ${m.name}.${f.source}: node offset ${f.offset} vs wire order ${offset}`);
  }
}
console.log(`table: ${table.length} messages checked (${table.map((m) => `${m.name} ${m.crc_extra}`).join(', ')})`);

// --- cases: every message, extremes, truncation with and without extensions ---
const long50 = 'ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwx';  // 50 characters, no terminator
const cases = [
  { msgid: 0, sysid: 255, compid: 190, seq: 0, fields: { custom_mode: 0, type: 6, autopilot: 8, base_mode: 0, system_status: 4, mavlink_version: 3 } },
  { msgid: 0, sysid: 1, compid: 1, seq: 17, fields: { custom_mode: 2, type: 12, autopilot: 3, base_mode: 209, system_status: 4, mavlink_version: 3 } },
  { msgid: 0, sysid: 1, compid: 1, seq: 255, fields: { custom_mode: 4294967295, type: 12, autopilot: 3, base_mode: 81, system_status: 3, mavlink_version: 3 } },
  { msgid: 1, sysid: 1, compid: 1, seq: 3, fields: { onboard_control_sensors_present: 0x1020ffff, onboard_control_sensors_enabled: 7, onboard_control_sensors_health: 65535, load: 312, voltage_battery: 15812, current_battery: -1, drop_rate_comm: 0, errors_comm: 0, errors_count1: 1, errors_count2: 2, errors_count3: 3, errors_count4: 65535, battery_remaining: -1 } },
  { msgid: 1, sysid: 1, compid: 1, seq: 4, fields: { voltage_battery: 12000, current_battery: 32767, battery_remaining: -128, onboard_control_sensors_health_extended: 4294967295 } },
  { msgid: 30, sysid: 1, compid: 1, seq: 9, fields: { time_boot_ms: 123456789, roll: 0.01, pitch: -0.02, yaw: 3.14159, rollspeed: 0, pitchspeed: -1e-6, yawspeed: 0.5 } },
  { msgid: 30, sysid: 1, compid: 1, seq: 10, fields: { time_boot_ms: 0, roll: 0, pitch: 0, yaw: 0, rollspeed: 0, pitchspeed: 0, yawspeed: 0 } },
  { msgid: 69, sysid: 255, compid: 190, seq: 42, fields: { x: 1000, y: -1000, z: 500, r: -250, buttons: 0, target: 1 } },
  { msgid: 69, sysid: 255, compid: 190, seq: 43, fields: { x: -32768, y: 32767, z: 0, r: 7, buttons: 65535, target: 1, buttons2: 1, enabled_extensions: 3, s: -5, t: 6, aux1: 1, aux2: -2, aux3: 3, aux4: -4, aux5: 5, aux6: -6 } },
  { msgid: 69, sysid: 255, compid: 190, seq: 44, fields: { x: 0, y: 0, z: 500, r: 0, buttons: 0, target: 1, aux3: 9 } },
  { msgid: 76, sysid: 255, compid: 190, seq: 5, fields: { param1: 1, param2: 2, param3: 0, param4: 0, param5: 0, param6: 0, param7: 0, command: 176, target_system: 1, target_component: 1, confirmation: 0 } },
  { msgid: 76, sysid: 255, compid: 190, seq: 6, fields: { param1: 30, param2: 100000, param3: -1.5, param4: 0.1, param5: 1e10, param6: -0.25, param7: 7, command: 511, target_system: 1, target_component: 1, confirmation: 2 } },
  { msgid: 77, sysid: 1, compid: 1, seq: 7, fields: { command: 400, result: 0 } },
  { msgid: 77, sysid: 1, compid: 1, seq: 8, fields: { command: 176, result: 4, progress: 100, result_param2: -123456, target_system: 255, target_component: 190 } },
  { msgid: 137, sysid: 1, compid: 1, seq: 11, fields: { time_boot_ms: 5000, press_abs: 1092.75, press_diff: 0, temperature: 1850, temperature_press_diff: 0 } },
  { msgid: 137, sysid: 1, compid: 1, seq: 12, fields: { time_boot_ms: 5001, press_abs: 1013.25, press_diff: -0.5, temperature: -32768, temperature_press_diff: 12 } },
  { msgid: 253, sysid: 1, compid: 1, seq: 13, fields: { severity: 2, text: 'Failsafe: pilot input', id: 0, chunk_seq: 0 } },
  { msgid: 253, sysid: 1, compid: 1, seq: 14, fields: { severity: 6, text: long50, id: 513, chunk_seq: 2 } },
];
const covered = new Set(cases.map((c) => c.msgid));
for (const m of table) if (!covered.has(m.id)) fail(`no golden case for ${m.name}`);

async function main() {
  // --- 2. node encodes -> we decode ---
  const nodeFrames = cases.map((c) => peer.encode(c.msgid, c.fields, c.sysid, c.compid, c.seq));
  const decoded = execFileSync(tool, ['decode'], { input: nodeFrames.map((b) => b.toString('hex')).join('\n') + '\n' })
    .toString().trim().split('\n').map((l) => JSON.parse(l));
  cases.forEach((c, i) => {
    const d = decoded[i];
    if (d.errors.length || d.frames.length !== 1) { fail(`case ${i}: we decoded ${JSON.stringify(d)}`); return; }
    const f = d.frames[0];
    for (const k of ['msgid', 'sysid', 'compid', 'seq']) if (f[k] !== c[k]) fail(`case ${i}: header ${k} ${f[k]} vs ${c[k]}`);
    if (f.wire_len !== nodeFrames[i][1]) fail(`case ${i}: wire_len ${f.wire_len} vs node ${nodeFrames[i][1]}`);
    failures.push(...peer.compareFields(c.msgid, c.fields, f.fields, `node->us case ${i}`));
  });

  // --- 3. we encode -> node decodes; identical bytes ---
  const ours = execFileSync(tool, ['encode'], {
    input: cases.map((c) => JSON.stringify({ ...c, fields: normalise(c) })).join('\n') + '\n',
  }).toString().trim().split('\n').map((h) => Buffer.from(h, 'hex'));
  for (let i = 0; i < cases.length; ++i) {
    const c = cases[i];
    // One known difference: for an all-zero payload node-mavlink sends no payload byte, we
    // send one (the MAVLink spec and its C library never truncate the first byte). Each
    // side decodes the other's form (checked above and below).
    const zeroPayload = nodeFrames[i][1] === 0 && ours[i][1] === 1 && ours[i][10] === 0;
    if (zeroPayload) console.log(`case ${i}: all-zero payload, node-mavlink len 0, ours len 1`);
    else if (!ours[i].equals(nodeFrames[i])) fail(`case ${i}: bytes differ\n  ours ${ours[i].toString('hex')}\n  node ${nodeFrames[i].toString('hex')}`);
    const r = await peer.decode(ours[i]);
    if (r.crcErrors || r.packets.length !== 1) { fail(`case ${i}: node decoded ${r.packets.length} packets, ${r.crcErrors} CRC errors`); continue; }
    const p = r.packets[0];
    if (p.header.msgid !== c.msgid || p.header.sysid !== c.sysid || p.header.compid !== c.compid || p.header.seq !== c.seq) fail(`case ${i}: node header ${JSON.stringify(p.header)}`);
    failures.push(...peer.compareFields(c.msgid, c.fields, p.fields, `us->node case ${i}`));
  }

  // --- 4. corrupt and signed frames ---
  const flipped = Buffer.from(nodeFrames[7]);
  flipped[12] ^= 0x10;
  const [dFlip] = execFileSync(tool, ['decode'], { input: flipped.toString('hex') + '\n' }).toString().trim().split('\n').map((l) => JSON.parse(l));
  if (dFlip.frames.length !== 0 || !dFlip.errors.some((e) => e.error === 'bad_crc')) fail(`flipped frame: we gave ${JSON.stringify(dFlip)}`);
  const rFlip = await peer.decode(flipped);
  if (rFlip.packets.length !== 0 || rFlip.crcErrors !== 1) fail(`flipped frame: node gave ${rFlip.packets.length} packets, ${rFlip.crcErrors} CRC errors`);

  const key = peer.nm.MavLinkPacketSignature.key('cohelm test');
  const sp = new peer.nm.MavLinkProtocolV2(255, 190, peer.nm.MavLinkProtocolV2.IFLAG_SIGNED);
  const signed = sp.sign(sp.serialize(peer.makeMessage(69, cases[7].fields), 1), 1, key, Date.UTC(2026, 0, 1));
  const rSigned = await peer.decode(signed);
  if (rSigned.packets.length !== 1 || !rSigned.packets[0].signed) fail('node did not read its own signed frame');
  const [dSigned] = execFileSync(tool, ['decode'], { input: Buffer.concat([signed, nodeFrames[7]]).toString('hex') + '\n' }).toString().trim().split('\n').map((l) => JSON.parse(l));
  if (dSigned.frames.length !== 1 || !dSigned.errors.some((e) => e.error === 'signed_frame_rejected')) fail(`signed frame: we gave ${JSON.stringify(dSigned)}`);

  console.log(`${cases.length} golden cases both ways, a flipped and a signed frame`);
  if (failures.length) {
    console.error(`FAILED (${failures.length}):\n${failures.join('\n')}`);
    process.exit(1);
  }
  console.log('node-mavlink and our codec agree');
}

// Every field of the case's message (defaults 0 / ''), for our encoder's strict reader.
function normalise(c) {
  const C = peer.classOf(c.msgid);
  const out = {};
  for (const f of C.FIELDS) out[f.source] = c.fields[f.source] === undefined ? (f.type.startsWith('char') ? '' : 0) : c.fields[f.source];
  return out;
}

main().catch((e) => { console.error(e); process.exit(1); });
