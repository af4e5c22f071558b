// Opens a page in headless Chromium over a local HTTP server, waits until the page says it is
// ready (data-ready="1" on <body>), and takes a screenshot. No dependencies: the server is
// Node's http module and the browser is driven over the DevTools protocol on a pipe
// (--remote-debugging-pipe: JSON messages, each ended by a NUL byte, on fds 3 and 4).
//
//   node tools/page_shot.mjs --chromium PATH --serve URLPATH=DIR [--serve …] --page URLPATH
//                            --out SHOT.png [--timeout SECONDS] [--size WxH]
//
// Files are served from 127.0.0.1 on a free port: a request for URLPATH/x is answered with DIR/x
// (the longest URLPATH that matches wins). Prints one JSON document on stdout: {ready, status,
// errors, url}, where status is the text of #arcbake-status and errors the page's console
// errors and exceptions. Exit code 0 when the page got ready, 1 when not (time limit, error).
import { spawn } from 'node:child_process';
import { createServer } from 'node:http';
import { mkdtempSync, readFileSync, rmSync, statSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { extname, join, normalize, sep } from 'node:path';

const args = process.argv.slice(2);
const opts = { serve: [], timeout: 60, size: '1200x900' };
for (let i = 0; i < args.length; i += 2) {
  const [k, v] = [args[i], args[i + 1]];
  if (k === '--serve') opts.serve.push(v);
  else opts[k.replace(/^--/, '')] = v;
}
for (const k of ['chromium', 'page', 'out']) {
  if (!opts[k]) {
    console.error(`page_shot: --${k} is required`);
    process.exit(2);
  }
}
const [width, height] = opts.size.split('x').map(Number);
const mounts = opts.serve
  .map((s) => {
    const at = s.indexOf('=');
    return { prefix: s.slice(0, at).replace(/\/?$/, '/'), dir: s.slice(at + 1) };
  })
  .sort((a, b) => b.prefix.length - a.prefix.length);

const TYPES = {
  '.html': 'text/html; charset=utf-8',
  '.js': 'text/javascript; charset=utf-8',
  '.mjs': 'text/javascript; charset=utf-8',
  '.json': 'application/json',
  '.glb': 'model/gltf-binary',
  '.gltf': 'model/gltf+json',
  '.bin': 'application/octet-stream',
  '.png': 'image/png',
  '.jpg': 'image/jpeg',
};

const server = createServer((req, res) => {
  const path = decodeURIComponent(new URL(req.url, 'http://x').pathname);
  const mount = mounts.find((m) => path.startsWith(m.prefix));
  const rel = mount && normalize(path.slice(mount.prefix.length));
  if (!mount || rel.startsWith('..') || rel.includes(`${sep}..`)) {
    res.writeHead(404).end();
    return;
  }
  try {
    const file = join(mount.dir, rel);
    if (!statSync(file).isFile()) throw new Error('not a file');
    res.writeHead(200, { 'content-type': TYPES[extname(file)] || 'application/octet-stream' });
    res.end(readFileSync(file));
  } catch {
    res.writeHead(404).end();
  }
});
await new Promise((ok) => server.listen(0, '127.0.0.1', ok));
const url = `http://127.0.0.1:${server.address().port}${opts.page}`;

const profile = mkdtempSync(join(tmpdir(), 'arcbake-chromium-'));
const browser = spawn(opts.chromium, [
  '--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
  '--disable-background-networking', '--disable-component-update', '--disable-sync',
  // WebGL in software (SwiftShader), which recent Chromium only does when asked.
  '--enable-unsafe-swiftshader',
  `--user-data-dir=${profile}`, `--window-size=${width},${height}`,
  '--remote-debugging-pipe', 'about:blank',
], { stdio: ['ignore', 'ignore', 'pipe', 'pipe', 'pipe'] });
let browserLog = '';
browser.stderr.on('data', (d) => { browserLog = (browserLog + d).slice(-4000); });

const errors = [];
let nextId = 1;
const waiting = new Map();
const toBrowser = browser.stdio[3];
let pending = Buffer.alloc(0);
browser.stdio[4].on('data', (chunk) => {
  pending = Buffer.concat([pending, chunk]);
  let end;
  while ((end = pending.indexOf(0)) >= 0) {
    const msg = JSON.parse(pending.subarray(0, end).toString('utf8'));
    pending = pending.subarray(end + 1);
    if (msg.id && waiting.has(msg.id)) {
      const { ok, fail, method } = waiting.get(msg.id);
      waiting.delete(msg.id);
      if (msg.error) fail(new Error(`${method}: ${msg.error.message}`));
      else ok(msg.result);
    } else if (msg.method === 'Runtime.exceptionThrown') {
      errors.push(msg.params.exceptionDetails.exception?.description || msg.params.exceptionDetails.text);
    } else if (msg.method === 'Runtime.consoleAPICalled' && msg.params.type === 'error') {
      errors.push(msg.params.args.map((a) => a.value ?? a.description).join(' '));
    }
  }
});
function send(method, params = {}, sessionId) {
  const id = nextId++;
  toBrowser.write(JSON.stringify({ id, method, params, sessionId }) + '\0');
  return new Promise((ok, fail) => waiting.set(id, { ok, fail, method }));
}
const sleep = (ms) => new Promise((ok) => setTimeout(ok, ms));

let result = { ready: false, status: null, errors, url };
let code = 1;
const deadline = Date.now() + Number(opts.timeout) * 1000;
const limit = setTimeout(() => finish('time limit reached'), Number(opts.timeout) * 1000 + 5000);
let finished = false;
async function finish(problem) {
  if (finished) return;
  finished = true;
  clearTimeout(limit);
  if (problem) result.problem = problem;
  if (!result.ready) result.browser = browserLog;
  process.stdout.write(JSON.stringify(result) + '\n');
  const gone = new Promise((ok) => {
    if (browser.exitCode !== null || browser.signalCode !== null) ok();
    else browser.once('exit', ok);
  });
  try { browser.kill('SIGKILL'); } catch { /* already gone */ }
  await Promise.race([gone, sleep(5000)]);
  server.close();
  try { rmSync(profile, { recursive: true, force: true }); } catch { /* left in the temp folder */ }
  process.exit(code);
}

try {
  const { targetId } = await send('Target.createTarget', { url: 'about:blank' });
  const { sessionId } = await send('Target.attachToTarget', { targetId, flatten: true });
  await send('Runtime.enable', {}, sessionId);
  await send('Page.enable', {}, sessionId);
  await send('Emulation.setDeviceMetricsOverride',
    { width, height, deviceScaleFactor: 1, mobile: false }, sessionId);
  await send('Page.navigate', { url }, sessionId);
  const probe = `JSON.stringify({ ready: document.body ? document.body.dataset.ready || null : null,
    error: document.body ? document.body.dataset.error || null : null,
    status: (document.getElementById('arcbake-status') || {}).textContent || null })`;
  for (;;) {
    const r = await send('Runtime.evaluate', { expression: probe, returnByValue: true }, sessionId);
    const state = JSON.parse(r.result.value);
    result.status = state.status;
    if (state.ready === '1') {
      result.ready = true;
      break;
    }
    if (state.error === '1') throw new Error(`the page failed: ${state.status}`);
    if (Date.now() > deadline) throw new Error('the page was not ready in time');
    await sleep(200);
  }
  // A few frames of the playing clip, then the picture.
  await sleep(700);
  const shot = await send('Page.captureScreenshot', { format: 'png' }, sessionId);
  writeFileSync(opts.out, Buffer.from(shot.data, 'base64'));
  code = 0;
  await finish();
} catch (e) {
  await finish(String(e.message || e));
}
