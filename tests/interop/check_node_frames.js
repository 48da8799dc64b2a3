// node-mavlink -> Kestrel: node serializes every message (its own truncation, extensions set and
// unset, an all-zero payload, a signed frame) behind a garbage prefix and with garbage between
// frames; the C++ tool parses the file and compares every field with the values node used.
// usage: node check_node_frames.js <mavlink_interop_tool> <work dir>
'use strict';
const fs = require('fs');
const path = require('path');
const { execFileSync } = require('child_process');
const { MavLinkProtocolV2, minimal, common } = require('node-mavlink');
const { fieldsOf } = require('./common');

const KEY_HEX = '1f1e1d1c1b1a191817161514131211100f0e0d0c0b0a09080706050403020100';

function messages() {
  const out = [];
  const hb = new minimal.Heartbeat();
  Object.assign(hb, { type: 2, autopilot: 12, baseMode: 0x81, customMode: 0x00060000, systemStatus: 4, mavlinkVersion: 3 });
  out.push(hb);
  const st = new common.SystemTime();
  Object.assign(st, { timeUnixUsec: 1704067200654321n, timeBootMs: 4242 });
  out.push(st);
  const aq = new common.AttitudeQuaternion();
  Object.assign(aq, { timeBootMs: 77, q1: 0.9238795, q2: 0, q3: 0, q4: 0.3826834, rollspeed: 0.01, pitchspeed: 0.02, yawspeed: -0.03, reprOffsetQ: [0, 0, 0, 0] });
  out.push(aq); // extension all zero: node truncates it away
  const aq2 = new common.AttitudeQuaternion();
  Object.assign(aq2, { timeBootMs: 78, q1: 1, q2: 0, q3: 0, q4: 0, rollspeed: 0, pitchspeed: 0, yawspeed: 0, reprOffsetQ: [0.5, 0.5, 0.5, 0.5] });
  out.push(aq2);
  const lp = new common.LocalPositionNed();
  Object.assign(lp, { timeBootMs: 100, x: 10.1, y: -20.2, z: -5.5, vx: 1.1, vy: -0.9, vz: 0 });
  out.push(lp); // vz = 0: trailing zeros truncated
  const cl = new common.CommandLong();
  Object.assign(cl, { _param1: 1, _param2: 4, _param3: 3, _param4: 0, _param5: 0, _param6: 0, _param7: 0, command: 176, targetSystem: 1, targetComponent: 1, confirmation: 0 });
  out.push(cl);
  const ack = new common.CommandAck();
  Object.assign(ack, { command: 511, result: 0, progress: 0, resultParam2: 0, targetSystem: 0, targetComponent: 0 });
  out.push(ack);
  const ack2 = new common.CommandAck();
  Object.assign(ack2, { command: 22, result: 5, progress: 255, resultParam2: -123456, targetSystem: 42, targetComponent: 191 });
  out.push(ack2);
  const sp = new common.SetPositionTargetLocalNed();
  Object.assign(sp, { timeBootMs: 9000, targetSystem: 1, targetComponent: 1, coordinateFrame: 1, typeMask: 0x0800, x: 1.5, y: -2.5, z: -3.5, vx: 0.1, vy: 0.2, vz: 0.3, afx: 0.01, afy: 0.02, afz: 0.03, yaw: 3.14, yawRate: 0 });
  out.push(sp);
  const pt = new common.PositionTargetLocalNed();
  Object.assign(pt, { timeBootMs: 9001, coordinateFrame: 1, typeMask: 0x0DF8, x: 0, y: 0, z: 0, vx: 0, vy: 0, vz: 0, afx: 0, afy: 0, afz: 0, yaw: -1.2, yawRate: 0.4 });
  out.push(pt);
  const ts = new common.TimeSync();
  Object.assign(ts, { tc1: 0n, ts1: 1700000000000000001n, targetSystem: 0, targetComponent: 0 });
  out.push(ts);
  const ts2 = new common.TimeSync();
  Object.assign(ts2, { tc1: -9000000000n, ts1: 123n, targetSystem: 42, targetComponent: 191 });
  out.push(ts2);
  const tx = new common.StatusText();
  Object.assign(tx, { severity: 3, text: 'PX4: failsafe', id: 0, chunkSeq: 0 });
  out.push(tx);
  const od = new common.Odometry();
  Object.assign(od, {
    timeUsec: 123456789012n, frameId: 1, childFrameId: 8, x: 1, y: 2, z: 3, q: [1, 0, 0, 0],
    vx: 0.5, vy: 0.6, vz: 0.7, rollspeed: 0.1, pitchspeed: 0.2, yawspeed: 0.3,
    poseCovariance: Array.from({ length: 21 }, (_, i) => i * 0.1),
    velocityCovariance: Array.from({ length: 21 }, (_, i) => -i),
    resetCounter: 3, estimatorType: 0, quality: 0,
  });
  out.push(od); // quality/estimatorType zero: truncated after resetCounter
  const zero = new common.CommandAck();
  Object.assign(zero, { command: 0, result: 0, progress: 0, resultParam2: 0, targetSystem: 0, targetComponent: 0 });
  out.push(zero); // all-zero payload: node sends length 0
  return out;
}

function main() {
  const [tool, workDir] = process.argv.slice(2);
  fs.mkdirSync(workDir, { recursive: true });
  const protocol = new MavLinkProtocolV2(1, 1);
  const signing = new MavLinkProtocolV2(1, 1, MavLinkProtocolV2.IFLAG_SIGNED);
  const key = Buffer.from(KEY_HEX, 'hex');
  // Garbage prefix with false starts (0xFD followed by nonsense) and bytes between frames.
  const chunks = [Buffer.from([0x00, 0xFD, 0xFD, 0x13, 0xFE, 0x55, 0xFD, 0x09, 0x00, 0x00, 0x07])];
  const frames = [];
  let seq = 0;
  for (const m of messages()) {
    const buf = protocol.serialize(m, seq);
    chunks.push(buf);
    if (seq % 4 === 1) chunks.push(Buffer.from([0xFD, 0x30, 0x11]));
    frames.push({ name: m.constructor.MSG_NAME, msgid: m.constructor.MSG_ID, seq, sysid: 1, compid: 1, signed: false, payloadLength: buf[1], fields: fieldsOf(m.constructor, m) });
    seq += 1;
  }
  seq += 2; // two lost frames
  const hb = messages()[0];
  const signed = signing.sign(signing.serialize(hb, seq), 5, key);
  chunks.push(signed);
  frames.push({ name: 'HEARTBEAT', msgid: 0, seq, sysid: 1, compid: 1, signed: true, payloadLength: signed[1], fields: fieldsOf(hb.constructor, hb) });
  chunks.push(Buffer.from([0xFD, 0xFF]));  // garbage suffix
  const bin = path.join(workDir, 'node_frames.bin');
  const json = path.join(workDir, 'node_frames.json');
  fs.writeFileSync(bin, Buffer.concat(chunks));
  const plainFields = (f) => JSON.parse(JSON.stringify(f, (k, v) => (typeof v === 'bigint' ? v.toString() : v)));
  fs.writeFileSync(json, JSON.stringify({ keyHex: KEY_HEX, expectSequenceLost: 2, frames: frames.map(plainFields) }, null, 2));
  console.log(`node-mavlink wrote ${frames.length} frames`);
  execFileSync(tool, ['read', bin, json], { stdio: 'inherit' });
}

try { main(); } catch (e) { console.error(e.message); process.exit(1); }
