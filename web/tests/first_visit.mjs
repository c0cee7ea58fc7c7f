// A first visit to the page as scripts/serve serves it (web/tools/serve.py: gzip where the
// browser accepts it), in Debian's chromium through playwright-core: the bytes that cross
// the network (every response's headers and body as sent) and the time to the first frame.
//
// usage: node first_visit.mjs WEB_DIR MAX_BYTES
// Exits 1 when the page does not draw, a response fails, the module is not sent compressed,
// or more than MAX_BYTES are transferred; prints the figures either way. No time is
// asserted (scripts/figures reports it).
import { createRequire } from "node:module";
import { spawn } from "node:child_process";
import path from "node:path";
import { fileURLToPath } from "node:url";

const require = createRequire(import.meta.url);
let chromium;
try {
  ({ chromium } = require("playwright-core"));
} catch (e) {
  console.error("first_visit: playwright-core not found (NODE_PATH=" + (process.env.NODE_PATH || "") + "); run scripts/deps");
  process.exit(2);
}
const [webDir, maxArg] = process.argv.slice(2);
const maxBytes = Number(maxArg);
if (!webDir || !(maxBytes > 0)) {
  console.error("usage: node first_visit.mjs WEB_DIR MAX_BYTES");
  process.exit(2);
}
const here = path.dirname(fileURLToPath(import.meta.url));
const serveScript = path.join(here, "..", "tools", "serve.py");

function startServer() {
  return new Promise((resolve, reject) => {
    const p = spawn("python3", [serveScript, webDir, "--port", "0"], { stdio: ["ignore", "pipe", "inherit"] });
    let out = "";
    p.stdout.on("data", (d) => {
      out += d;
      const m = out.match(/on (http:\/\/[^/]+\/)/);
      if (m) resolve({ url: m[1], stop: () => p.kill() });
    });
    p.on("exit", (code) => reject(new Error(`serve.py exited (${code}) before serving: ${out}`)));
  });
}

const server = await startServer();
const browser = await chromium.launch({
  executablePath: "/usr/bin/chromium",
  args: ["--headless", "--no-sandbox", "--disable-gpu", "--enable-unsafe-swiftshader", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync"],
});
let failed = false;
const fail = (what) => { console.error("FAILED: " + what); failed = true; };
try {
  const context = await browser.newContext({ viewport: { width: 1280, height: 720 } });
  const page = await context.newPage();
  const errors = [];
  page.on("console", (m) => { if (m.type() === "error") errors.push(m.text()); });
  page.on("pageerror", (e) => errors.push("page error: " + e.message));
  const responses = [];
  page.on("response", (r) => responses.push(r));
  await page.goto(server.url);
  await page.waitForFunction(() => window.magconeTiming && window.magconeTiming.firstFrameMs !== null, null, { timeout: 60000 });
  const t = await page.evaluate(() => window.magconeTiming.start + window.magconeTiming.firstFrameMs);
  let total = 0;
  for (const r of responses) {
    const sizes = await r.request().sizes();
    const bytes = sizes.responseHeadersSize + sizes.responseBodySize;
    const name = new URL(r.url()).pathname;
    const enc = (await r.allHeaders())["content-encoding"] || "identity";
    console.log(`${name}: ${bytes} bytes (${enc}, HTTP ${r.status()})`);
    if (r.status() !== 200) fail(`${name}: HTTP ${r.status()}`);
    if (name.endsWith(".wasm") && enc !== "gzip") fail(`${name} was not sent compressed`);
    total += bytes;
  }
  console.log(`first visit: ${total} bytes transferred over ${responses.length} responses (at most ${maxBytes})`);
  console.log(`time to first frame: ${t.toFixed(0)} ms after navigation start`);
  if (total > maxBytes) fail(`${total} bytes is above ${maxBytes}`);
  if (errors.length) fail("console errors: " + errors.join(" | "));
} finally {
  await browser.close();
  server.stop();
}
process.exit(failed ? 1 : 0);
