#!/usr/bin/env node
// Oracle test of the core's WMM2025 (ctest: wmm.oracle_magvar). The same points go through
// magcone-wmm-dump (the core) and through the npm package magvar 2.2.0, an independent
// JavaScript WMM2025; declination, inclination and total intensity (and X, Y, Z) are compared.
//
//   node tests/wmm/compare.js DUMP_EXE [--node-modules DIR] [--cof FILE] [--points N]
//
// DIR defaults to build/_deps/npm/node_modules (scripts/deps installs magvar 2.2.0 and
// geomagnetism 0.2.0 there), FILE to assets/wmm/WMM2025.COF. Exit 0 when every difference is
// within tolerance, 1 otherwise (or when something is missing), 2 on a bad command line.
//
// magvar's public functions round D and I to 0.01 deg and X, Y, Z, H, F to 0.1 nT, so against
// them the differences can reach half a step and no more: the tolerances are 0.005 deg and
// 0.05 nT (plus 1e-6 for our own round-off). To see how close the two really are, magvar's
// own code is also loaded a second time with its rounding helper replaced by the identity
// (utils.roundToDecimalPlace, which magvar.js picks up when it loads): the same arithmetic,
// unrounded. Both evaluate the same double-precision series; they differ in one constant:
// magvar's polar semi-axis is 6356.7523142 km, while A (1 - f) with WGS-84's A and 1/f is
// 6356.752314245 km. That 45 um shift of the ellipsoid moves r at high latitudes, and with
// dF/dr ~ 3F/r ~ 26 nT/km it accounts for differences up to ~1.5e-6 nT and a few 1e-9 deg
// (with magvar's semi-axis put into the core for a trial, the differences fell to 1e-10 nT and
// 2e-13 deg: round-off). The full-precision tolerances, 1e-7 deg and 1e-5 nT, keep a margin
// of about 7 over that and are 1e5 times tighter than any real fault (a wrong coefficient,
// sign or pole treatment shows as whole nT and 0.01 deg).
'use strict';
const fs = require('fs');
const path = require('path');
const { spawnSync } = require('child_process');

function fail(msg) {
  console.error(`wmm.oracle_magvar: ${msg}`);
  process.exit(1);
}

// ---- command line ---------------------------------------------------------------------
const argv = process.argv.slice(2);
let dumpExe = null;
let nodeModules = path.resolve(__dirname, '..', '..', 'build', '_deps', 'npm', 'node_modules');
let cofPath = path.resolve(__dirname, '..', '..', 'assets', 'wmm', 'WMM2025.COF');
let randomPoints = 1000;
for (let i = 0; i < argv.length; i++) {
  const a = argv[i];
  if (a === '--node-modules' && i + 1 < argv.length) nodeModules = path.resolve(argv[++i]);
  else if (a === '--cof' && i + 1 < argv.length) cofPath = path.resolve(argv[++i]);
  else if (a === '--points' && i + 1 < argv.length) randomPoints = Number(argv[++i]);
  else if (!a.startsWith('--') && dumpExe === null) dumpExe = path.resolve(a);
  else {
    console.error(`compare.js: unexpected argument "${a}"`);
    process.exit(2);
  }
}
if (dumpExe === null || !(randomPoints >= 0)) {
  console.error('usage: compare.js DUMP_EXE [--node-modules DIR] [--cof FILE] [--points N]');
  process.exit(2);
}

// ---- the oracle packages --------------------------------------------------------------
function packageVersion(name) {
  const file = path.join(nodeModules, name, 'package.json');
  if (!fs.existsSync(file)) return null;
  return JSON.parse(fs.readFileSync(file, 'utf8')).version;
}
for (const [name, version] of [['magvar', '2.2.0'], ['geomagnetism', '0.2.0']]) {
  const found = packageVersion(name);
  if (found !== version) {
    fail(`${name} ${version} is not installed in ${nodeModules}` +
         (found ? ` (found ${found})` : '') + ': run scripts/deps');
  }
}
const magvarDir = path.join(nodeModules, 'magvar');
const magvarMain = require.resolve(magvarDir);
const magvarRounded = require(magvarMain);
// A second instance of the same code without its output rounding (see the top comment).
const magvarUtils = require(path.join(magvarDir, 'src', 'utils.js'));
const originalRound = magvarUtils.roundToDecimalPlace;
magvarUtils.roundToDecimalPlace = (value) => value;
delete require.cache[magvarMain];
const magvarFull = require(magvarMain);
magvarUtils.roundToDecimalPlace = originalRound;

// ---- 1. the coefficient file against both packages ------------------------------------
function readCof(file) {
  if (!fs.existsSync(file)) fail(`${file} not found`);
  const lines = fs.readFileSync(file, 'utf8').split('\n');
  const rows = [];
  for (let i = 1; i < lines.length; i++) {
    if (/^9+$/.test(lines[i].trim())) break;
    const f = lines[i].trim().split(/\s+/).map(Number);
    if (f.length !== 6 || f.some((v) => !Number.isFinite(v))) fail(`${file}:${i + 1}: bad line "${lines[i]}"`);
    rows.push({ n: f[0], m: f[1], g: f[2], h: f[3], dg: f[4], dh: f[5] });
  }
  return { header: lines[0], rows };
}
const cof = readCof(cofPath);
const magvarCof = require(path.join(magvarDir, 'src', 'WMMCOF2025.js'));
const geomagJson = require(path.join(nodeModules, 'geomagnetism', 'data', 'wmm-2025.json'));
if (cof.rows.length !== 90) fail(`${cofPath}: ${cof.rows.length} coefficient lines, expected 90`);
let coefficientMismatches = 0;
for (const r of cof.rows) {
  const i = (r.n * (r.n + 1)) / 2 + r.m; // geomagnetism's flat index
  const pairs = [
    ['magvar g', magvarCof.gnmWmm[r.n][r.m], r.g], ['magvar h', magvarCof.hnmWmm[r.n][r.m], r.h],
    ['magvar dg', magvarCof.gtnmWmm[r.n][r.m], r.dg], ['magvar dh', magvarCof.htnmWmm[r.n][r.m], r.dh],
    ['geomagnetism g', geomagJson.main_field_coeff_g[i], r.g], ['geomagnetism h', geomagJson.main_field_coeff_h[i], r.h],
    ['geomagnetism dg', geomagJson.secular_var_coeff_g[i], r.dg], ['geomagnetism dh', geomagJson.secular_var_coeff_h[i], r.dh],
  ];
  for (const [what, theirs, ours] of pairs) {
    if (theirs !== ours) { // -0 and 0 compare equal: the same coefficient
      console.error(`coefficient n=${r.n} m=${r.m}: ${what} ${theirs}, ${path.basename(cofPath)} ${ours}`);
      coefficientMismatches++;
    }
  }
}
if (coefficientMismatches > 0) fail(`${coefficientMismatches} coefficient values differ`);
if (magvarCof.MODEL_EPOCH !== 2025.0 || geomagJson.epoch !== 2025 || !/^\s*2025\.0\s+WMM-2025\s/.test(cof.header)) {
  fail(`epoch or header mismatch: "${cof.header}", magvar ${magvarCof.MODEL_EPOCH}, geomagnetism ${geomagJson.epoch}`);
}

// ---- 2. points: fixed-seed, spread over the globe ---------------------------------------
function mulberry32(seed) {
  let a = seed >>> 0;
  return () => {
    a = (a + 0x6d2b79f5) >>> 0;
    let t = a;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
}
const rand = mulberry32(20250101);
const uniform = (lo, hi) => lo + (hi - lo) * rand();
const randomAlt = () => uniform(0, 100000); // m
const randomYear = () => uniform(2025.0, 2029.99);
const points = [];
// The poles and their neighbourhood, on many meridians.
for (const lat of [90, -90, 89.9, -89.9, 89.99, -89.99, 89.999999, -89.999999]) {
  for (const lon of [-180, -135, -90, 0, 45, 135, 200, 270, 359.9]) points.push([lat, lon, randomAlt(), randomYear()]);
}
// A regular grid over the whole latitude and longitude range.
for (let lat = -90; lat <= 90; lat += 15) {
  for (let lon = -180; lon <= 360; lon += 45) points.push([lat, lon, randomAlt(), randomYear()]);
}
// Area-uniform random points (latitude from sin(lat) uniform), longitudes over [-180, 360].
for (let i = 0; i < randomPoints; i++) {
  points.push([(Math.asin(uniform(-1, 1)) * 180) / Math.PI, uniform(-180, 360), randomAlt(), randomYear()]);
}
// The edges of the domain: -1 km and 850 km, the first and last dates.
for (let i = 0; i < 20; i++) {
  const lat = (Math.asin(uniform(-1, 1)) * 180) / Math.PI, lon = uniform(-180, 360);
  points.push([lat, lon, i % 2 ? -1000 : 850000, i % 4 < 2 ? 2025.0 : 2029.99]);
}

// ---- 3. the core, once for all points ----------------------------------------------------
const input = points.map((p) => p.join(' ')).join('\n') + '\n';
const run = spawnSync(dumpExe, [], { input, encoding: 'utf8', maxBuffer: 64 << 20 });
if (run.error) fail(`cannot run ${dumpExe}: ${run.error.message}`);
if (run.status !== 0) fail(`${dumpExe} exited with ${run.status}: ${run.stderr}`);
const ours = run.stdout.trim().split('\n').map((l) => l.trim().split(/\s+/).map(Number));
if (ours.length !== points.length || ours.some((r) => r.length !== 6 || r.some((v) => !Number.isFinite(v)))) {
  fail(`${dumpExe} printed ${ours.length} valid lines for ${points.length} points`);
}

// ---- 4. magvar at the same points and the differences -------------------------------------
const wrap180 = (d) => d - 360 * Math.round(d / 360);
function stats(name, unit, tolerance, diffs) {
  let max = 0, at = -1, sum2 = 0;
  diffs.forEach((d, i) => {
    if (Math.abs(d) > max) { max = Math.abs(d); at = i; }
    sum2 += d * d;
  });
  return { name, unit, tolerance, max, rms: Math.sqrt(sum2 / diffs.length), at };
}
function compare(label, magvar, angleTol, intensityTol, withComponents) {
  const res = points.map(([lat, lon, alt, year]) => magvar.calculateMagneticField(year, lat, lon, alt / 1000));
  const rows = [
    stats('declination', 'deg', angleTol, res.map((r, i) => wrap180(ours[i][0] - r.declination))),
    stats('inclination', 'deg', angleTol, res.map((r, i) => ours[i][1] - r.inclination)),
    stats('intensity F', 'nT', intensityTol, res.map((r, i) => 1000 * ours[i][2] - r.f)),
  ];
  if (withComponents) {
    rows.push(stats('X (north)', 'nT', intensityTol, res.map((r, i) => 1000 * ours[i][3] - r.x)));
    rows.push(stats('Y (east)', 'nT', intensityTol, res.map((r, i) => 1000 * ours[i][4] - r.y)));
    rows.push(stats('Z (down)', 'nT', intensityTol, res.map((r, i) => 1000 * ours[i][5] - r.z)));
  }
  return { label, res, rows };
}
const rounded = compare('magvar 2.2.0 calculateMagneticField (its output rounded to 0.01 deg, 0.1 nT)',
                        magvarRounded, 0.005 + 1e-6, 0.05 + 1e-6, false);
const full = compare('magvar 2.2.0, the same code without its output rounding', magvarFull, 1e-7, 1e-5, true);

// The second instance must really be unrounded, or its tight comparison means nothing.
const unroundedShare = full.res.filter((r) => Math.abs(r.declination * 100 - Math.round(r.declination * 100)) > 1e-6)
  .length / points.length;
if (unroundedShare < 0.9) fail(`magvar's rounding could not be switched off (${unroundedShare})`);

const fmt = (v) => v.toExponential(2).padStart(10);
let failed = false;
console.log(`WMM2025: magcone core vs magvar 2.2.0 at ${points.length} points ` +
            '(lat -90..90 incl. the poles and +-89.9, lon -180..360, alt 0..100 km plus -1 and 850 km, 2025.0..2029.99)');
console.log(`coefficients: ${path.basename(cofPath)} = magvar src/WMMCOF2025.js = geomagnetism data/wmm-2025.json (360 values)`);
for (const c of [rounded, full]) {
  console.log(`\n${c.label}\n  ${'element'.padEnd(12)} ${'max |diff|'.padStart(10)} ${'RMS'.padStart(10)} ${'tolerance'.padStart(10)}`);
  for (const s of c.rows) {
    const bad = !(s.max <= s.tolerance);
    failed = failed || bad;
    const p = points[s.at] || [];
    console.log(`  ${s.name.padEnd(12)} ${fmt(s.max)} ${fmt(s.rms)} ${fmt(s.tolerance)} ${s.unit}` +
                `${bad ? '   FAIL' : ''}   (max at ${p.map((v) => +v.toFixed(6)).join(' ')})`);
  }
}
if (failed) fail('differences above tolerance');
console.log('\nwmm.oracle_magvar: all within tolerance');
