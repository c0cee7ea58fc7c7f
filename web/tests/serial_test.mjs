// Browser tests of the page's Web Serial path (web/src/serial.js -> web/src/serial_glue.cpp,
// the native line decoder) in Debian's chromium, headless, through playwright-core.
// Headless chromium has no serial device, so navigator.serial is replaced, before the page
// loads, by a STAND-IN for the browser's port: its requestPort() resolves to an object with
// open(), readable (a ReadableStream delivering the bytes below in chunks of seeded sizes,
// with a pause), close() and getInfo(), and it fires the "disconnect" event at the end (an
// unplugged board). The bytes are those a board running a MotionCal sketch sends: Raw: lines
// of a simulated tumble, mixed with a banner, garbage, a line cut across chunks and broken
// lines, so the counts are known by construction; the last sample is checked against
// MotionCal's scaling worked out here.
//
// The live run (test live): the stand-in delivers tests/live/simulate.py's board, the same
// bytes the pseudo-terminal test plays (a rest, then a tumble with a known hard and soft iron,
// at 100 lines a second, with broken lines, a cut line and a 1 s pause), and takes what the
// page writes to it; the lab's live run is read through magconeState().live: its phase, the
// lines skipped by reason, the hard iron against the truth, the observability, and the
// calibration packet the live panel's "Send to the device" button wrote, checked with the
// sketches' CRC-16 here.
//
// usage: node serial_test.mjs WEB_DIR ARTIFACT_DIR TEST
//   TEST: stand_in | touch | no_serial | insecure | live | all
// NODE_PATH must hold playwright-core (scripts/deps installs it into build/_deps/npm).
import { createRequire } from "node:module";
import http from "node:http";
import fs from "node:fs";
import path from "node:path";
import { execFileSync } from "node:child_process";
import { fileURLToPath } from "node:url";

const require = createRequire(import.meta.url);
let chromium;
try {
  ({ chromium } = require("playwright-core"));
} catch (e) {
  console.error("serial_test: playwright-core not found (NODE_PATH=" + (process.env.NODE_PATH || "") + "); run scripts/deps");
  process.exit(2);
}
const [webDir, artifactDir, only = "all"] = process.argv.slice(2);
for (const f of ["index.html", "magcone.js", "magcone.wasm", "serial.js"]) {
  if (!webDir || !fs.existsSync(path.join(webDir, f))) {
    console.error(`serial_test: ${path.join(webDir || "?", f)} is missing: build the web app (cmake --build --preset wasm)`);
    process.exit(2);
  }
}
fs.mkdirSync(artifactDir, { recursive: true });

const CHROMIUM_FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--enable-unsafe-swiftshader", "--disable-quic",
                        "--no-first-run", "--disable-background-networking", "--disable-component-update", "--disable-sync"];
const MIME = { ".html": "text/html; charset=utf-8", ".js": "text/javascript", ".wasm": "application/wasm",
               ".data": "application/octet-stream" };
function serve(webRoot) {
  const dir = path.resolve(webRoot);
  const server = http.createServer((req, res) => {
    const rel = decodeURIComponent(new URL(req.url, "http://x").pathname).replace(/^\/+/, "") || "index.html";
    const file = path.join(dir, path.normalize(rel));
    if (!file.startsWith(dir + path.sep) || !fs.existsSync(file) || fs.statSync(file).isDirectory()) {
      res.writeHead(404);
      res.end("not found");
      return;
    }
    res.writeHead(200, { "Content-Type": MIME[path.extname(file)] || "application/octet-stream" });
    fs.createReadStream(file).pipe(res);
  });
  return new Promise((resolve) => server.listen(0, "127.0.0.1", () => resolve({
    url: `http://127.0.0.1:${server.address().port}/`, close: () => new Promise((r) => server.close(r)) })));
}

class Failure extends Error {}
function check(cond, what) {
  if (!cond) throw new Failure(what);
  console.log("  ok " + what);
}
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

// --- the bytes a board sends ---------------------------------------------------------------
// A tumble's Raw: counts (accelerometer 8192 per g, gyro 16 per deg/s, magnetometer 10 per
// uT, the board's axes z up), and the lines between them.
function rawCounts(k) {
  const t = k * 0.01;
  const a = [0.3 * Math.sin(t), -0.2 * Math.cos(0.7 * t), Math.sqrt(1 - 0.09 - 0.04)];  // g
  const w = [40 * Math.sin(0.9 * t), 30 * Math.cos(0.6 * t), 25];                       // deg/s
  const m = [20 + 25 * Math.cos(0.5 * t), -15 + 25 * Math.sin(0.5 * t), -40];           // uT
  return [...a.map((c) => Math.round(c * 8192)), ...w.map((c) => Math.round(c * 16)), ...m.map((c) => Math.round(c * 10))];
}
const GOOD = 400;
function boardBytes() {
  const lines = ["NXPMotionSense CalibrateSensors"];                 // text
  const broken = ["Raw:1,2,3", "Raw:0,0,8192,0,0,0,nan,0,0", "Raw:0,0,40000,0,0,0,200,0,-400", "Raw:0,0,8192,0,0,0,2.5,0,-400"];
  for (let k = 0; k < GOOD; ++k) {
    lines.push("Raw:" + rawCounts(k).join(","));
    if (k % 100 === 50) lines.push(...broken);
  }
  const text = lines.join("\r\n") + "\r\n";
  const enc = new TextEncoder().encode(text);
  const garbage = new Uint8Array([0x00, 0xfe, 0xff, 0x40, 0x7f, 0x0d, 0x0a]);  // one garbled line
  const cut = text.indexOf("\r\n", 1000) + 2;                                // between two lines
  const tail = new TextEncoder().encode("Raw:0,0,8");                          // cut by the unplug
  const all = new Uint8Array(enc.length + garbage.length + tail.length);
  all.set(enc.subarray(0, cut), 0);
  all.set(garbage, cut);
  all.set(enc.subarray(cut), cut + garbage.length);
  all.set(tail, enc.length + garbage.length);
  return all;
}
// Counts by construction: 4 broken lines of each kind per 400, the garbled one, the last.
const EXPECTED = { samples: GOOD, text_lines: 1, skipped: { field_count: 4, not_finite: 4, out_of_range: 4, unparsable: 4,
                   garbled: 1, incomplete: 1, too_long: 0, time_order: 0 } };

// The stand-in for navigator.serial, installed before the page's scripts run. It is given the
// bytes and delivers them at the pace of a sketch printing 100 lines a second (4000 bytes/s
// by the wall clock, however often the page gets to read), in chunks of 1 to 97 bytes (a
// seeded generator), with a 2 s pause in the middle; at the end it fires "disconnect" and
// errors the stream as a lost device does ("NetworkError").
function standIn({ bytes, bytesPerMs = 4, pauseAt = null, pauseMs = 2000, lineEnds = null, msPerLine = 10 }) {
  const data = Uint8Array.from(bytes);
  let seed = 12345;
  const next = () => (seed = (seed * 1103515245 + 12345) % 2147483648);
  const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
  const BYTES_PER_MS = bytesPerMs, PAUSE_MS = pauseMs, EXACT_PAUSE = pauseAt !== null;
  const PAUSE_AT = EXACT_PAUSE ? pauseAt : data.length / 2;
  class StandInPort extends EventTarget {
    constructor() { super(); this.readable = null; this.opened = false; }
    getInfo() { return { usbVendorId: 0x16c0, usbProductId: 0x0483 }; }  // PJRC Teensy's ids
    async open(options) {
      this.baudRate = options.baudRate;
      this.opened = true;
      let at = 0, start = null, pauseAt = null;
      // By lines: the line after the pause point is the first the board prints after it.
      const pauseLine = lineEnds === null ? -1 : lineEnds.findIndex((e) => (EXACT_PAUSE ? e > PAUSE_AT : e > data.length / 2));
      this.readable = new ReadableStream({
        pull: async (controller) => {
          for (;;) {  // a pull must enqueue, or the stream asks no more
            await sleep(5);
            const now = performance.now();
            if (start === null) start = now;
            if (at >= data.length) {
              await sleep(50);
              navigator.serial.dispatchEvent(Object.assign(new Event("disconnect"), { port: this }));
              this.dispatchEvent(new Event("disconnect"));
              controller.error(new DOMException("The device has been lost.", "NetworkError"));
              return;
            }
            // What the board has printed by now, by its own clock however late the page
            // reads (a late read gets the backlog at once, never a byte not yet printed).
            let due;
            if (lineEnds === null) {
              if (pauseAt === null && (EXACT_PAUSE ? at >= PAUSE_AT : at > PAUSE_AT)) pauseAt = now;
              if (pauseAt !== null && now < pauseAt + PAUSE_MS) continue;
              due = (now - start - (pauseAt !== null ? PAUSE_MS : 0)) * BYTES_PER_MS;
              if (EXACT_PAUSE && pauseAt === null) due = Math.min(due, PAUSE_AT);  // the pause between lines
            } else {
              // A board prints sample line k at k x msPerLine whatever its length (the lines
              // between samples with the next one), the lines after the pause PAUSE_MS later.
              const elapsed = now - start;
              let k = Math.floor(elapsed / msPerLine);
              if (pauseLine >= 0 && k >= pauseLine) k = Math.max(pauseLine - 1, Math.floor((elapsed - PAUSE_MS) / msPerLine));
              due = k < lineEnds.length ? lineEnds[k] : data.length;
            }
            if (at >= due) continue;  // nothing new printed: wait
            while (at < due) {
              const n = Math.min(1 + (next() % 97), due - at);
              controller.enqueue(data.slice(at, at + n));
              at += n;
            }
            return;
          }
        },
      });
    }
    async close() { this.opened = false; }
    // What the page writes to the device (the calibration packet).
    get writable() {
      if (!this.opened) return null;
      if (!this.writableStream) {
        this.written = [];
        this.writableStream = new WritableStream({ write: (chunk) => { this.written.push(...chunk); } });
      }
      return this.writableStream;
    }
  }
  const serial = new EventTarget();
  serial.requestPort = async () => { serial.port = new StandInPort(); return serial.port; };
  serial.getPorts = async () => (serial.port ? [serial.port] : []);
  Object.defineProperty(navigator, "serial", { value: serial, configurable: true });
  window.serialStandIn = serial;
}

const openContexts = [];
async function open(browser, url, { init, arg, viewport = { width: 1280, height: 720 }, touch = false, hash = "" } = {}) {
  const context = await browser.newContext({ viewport, hasTouch: touch, isMobile: touch, deviceScaleFactor: touch ? 2 : 1 });
  openContexts.push(context);
  const page = await context.newPage();
  const errors = [];
  page.on("pageerror", (e) => errors.push("page error: " + e.message));
  page.on("console", (m) => { if (m.type() === "error") errors.push(m.text()); });
  if (init) await page.addInitScript(init, arg);
  await page.goto(url + hash);
  await page.waitForFunction(() => window.magconeTiming && window.magconeTiming.firstFrameMs !== null, null, { timeout: 60000 });
  await page.waitForFunction(() => document.getElementById("serial-connect") && document.getElementById("serial-connect").textContent);
  return { page, errors };
}
const serialState = (page) => page.evaluate(() => window.magconeSerialState());
const label = (page) => page.evaluate(() => document.getElementById("serial-connect").textContent);
async function until(page, pred, what, ms = 30000) {
  const t0 = Date.now();
  for (;;) {
    const s = await serialState(page);
    if (pred(s)) return s;
    if (Date.now() - t0 > ms) throw new Failure(`timed out waiting for ${what}: ${JSON.stringify(s)}`);
    await sleep(100);
  }
}

// The app's widgets by label (it reports their rectangles in canvas pixels), as
// web/tests/browser_test.mjs clicks them: scrolled into the controls panel, then pressed and
// released a frame apart (ImGui 1.86 reads the mouse once per frame).
const appState = (page) => page.evaluate(() => Module.magconeState());
async function frames(page, n = 2) {
  const f0 = (await appState(page)).frames;
  const t0 = Date.now();
  while ((await appState(page)).frames < f0 + n) {
    if (Date.now() - t0 > 10000) throw new Failure(`${n} frames did not pass`);
    await sleep(20);
  }
}
async function cssRect(page, name) {
  const r = (await appState(page)).items[name];
  if (!r) throw new Failure(`the app reports no widget "${name}"`);
  const k = await page.evaluate(() => document.getElementById("canvas").width / document.getElementById("canvas").clientWidth);
  return { y0: r[1] / k, y1: r[3] / k, cx: (r[0] + r[2]) / 2 / k, cy: (r[1] + r[3]) / 2 / k };
}
async function clickWidget(page, name) {
  const vh = page.viewportSize().height;
  for (let i = 0; i < 60; ++i) {
    const r = await cssRect(page, name);
    const items = (await appState(page)).items;
    const p = items["settings panel"] ? await cssRect(page, "settings panel") : null;
    const lo = Math.max(40, p ? p.y0 - 1 : 0), hi = Math.min(vh - 30, p ? p.y1 + 1 : vh);
    if (r.y0 > lo && r.y1 < hi) {
      await page.mouse.move(r.cx, r.cy);
      await frames(page);
      await page.mouse.down();
      await frames(page);
      await page.mouse.up();
      await frames(page);
      return;
    }
    await page.mouse.move(120, vh / 2);
    const way = r.y1 >= hi ? r.y1 - hi : lo - r.y0;
    await page.mouse.wheel(0, (r.y1 >= hi ? 1 : -1) * Math.min(1200, Math.max(120, way)));
    await frames(page);
  }
  throw new Failure(`could not scroll "${name}" into view`);
}

async function runStandIn(browser, url, { touch }) {
  const viewport = touch ? { width: 390, height: 844 } : { width: 1280, height: 720 };
  const { page, errors } = await open(browser, url, { init: standIn, arg: { bytes: Array.from(boardBytes()) }, viewport, touch });
  check((await label(page)) === "Connect a device", `the button offers to connect: "${await label(page)}"`);
  const box = await page.locator("#serial-connect").boundingBox();
  check(box.width >= 32 && box.height >= 32, `the button is large enough for a finger (${box.width.toFixed(0)}x${box.height.toFixed(0)} px)`);
  if (touch) await page.touchscreen.tap(box.x + box.width / 2, box.y + box.height / 2);
  else await page.click("#serial-connect");
  await until(page, (s) => s.state === "open" && s.samples > 50, "samples from the stand-in port");
  const during = await label(page);
  check(/^Device: \d+ samples, \d+ lines skipped\. Disconnect$/.test(during), `while reading, the button counts: "${during}"`);
  await page.screenshot({ path: path.join(artifactDir, `serial-${touch ? "phone" : "desktop"}-reading.png`) });
  const s = await until(page, (x) => x.state === "ended", "the unplug");
  check(await page.evaluate(() => window.serialStandIn.port.baudRate) === 115200, "the port was opened at 115200 baud");
  check(s.samples === EXPECTED.samples, `${s.samples} samples (${EXPECTED.samples} good lines sent)`);
  const reasons = Object.keys(EXPECTED.skipped);
  check(Object.keys(s.stats.skipped).length === reasons.length && reasons.every((r) => s.stats.skipped[r] === EXPECTED.skipped[r]),
        `skipped by reason ${JSON.stringify(s.stats.skipped)}`);
  check(s.stats.text_lines === EXPECTED.text_lines, `text lines ${s.stats.text_lines}`);
  // The page stamps each sample when it reads it: the pause is a gap of about its length (a
  // page too busy to read for over 0.5 s would add one of its own).
  check(s.stats.gaps >= 1 && s.stats.gaps <= 3, `the 2 s pause is a gap (${s.stats.gaps} gaps)`);
  check(s.largest_step_s > 1.5 && s.largest_step_s < 4.0, `the largest step between stamps is the pause's (${s.largest_step_s.toFixed(2)} s)`);
  // The last sample: MotionCal's scaling of its counts, then the board's z-up axes to FRD.
  const c = rawCounts(GOOD - 1);
  const g = 9.80665, rad = Math.PI / 180;
  const want = { accel: [c[0] / 8192 * g, -c[1] / 8192 * g, -c[2] / 8192 * g], gyro: [c[3] / 16 * rad, -c[4] / 16 * rad, -c[5] / 16 * rad],
                 mag: [c[6] * 0.1, -c[7] * 0.1, -c[8] * 0.1] };
  const worst = Math.max(...[0, 1, 2].map((i) => Math.max(Math.abs(s.last.accel_body_m_s2[i] - want.accel[i]),
    Math.abs(s.last.gyro_body_rad_s[i] - want.gyro[i]), Math.abs(s.last.mag_body_uT[i] - want.mag[i]))));
  check(worst < 1e-9, `the last sample is MotionCal's scaling in FRD (worst difference ${worst.toExponential(2)})`);
  const after = await label(page);
  check(after === `Device ended (the device was unplugged) after ${GOOD} samples. Connect a device`, `after the unplug: "${after}"`);
  check(errors.length === 0, `no page errors (${errors.join("; ")})`);
  if (!touch) {
    // The button in the UI's language: Ukrainian through the page's #lang=uk.
    await page.evaluate(() => { location.hash = "lang=uk"; });
    await page.waitForFunction(() => /Пристрій/.test(document.getElementById("serial-connect").textContent), null, { timeout: 10000 });
    check(/^Пристрій завершив \(пристрій від’єднали від USB\) після відліків: 400\. Під’єднати пристрій$/.test(await label(page)),
          `in Ukrainian: "${await label(page)}"`);
  }
  await page.screenshot({ path: path.join(artifactDir, `serial-${touch ? "phone" : "desktop"}-ended.png`) });
}


// The sketches' receiveCalibration(): signature, CRC-16 over all 68 bytes 0, the floats.
function receiveCalibration(bytes) {
  if (bytes.length !== 68) throw new Failure(`the packet has ${bytes.length} bytes, not 68`);
  if (bytes[0] !== 117 || bytes[1] !== 84) throw new Failure(`the packet's signature is ${bytes[0]}, ${bytes[1]}`);
  let crc = 0xffff;
  for (const b of bytes) {
    crc ^= b;
    for (let i = 0; i < 8; ++i) crc = crc & 1 ? (crc >>> 1) ^ 0xa001 : crc >>> 1;
  }
  if (crc !== 0) throw new Failure(`CRC-16 check failed: ${crc.toString(16)}`);
  const v = new DataView(Uint8Array.from(bytes).buffer);
  const f = (i) => v.getFloat32(2 + 4 * i, true);
  return { offsets: [0, 1, 2, 3, 4, 5].map(f), hard: [f(6), f(7), f(8)], field: f(9),
           soft: [f(10), f(13), f(14), f(13), f(11), f(15), f(14), f(15), f(12)] };
}

const repoRoot = path.resolve(path.dirname(fileURLToPath(import.meta.url)), "..", "..");
async function runLive(browser, url) {
  const specPath = path.join(artifactDir, "live-stream.json");
  execFileSync("python3", [path.join(repoRoot, "tests", "live", "simulate.py"), "live-stream", "21", specPath]);
  const spec = JSON.parse(fs.readFileSync(specPath, "utf8"));
  const bytes = Buffer.from(spec.bytes, "base64");
  // 100 sample lines a second by the wall clock, as the board prints them: line k complete at
  // k x 10 ms (a pace in bytes would make a line's period follow its length, that is its
  // readings, and the stamps' errors with it).
  const { page, errors } = await open(browser, url, {
    init: standIn, arg: { bytes: Array.from(bytes), pauseAt: spec.pause_at_byte, pauseMs: spec.pause_ms,
                          lineEnds: spec.sample_line_ends, msPerLine: 10 } });
  await page.click("#serial-connect");
  const state = () => page.evaluate(() => Module.magconeState());
  async function waitFor(pred, what, ms = 60000) {
    const t0 = Date.now();
    for (;;) {
      const s = await state();
      if (pred(s)) return s;
      if (Date.now() - t0 > ms) throw new Failure(`timed out waiting for ${what}: ${JSON.stringify(s.live || {}).slice(0, 600)}`);
      await sleep(200);
    }
  }
  // A MotionCal sketch prints raw counts, whose soft iron no calibration has removed: while
  // the board rests, the user ticks the live panel's "learn the soft iron" (the page starts
  // with the unknown device's profile, which cannot know that).
  let s = await waitFor((x) => x.live && x.live.live.phase === "waiting", "the live run to wait for the rest");
  await clickWidget(page, "learn the soft iron");
  s = await waitFor((x) => x.live && x.live.live.phase === "running", "the live run to start after the rest");
  check(s.live.summary.soft_iron_learnt === false, "the soft iron is not learnt while T and dT are unknown");
  check(s.replaying, "the lab shows the live run in its panels");
  check(s.live.summary.gyro_bias.rest_period_found, `the gyro bias from the rest (${s.live.summary.gyro_bias.rest_from_s.toFixed(2)}-${s.live.summary.gyro_bias.rest_to_s.toFixed(2)} s)`);
  s = await waitFor((x) => x.live.live.calibration_verdict.resolved, "the split to be resolved");
  check(s.live.summary.soft_iron_learnt, `the filter learns the soft iron (W's diagonal ${s.live.summary.soft_iron_W.map((r, i) => r[i].toFixed(3))})`);
  check(s.live.summary.observability.rank === 6, `rank ${s.live.summary.observability.rank} when resolved: ${s.live.live.calibration_verdict.text}`);
  await page.screenshot({ path: path.join(artifactDir, "serial-live-resolved.png") });
  const rect = s.items["Send to the device"];
  check(rect, "the live panel's Send to the device button is drawn");
  const k = await page.evaluate(() => { const c = document.getElementById("canvas"); return c.width / c.clientWidth; });
  await page.mouse.click((rect[0] + rect[2]) / 2 / k, (rect[1] + rect[3]) / 2 / k);
  const written = await (async () => {
    const t0 = Date.now();
    for (;;) {
      const w = await page.evaluate(() => Array.from(window.serialStandIn.port.written || []));
      if (w.length >= 68) return w;
      if (Date.now() - t0 > 10000) throw new Failure(`the page wrote ${w.length} bytes to the port, not the 68 of the packet`);
      await sleep(100);
    }
  })();
  const got = receiveCalibration(written);
  check(true, "the packet the page wrote has the sketches' signature and a valid CRC-16");
  s = await state();
  const sent = s.live.live.calibration_sent;
  check(sent && [0, 1, 2].every((i) => Math.abs(sent.hard_iron_sensor_uT[i] - got.hard[i]) < 1e-4),
        `it carries the run's hard iron in the board's axes [${got.hard.map((v) => v.toFixed(2))}]`);
  const dist = (a, b) => Math.hypot(...a.map((v, i) => v - b[i]));
  // Sent as soon as the verdict holds (every axis's 3-sigma within 1 uT): each axis of the
  // packet is within the 3-sigma the filter stated for it then (the trust signal holds); the
  // end's estimate is held to 0.5 uT below.
  const sent3 = sent.calibration.hard_iron_3sigma_body_uT;
  const axisErr = got.hard.map((v, i) => Math.abs(v - spec.hard_iron_sensor_uT[i]));
  check(axisErr.every((e, i) => e <= sent3[i]),
        `each axis within its 3-sigma when sent: error [${axisErr.map((e) => e.toFixed(2))}] uT, 3-sigma [${sent3.map((e) => e.toFixed(2))}] uT (${dist(got.hard, spec.hard_iron_sensor_uT).toFixed(3)} uT in all)`);
  s = await waitFor((x) => x.live.live.phase === "ended", "the unplug");
  const live = s.live.live, sum = s.live.summary;
  check(live.ended_by_device && /unplugged/.test(live.ended), `the run ends with the device: "${live.ended}"`);
  check(live.lines.samples === spec.sample_lines, `${live.lines.samples} samples (${spec.sample_lines} lines sent)`);
  const want = Object.assign(Object.fromEntries(Object.keys(live.lines.skipped).map((r) => [r, 0])), spec.skipped);
  check(JSON.stringify(live.lines.skipped) === JSON.stringify(want), `lines skipped by reason ${JSON.stringify(live.lines.skipped)}`);
  check(live.lines.text_lines === spec.text_lines && live.lines.gaps >= 1, `text lines ${live.lines.text_lines}, gaps ${live.lines.gaps}`);
  const err = dist(sum.hard_iron_est_uT, spec.hard_iron_body_uT);
  check(err < 0.5, `the hard iron [${sum.hard_iron_est_uT.map((v) => v.toFixed(2))}] uT is within 0.5 uT of the truth (${err.toFixed(3)} uT)`);
  check(sum.dominant_case === "changing_axis", `the run reads ${sum.dominant_case}`);
  check(sum.imu_samples === live.recorded_samples, `the run stepped every sample it recorded (${sum.imu_samples})`);
  await page.screenshot({ path: path.join(artifactDir, "serial-live-ended.png") });
  check(errors.length === 0, `no page errors (${errors.join("; ")})`);
}

const tests = {
  async stand_in(browser, url) { await runStandIn(browser, url, { touch: false }); },
  async touch(browser, url) { await runStandIn(browser, url, { touch: true }); },
  async live(browser, url) { await runLive(browser, url); },
  async no_serial(browser, url) {
    // A browser without Web Serial (Firefox, Safari, a phone): the button is disabled and says why.
    const { page } = await open(browser, url, { init: () => { delete Navigator.prototype.serial; } });
    const text = await label(page);
    check(!(await page.evaluate(() => "serial" in navigator)), "the page sees no navigator.serial");
    check(text === "No device connection: this browser has no Web Serial (Chrome or Edge on a computer has it)", `the button says why: "${text}"`);
    check(await page.locator("#serial-connect").isDisabled(), "and is disabled");
    check((await serialState(page)).state === "unsupported", "the app knows");
    await sleep(700);  // the button settles in the 3D view's corner
    await page.screenshot({ path: path.join(artifactDir, "serial-no-web-serial.png") });
  },
  async insecure(browser, url) {
    // Served over plain http from another host, a page is no secure context and Web Serial is
    // off; a stand-in says so here (127.0.0.1 is a secure context).
    const { page } = await open(browser, url, { init: () => { Object.defineProperty(window, "isSecureContext", { value: false }); } });
    const text = await label(page);
    check(text === "No device connection: Web Serial needs https or localhost", `the button says why: "${text}"`);
    check(await page.locator("#serial-connect").isDisabled(), "and is disabled");
  },
};

const browser = await chromium.launch({ executablePath: "/usr/bin/chromium", args: CHROMIUM_FLAGS });
const server = await serve(webDir);
const names = only === "all" ? Object.keys(tests) : [only];
let failed = 0;
for (const name of names) {
  if (!tests[name]) {
    console.error(`serial_test: unknown test "${name}" (tests: ${Object.keys(tests).join(", ")})`);
    failed = 1;
    break;
  }
  const t0 = Date.now();
  try {
    await tests[name](browser, server.url);
    console.log(`PASS ${name} (${((Date.now() - t0) / 1000).toFixed(1)} s)`);
  } catch (e) {
    failed = 1;
    console.error(`FAIL ${name}: ${e instanceof Failure ? e.message : e.stack}`);
  }
  for (const c of openContexts.splice(0)) await c.close().catch(() => {});
}
await browser.close();
await server.close();
process.exit(failed);
