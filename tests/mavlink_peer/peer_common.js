// Shared helpers of the node-mavlink checks: the registry, snake_case <-> node-mavlink
// field names, encoding a message given XML field names, and decoding datagrams.
'use strict';
const nm = require('node-mavlink');

const REGISTRY = { ...nm.minimal.REGISTRY, ...nm.common.REGISTRY, ...nm.ardupilotmega.REGISTRY };

function classOf(msgid) {
  const c = REGISTRY[msgid];
  if (!c) throw new Error(`node-mavlink knows no message ${msgid}`);
  return c;
}

// A node-mavlink message of id `msgid` from XML-named fields (missing ones are 0 / '').
function makeMessage(msgid, fields) {
  const C = classOf(msgid);
  const m = new C();
  for (const f of C.FIELDS) {
    const v = fields[f.source];
    if (f.type.startsWith('char')) m[f.name] = v === undefined ? '' : v;
    else m[f.name] = v === undefined ? 0 : v;
  }
  return m;
}

// XML-named fields of a decoded node-mavlink message.
function fieldsOf(msgid, data) {
  const C = classOf(msgid);
  const out = {};
  for (const f of C.FIELDS) out[f.source] = data[f.name];
  return out;
}

function encode(msgid, fields, sysid, compid, seq) {
  const p = new nm.MavLinkProtocolV2(sysid, compid);
  return p.serialize(makeMessage(msgid, fields), seq);
}

// Decodes the frames of one buffer with node-mavlink's splitter + parser.
// Resolves to { packets: [{header, fields}], crcErrors }.
function decode(buf) {
  return new Promise((resolve, reject) => {
    let crcErrors = 0;
    const splitter = new nm.MavLinkPacketSplitter({}, { onCrcError: () => { crcErrors += 1; } });
    const parser = splitter.pipe(new nm.MavLinkPacketParser());
    const packets = [];
    parser.on('data', (pkt) => {
      const C = REGISTRY[pkt.header.msgid];
      packets.push({
        header: pkt.header,
        signed: !!pkt.signature,
        fields: C ? fieldsOf(pkt.header.msgid, pkt.protocol.data(pkt.payload, C)) : null,
      });
    });
    parser.on('end', () => resolve({ packets, crcErrors }));
    parser.on('error', reject);
    splitter.end(buf);
  });
}

// Equality of one field: float32 fields compare as float32, the rest exactly.
function sameField(type, a, b) {
  if (type === 'float') return Math.fround(a) === Math.fround(b);
  if (type.startsWith('char')) return String(a).replace(/\0+$/, '') === String(b).replace(/\0+$/, '');
  return Number(a) === Number(b);
}

function compareFields(msgid, expected, got, where) {
  const C = classOf(msgid);
  const bad = [];
  for (const f of C.FIELDS) {
    const e = expected[f.source] === undefined ? (f.type.startsWith('char') ? '' : 0) : expected[f.source];
    if (!sameField(f.type, e, got[f.source])) bad.push(`${where}: ${C.MSG_NAME}.${f.source} expected ${e} got ${got[f.source]}`);
  }
  return bad;
}

module.exports = { nm, REGISTRY, classOf, makeMessage, fieldsOf, encode, decode, compareFields };
