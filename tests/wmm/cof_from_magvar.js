#!/usr/bin/env node
// Writes NOAA's WMM.COF text layout of the WMM2025 coefficients carried by the npm package
// magvar 2.2.0 (src/WMMCOF2025.js) to stdout. assets/wmm/WMM2025.COF was made with it:
//   node tests/wmm/cof_from_magvar.js build/_deps/npm/node_modules > assets/wmm/WMM2025.COF
// Line layout as NOAA's file: "%3d%3d%10.1f%10.1f%11.1f%11.1f" = n m g h dg dh (nT, nT/yr).
'use strict';
const path = require('path');

const nodeModules = process.argv[2];
if (!nodeModules) {
  console.error('usage: cof_from_magvar.js NODE_MODULES_DIR');
  process.exit(2);
}
// An absolute file path: magvar's "exports" map does not list the coefficient module.
const cof = require(path.join(path.resolve(nodeModules), 'magvar', 'src', 'WMMCOF2025.js'));
const version = require(path.join(path.resolve(nodeModules), 'magvar', 'package.json')).version;
if (version !== '2.2.0') {
  console.error(`cof_from_magvar.js: expected magvar 2.2.0, found ${version}`);
  process.exit(1);
}

const kMaxDegree = 12;
// NOAA's release date of WMM2025; magvar does not carry it (geomagnetism's
// data/wmm-2025.json has start_date 2024-11-13, the same day).
const kHeader = '    2025.0            WMM-2025        11/13/2024';

// One decimal, as NOAA prints them; keeps the sign of a negative zero ("-0.0").
function fixed1(v, width) {
  if (Number(v.toFixed(1)) !== v) throw new Error(`coefficient ${v} has more than one decimal`);
  const s = (Object.is(v, -0) ? '-' : '') + v.toFixed(1);
  return s.padStart(width);
}

if (cof.MODEL_EPOCH !== 2025.0) throw new Error(`unexpected epoch ${cof.MODEL_EPOCH}`);
const lines = [kHeader];
for (let n = 1; n <= kMaxDegree; n++) {
  for (let m = 0; m <= n; m++) {
    lines.push(String(n).padStart(3) + String(m).padStart(3) +
               fixed1(cof.gnmWmm[n][m], 10) + fixed1(cof.hnmWmm[n][m], 10) +
               fixed1(cof.gtnmWmm[n][m], 11) + fixed1(cof.htnmWmm[n][m], 11));
  }
}
lines.push('9'.repeat(48), '9'.repeat(48));
process.stdout.write(lines.join('\n') + '\n');
