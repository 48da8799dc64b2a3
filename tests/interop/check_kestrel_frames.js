// Kestrel -> node-mavlink: the C++ tool writes frames and the values it meant; node-mavlink parses
// the bytes and every field, header byte and the signature are compared.
// usage: node check_kestrel_frames.js <mavlink_interop_tool> <work dir>
'use strict';
const fs = require('fs');
const path = require('path');
const { execFileSync } = require('child_process');
const { REGISTRY, parseWithNode, fieldsOf, sameValue } = require('./common');

async function main() {
  const [tool, workDir] = process.argv.slice(2);
  fs.mkdirSync(workDir, { recursive: true });
  const bin = path.join(workDir, 'kestrel_frames.bin');
  const expectedPath = path.join(workDir, 'kestrel_frames.json');
  execFileSync(tool, ['write', bin, expectedPath], { stdio: 'inherit' });
  const expected = JSON.parse(fs.readFileSync(expectedPath, 'utf8'));
  const key = Buffer.from(expected.keyHex, 'hex');
  const { packets, crcErrors } = await parseWithNode(fs.readFileSync(bin));
  const failures = [];
  if (crcErrors !== 0) failures.push(`node-mavlink reported ${crcErrors} CRC errors`);
  if (packets.length !== expected.frames.length) {
    failures.push(`node parsed ${packets.length} frames, Kestrel wrote ${expected.frames.length}`);
  }
  expected.frames.forEach((want, i) => {
    const p = packets[i];
    if (!p) return;
    const h = p.header;
    const where = `frame ${i} ${want.name}`;
    for (const [k, v] of [['msgid', h.msgid], ['seq', h.seq], ['sysid', h.sysid], ['compid', h.compid],
      ['payloadLength', h.payloadLength]]) {
      if (want[k] !== v) failures.push(`${where}: ${k} ${v} != ${want[k]}`);
    }
    if (want.signed) {
      if (!p.signature || !p.signature.matches(key)) failures.push(`${where}: signature does not verify`);
    } else if (p.signature) {
      failures.push(`${where}: unexpected signature`);
    }
    const clazz = REGISTRY[h.msgid];
    if (!clazz) { failures.push(`${where}: node does not know msgid ${h.msgid}`); return; }
    if (clazz.MSG_NAME !== want.name) failures.push(`${where}: node calls it ${clazz.MSG_NAME}`);
    const got = fieldsOf(clazz, p.protocol.data(p.payload, clazz));
    for (const [name, value] of Object.entries(want.fields)) {
      if (!(name in got)) failures.push(`${where}: node has no field ${name}`);
      else if (!sameValue(value, got[name])) {
        failures.push(`${where}.${name}: kestrel ${JSON.stringify(value)} node ${JSON.stringify(got[name])}`);
      }
    }
    for (const name of Object.keys(got)) {
      if (!(name in want.fields)) failures.push(`${where}: Kestrel does not report field ${name}`);
    }
  });
  console.log(`node-mavlink parsed ${packets.length}/${expected.frames.length} Kestrel frames, ${failures.length} mismatches`);
  failures.forEach((f) => console.error(f));
  process.exit(failures.length === 0 ? 0 : 1);
}

main().catch((e) => { console.error(e); process.exit(1); });
