#!/usr/bin/env node
// Decode a Sylva LiDAR scan with third-party npm readers and print what they see.
//
//   node read_scan.mjs scan.las [scan.ply] > decoded.json
//
// LAS: the `copc` package's LAS 1.4 module (Las.Header, Las.Vlr, Las.ExtraBytes,
// Las.View) decodes the header, the VLRs, the Extra Bytes descriptors and every
// point field, the extra bytes included, by the names in the Extra Bytes VLR.
// Nothing of the LAS file is decoded by hand here.
//
// PLY: three.js's PLYLoader decodes the binary body. PLYLoader keeps only the
// properties it knows (x y z, nx ny nz, red green blue) unless told the names of
// the others, and it neither reports the header nor notices a mapped property
// that is missing (it fills it with 0). So this script reads the property names
// (the ASCII header lines up to `end_header`, see plyHeaderProperties) by hand,
// only to hand every non-standard vertex property to
// setCustomPropertyNameMapping and to check the count; every value comes from
// PLYLoader.
//
// Output: one JSON object on stdout. Exit status 2 with a message on stderr if a
// reader cannot decode a file, 1 on bad usage.

import { readFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import { dirname, join } from 'node:path';

import copc from 'copc';
import { ColorManagement } from 'three';
import { PLYLoader } from 'three/examples/jsm/loaders/PLYLoader.js';

const { Las } = copc;
const MAX_POINTS = 2000;
const require = createRequire(import.meta.url);

class DecodeError extends Error {}

function packageVersion(name) {
  // three's "exports" hides its package.json: walk up from its entry point.
  let dir = dirname(require.resolve(name));
  for (;;) {
    try {
      const pkg = JSON.parse(readFileSync(join(dir, 'package.json'), 'utf8'));
      if (pkg.name === name) return pkg.version;
    } catch {
      // no package.json at this level
    }
    const up = dirname(dir);
    if (up === dir) return 'unknown';
    dir = up;
  }
}

function readBytes(path) {
  const b = readFileSync(path);
  // A plain Uint8Array over its own ArrayBuffer (not a pooled Buffer view).
  return new Uint8Array(b.buffer.slice(b.byteOffset, b.byteOffset + b.byteLength));
}

// copc dimension name -> our output name
const LAS_FIELDS = {
  X: 'x', Y: 'y', Z: 'z',
  Intensity: 'intensity',
  ReturnNumber: 'return_number',
  NumberOfReturns: 'number_of_returns',
  Classification: 'classification',
  GpsTime: 'gps_time',
  ScanAngle: 'scan_angle',
  UserData: 'user_data',
  PointSourceId: 'point_source_id',
  ScannerChannel: 'scanner_channel',
  ScanDirectionFlag: 'scan_direction',
  EdgeOfFlightLine: 'edge_of_flight_line',
  Synthetic: 'synthetic',
  KeyPoint: 'key_point',
  Withheld: 'withheld',
  Overlap: 'overlap',
  Red: 'red', Green: 'green', Blue: 'blue', Infrared: 'infrared',
};

function countInto(counts, key) {
  counts[key] = (counts[key] ?? 0) + 1;
}

async function readLas(path) {
  const reader = `copc@${packageVersion('copc')}`;
  try {
    const bytes = readBytes(path);
    const header = Las.Header.parse(bytes);
    const get = async (begin, end) => {
      if (end > bytes.length) throw new Error(`file ends at ${bytes.length}, wanted ${end}`);
      return bytes.slice(begin, end);
    };
    const vlrs = await Las.Vlr.walk(get, header);
    const ebVlr = Las.Vlr.find(vlrs, 'LASF_Spec', 4);
    const extraBytes = ebVlr ? Las.ExtraBytes.parse(await Las.Vlr.fetch(get, ebVlr)) : [];

    const count = header.pointCount;
    const start = header.pointDataOffset;
    const end = start + count * header.pointDataRecordLength;
    if (end > bytes.length) {
      throw new Error(`header says ${count} points of ${header.pointDataRecordLength} bytes `
        + `from ${start}, but the file has ${bytes.length} bytes`);
    }
    const view = Las.View.create(bytes.slice(start, end), header, extraBytes);
    if (view.pointCount !== count) {
      throw new Error(`reader sees ${view.pointCount} points, header says ${count}`);
    }
    const names = Object.keys(view.dimensions);
    const getters = Object.fromEntries(names.map((n) => [n, view.getter(n)]));
    const extraDims = names.filter((n) => !(n in LAS_FIELDS));
    const hasNormal = ['normal_x', 'normal_y', 'normal_z'].every((n) => extraDims.includes(n));

    const points = [];
    const classificationCounts = {};
    const returnCounts = {};
    const min = [Infinity, Infinity, Infinity];
    const max = [-Infinity, -Infinity, -Infinity];
    for (let i = 0; i < count; i++) {
      const xyz = [getters.X(i), getters.Y(i), getters.Z(i)];
      for (let a = 0; a < 3; a++) {
        if (xyz[a] < min[a]) min[a] = xyz[a];
        if (xyz[a] > max[a]) max[a] = xyz[a];
      }
      countInto(classificationCounts, getters.Classification(i));
      countInto(returnCounts, getters.ReturnNumber(i));
      if (i >= MAX_POINTS) continue;
      const p = {};
      for (const n of names) {
        if (hasNormal && n.startsWith('normal_')) continue;
        const v = getters[n](i);
        p[LAS_FIELDS[n] ?? n] = typeof v === 'boolean' ? Number(v) : v;
      }
      if (hasNormal) p.normal = [getters.normal_x(i), getters.normal_y(i), getters.normal_z(i)];
      points.push(p);
    }
    return {
      reader,
      version: `${header.majorVersion}.${header.minorVersion}`,
      point_format: header.pointDataRecordFormat,
      record_length: header.pointDataRecordLength,
      system_identifier: header.systemIdentifier,
      generating_software: header.generatingSoftware,
      global_encoding: header.globalEncoding,
      count,
      scale: header.scale,
      offset: header.offset,
      min: header.min,
      max: header.max,
      points_min: count ? min : null,
      points_max: count ? max : null,
      header_counts_by_return: header.pointCountByReturn,
      vlrs: vlrs.map((v) => ({ user_id: v.userId, record_id: v.recordId, length: v.contentLength })),
      extra_bytes: extraBytes.map((e) => ({ name: e.name, type: e.type ?? null, length: e.length })),
      // copc ignores record bytes past the described extra bytes: report the sum
      // so a check can see it equals record_length minus the format's base size.
      extra_bytes_total_length: extraBytes.reduce((sum, e) => sum + e.length, 0),
      extra_dims: extraDims,
      fields: names.map((n) => LAS_FIELDS[n] ?? n),
      classification_counts: classificationCounts,
      return_counts: returnCounts,
      points,
    };
  } catch (e) {
    throw new DecodeError(`${reader} cannot decode LAS file ${path}: ${e.message}`);
  }
}

// Hand-read the PLY header's vertex property names: only to tell PLYLoader which
// non-standard properties to keep and to check the vertex count (see the top).
function plyHeaderProperties(bytes) {
  const n = Math.min(bytes.length, 65536);
  const text = Buffer.from(bytes.buffer, bytes.byteOffset, n).toString('latin1');
  const endAt = text.search(/(^|[\r\n])end_header(\r\n|\r|\n)/);
  if (!text.startsWith('ply') || endAt < 0) throw new Error('no PLY header (ply ... end_header)');
  const lines = text.slice(0, endAt).split(/\r\n|\r|\n/).map((l) => l.trim().split(/\s+/));
  let element = null;
  let vertexCount = null;
  const props = [];
  for (const l of lines) {
    if (l[0] === 'format') {
      if (l[1] !== 'binary_little_endian' && l[1] !== 'ascii' && l[1] !== 'binary_big_endian') {
        throw new Error(`unknown PLY format ${l[1]}`);
      }
    } else if (l[0] === 'element') {
      element = l[1];
      if (element === 'vertex') vertexCount = Number(l[2]);
    } else if (l[0] === 'property' && element === 'vertex') {
      props.push(l[1] === 'list' ? { type: 'list', name: l[4] } : { type: l[1], name: l[2] });
    }
  }
  if (vertexCount === null) throw new Error('no "element vertex" in the PLY header');
  return { vertexCount, props };
}

const PLY_STANDARD = new Set(['x', 'y', 'z', 'nx', 'ny', 'nz', 'red', 'green', 'blue']);

function readPly(path) {
  const reader = `three@${packageVersion('three')} PLYLoader`;
  try {
    const bytes = readBytes(path);
    const { vertexCount, props } = plyHeaderProperties(bytes);
    const custom = props.filter((p) => p.type !== 'list' && !PLY_STANDARD.has(p.name));
    const loader = new PLYLoader();
    loader.setCustomPropertyNameMapping(Object.fromEntries(custom.map((p) => [p.name, [p.name]])));
    // PLYLoader turns 8-bit colours from sRGB to linear unless colour management
    // is off; off, the colour attribute holds the file's bytes.
    ColorManagement.enabled = false;
    const geometry = loader.parse(bytes.buffer);
    const attrs = geometry.attributes;
    if (!attrs.position) throw new Error('PLYLoader found no x y z vertex positions');
    const count = attrs.position.count;
    if (count !== vertexCount) {
      throw new Error(`PLYLoader decoded ${count} vertices, the header declares ${vertexCount}`);
    }
    const attributes = Object.entries(attrs).map(([name, a]) => ({
      name, item_size: a.itemSize, array: a.array.constructor.name, count: a.count,
    }));
    for (const a of attributes) {
      if (a.count !== count) throw new Error(`attribute ${a.name} has ${a.count} of ${count} values`);
    }
    const raw = (a, i, k = 0) => a.array[i * a.itemSize + k];
    const points = [];
    for (let i = 0; i < Math.min(count, MAX_POINTS); i++) {
      const p = { x: raw(attrs.position, i, 0), y: raw(attrs.position, i, 1), z: raw(attrs.position, i, 2) };
      for (const [name, a] of Object.entries(attrs)) {
        if (name === 'position') continue;
        if (name === 'normal') p.normal = [raw(a, i, 0), raw(a, i, 1), raw(a, i, 2)];
        else if (name === 'color') [p.red, p.green, p.blue] = [raw(a, i, 0), raw(a, i, 1), raw(a, i, 2)];
        else if (a.itemSize === 1) p[name] = raw(a, i);
        else p[name] = Array.from(a.array.subarray(i * a.itemSize, (i + 1) * a.itemSize));
      }
      points.push(p);
    }
    return {
      reader,
      count,
      declared_properties: props.map((p) => p.name),
      attributes,
      points,
    };
  } catch (e) {
    throw new DecodeError(`${reader} cannot decode PLY file ${path}: ${e.message}`);
  }
}

async function main(argv) {
  if (argv.length < 1 || argv.length > 2 || argv.some((a) => a.startsWith('-'))) {
    process.stderr.write('usage: node read_scan.mjs scan.las [scan.ply]\n');
    return 1;
  }
  const out = { las: await readLas(argv[0]) };
  if (argv[1]) out.ply = readPly(argv[1]);
  process.stdout.write(`${JSON.stringify(out)}\n`);
  return 0;
}

main(process.argv.slice(2)).then(
  (code) => { process.exitCode = code; },
  (e) => {
    process.stderr.write(`read_scan: ${e instanceof DecodeError ? e.message : e.stack}\n`);
    process.exitCode = 2;
  },
);
