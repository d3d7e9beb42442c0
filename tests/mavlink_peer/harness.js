// Process and UDP helpers of the node-mavlink integration tests: start a cohelm binary
// with its output prefixed, wait for a log line, collect JSON lines of cohelm-topic echo,
// stop with SIGTERM then SIGKILL; a MAVLink UDP peer built on node-mavlink.
'use strict';
const { spawn } = require('child_process');
const dgram = require('dgram');
const peer = require('./peer_common');

const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
const mono = () => Number(process.hrtime.bigint()) / 1e9;

class Proc {
  constructor(name, cmd, args, env = {}) {
    this.name = name;
    this.lines = [];
    this.child = spawn(cmd, args, { env: { ...process.env, ...env }, stdio: ['ignore', 'pipe', 'pipe'] });
    this.exited = new Promise((resolve) => this.child.on('exit', (code, sig) => resolve({ code, sig })));
    for (const s of [this.child.stdout, this.child.stderr]) {
      let buf = '';
      s.on('data', (d) => {
        buf += d.toString();
        let i;
        while ((i = buf.indexOf('\n')) >= 0) {
          const line = buf.slice(0, i);
          buf = buf.slice(i + 1);
          this.lines.push({ t: mono(), line });
          if (!this.quiet) console.log(`[${this.name}] ${line}`);
          if (this.onLine) this.onLine(line);
        }
      });
    }
  }
  async waitFor(re, timeoutS) {
    const end = mono() + timeoutS;
    while (mono() < end) {
      if (this.lines.some((l) => re.test(l.line))) return true;
      await sleep(20);
    }
    throw new Error(`${this.name}: no line matching ${re} within ${timeoutS} s`);
  }
  async stop(timeoutS = 10) {
    if (this.child.exitCode !== null || this.child.signalCode !== null) return this.exited;
    this.child.kill('SIGTERM');
    const r = await Promise.race([this.exited, sleep(timeoutS * 1000).then(() => null)]);
    if (r) return r;
    this.child.kill('SIGKILL');
    return this.exited;
  }
}

// JSON lines of `cohelm-topic echo TOPIC --json`, each with its receive time.
function echo(bin, topic) {
  const p = new Proc(`echo ${topic}`, `${bin}/cohelm-topic`, ['echo', topic, '--json']);
  p.quiet = true;
  p.samples = [];
  p.onLine = (line) => {
    if (line.startsWith('{')) {
      try { p.samples.push({ t: mono(), s: JSON.parse(line) }); } catch (e) { /* a partial line */ }
    }
  };
  return p;
}

// A MAVLink endpoint on 127.0.0.1: node-mavlink decodes what arrives (every packet with
// its receive time and sender), serialize() sends from (sysid, compid).
class MavPeer {
  constructor(sysid, compid, port = 0) {
    this.sysid = sysid;
    this.compid = compid;
    this.seq = 0;
    this.packets = [];
    this.crcErrors = 0;
    this.sock = dgram.createSocket('udp4');
    this.protocol = new peer.nm.MavLinkProtocolV2(sysid, compid);
    this.splitter = new peer.nm.MavLinkPacketSplitter({}, { onCrcError: () => { this.crcErrors += 1; } });
    const parser = this.splitter.pipe(new peer.nm.MavLinkPacketParser());
    parser.on('data', (pkt) => {
      const C = peer.REGISTRY[pkt.header.msgid];
      const rec = { t: mono(), header: pkt.header, from: this.lastFrom, fields: C ? peer.fieldsOf(pkt.header.msgid, pkt.protocol.data(pkt.payload, C)) : null };
      this.packets.push(rec);
      if (this.onPacket) this.onPacket(rec);
    });
    this.sock.on('message', (msg, rinfo) => { this.lastFrom = rinfo; this.splitter.write(msg); });
    this.ready = new Promise((resolve) => this.sock.bind(port, '127.0.0.1', resolve));
  }
  send(msgid, fields, port, host = '127.0.0.1') {
    const buf = this.protocol.serialize(peer.makeMessage(msgid, fields), this.seq);
    this.seq = (this.seq + 1) & 255;
    this.sock.send(buf, port, host);
    return buf;
  }
  raw(buf, port, host = '127.0.0.1') { this.sock.send(buf, port, host); }
  of(msgid, sinceT = 0) { return this.packets.filter((p) => p.header.msgid === msgid && p.t >= sinceT); }
  close() { this.sock.close(); }
}

// Rate and period spread of packet receive times.
function rateOf(packets) {
  if (packets.length < 3) return { hz: 0, p50_ms: NaN, p99_ms: NaN, max_ms: NaN, n: packets.length };
  const d = [];
  for (let i = 1; i < packets.length; ++i) d.push((packets[i].t - packets[i - 1].t) * 1000);
  const sorted = [...d].sort((a, b) => a - b);
  const q = (x) => sorted[Math.min(sorted.length - 1, Math.floor(x * sorted.length))];
  const mean = d.reduce((s, x) => s + x, 0) / d.length;
  const sd = Math.sqrt(d.reduce((s, x) => s + (x - mean) ** 2, 0) / d.length);
  return { hz: (packets.length - 1) / (packets[packets.length - 1].t - packets[0].t), p50_ms: q(0.5), p99_ms: q(0.99), max_ms: sorted[sorted.length - 1], sd_ms: sd, n: packets.length };
}

// check(ok, what) prints and collects; finish() exits 1 naming every failed check.
function checker() {
  const failures = [];
  const check = (ok, what) => {
    console.log(`${ok ? 'ok  ' : 'FAIL'} ${what}`);
    if (!ok) failures.push(what);
  };
  const finish = () => {
    if (failures.length) {
      console.error(`FAILED ${failures.length}:\n  ${failures.join('\n  ')}`);
      process.exit(1);
    }
    console.log('all checks passed');
  };
  return { check, finish };
}

// Polls fn every 10 ms until it returns something truthy (returned), or null after timeoutS.
async function until(fn, timeoutS) {
  const end = mono() + timeoutS;
  while (mono() < end) {
    const v = fn();
    if (v) return v;
    await sleep(10);
  }
  return null;
}

module.exports = { Proc, echo, MavPeer, rateOf, sleep, mono, checker, until };
