// Shared helpers of the interop scripts: node-mavlink's registry, stream parsing, comparison.
'use strict';
const { Readable } = require('stream');
const {
  MavLinkPacketSplitter, MavLinkPacketParser, minimal, common,
} = require('node-mavlink');

const REGISTRY = { ...minimal.REGISTRY, ...common.REGISTRY };

// Parses a byte buffer with node-mavlink; resolves to { packets, crcErrors }.
function parseWithNode(buffer) {
  return new Promise((resolve, reject) => {
    let crcErrors = 0;
    const packets = [];
    const splitter = new MavLinkPacketSplitter({}, { onCrcError: () => { crcErrors += 1; } });
    Readable.from([buffer]).pipe(splitter).pipe(new MavLinkPacketParser())
      .on('data', (p) => packets.push(p))
      .on('end', () => resolve({ packets, crcErrors }))
      .on('error', reject);
  });
}

// JSON-safe view of a node-mavlink message: bigints as strings, NaN as null.
function plain(value) {
  if (typeof value === 'bigint') return value.toString();
  if (Array.isArray(value)) return value.map(plain);
  if (typeof value === 'number' && Number.isNaN(value)) return null;
  return value;
}

function fieldsOf(clazz, data) {
  const out = {};
  for (const f of clazz.FIELDS) out[f.name] = plain(data[f.name]);
  return out;
}

// Floats compare after rounding to float32 (the wire type); NaN travels as null.
function sameValue(want, got) {
  if (Array.isArray(want)) {
    return Array.isArray(got) && want.length === got.length && want.every((w, i) => sameValue(w, got[i]));
  }
  if (want === null) return got === null;
  if (typeof want === 'number' && typeof got === 'number') return Math.fround(want) === Math.fround(got);
  return want === got;
}

module.exports = { REGISTRY, parseWithNode, fieldsOf, plain, sameValue };
