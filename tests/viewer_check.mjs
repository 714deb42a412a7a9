// Opens viewer.html from file:// in Debian's headless Chromium (WebGL through SwiftShader, no
// flag that loosens file access), drives it over the DevTools protocol on a pipe (no network
// port, no npm driver), poses the frames asked for through the page's test hook, saves a
// screenshot of each and prints one JSON object: the page's console and uncaught errors, the
// time from navigation to the first drawn frame, and the screenshots' paths.
//
// Usage: node tests/viewer_check.mjs PAGE.html OUT_DIR FRAME...
import { spawn } from 'node:child_process';
import { mkdtempSync, rmSync, writeFileSync } from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { pathToFileURL } from 'node:url';

const [page, outDir, ...frames] = process.argv.slice(2);
if (!page || !outDir || frames.length === 0) {
  console.error('usage: node viewer_check.mjs PAGE.html OUT_DIR FRAME...');
  process.exit(2);
}
const profile = mkdtempSync(path.join(os.tmpdir(), 'clamber-chromium-'));
const browser = spawn('chromium', [
  '--headless=new', '--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader',
  '--window-size=1000,700', '--no-first-run', '--remote-debugging-pipe', `--user-data-dir=${profile}`, 'about:blank',
], { stdio: ['ignore', 'ignore', 'ignore', 'pipe', 'pipe'] });
const exited = new Promise((resolve) => browser.on('exit', resolve));
const finish = async (code, message) => {
  if (message) console.error('viewer_check: ' + message);
  browser.kill('SIGKILL');
  await Promise.race([exited, new Promise((resolve) => setTimeout(resolve, 5000))]);
  try {
    rmSync(profile, { recursive: true, force: true, maxRetries: 3 });
  } catch {
    // A profile folder left in the temporary directory is harmless.
  }
  process.exit(code);
};
const watchdog = setTimeout(() => finish(3, 'timed out after 150 s'), 150000);
browser.on('error', (error) => finish(3, 'cannot start chromium: ' + error.message));

// DevTools protocol: JSON messages separated by NUL bytes, browser input on fd 3, output on fd 4.
let nextId = 1;
const pending = new Map();
const listeners = [];
let received = '';
browser.stdio[4].on('data', (chunk) => {
  received += chunk.toString('utf8');
  let end;
  while ((end = received.indexOf('\0')) >= 0) {
    const message = JSON.parse(received.slice(0, end));
    received = received.slice(end + 1);
    if (message.id && pending.has(message.id)) {
      const { resolve, reject } = pending.get(message.id);
      pending.delete(message.id);
      if (message.error) reject(new Error(JSON.stringify(message.error)));
      else resolve(message.result);
    } else {
      for (const listener of listeners) listener(message);
    }
  }
});
function send(method, params = {}, sessionId) {
  const id = nextId++;
  browser.stdio[3].write(JSON.stringify({ id, method, params, sessionId }) + '\0');
  return new Promise((resolve, reject) => pending.set(id, { resolve, reject }));
}

const consoleLines = [];
const errors = [];
let readyResolve;
const ready = new Promise((resolve) => { readyResolve = resolve; });
listeners.push((message) => {
  if (message.method === 'Runtime.consoleAPICalled') {
    const text = message.params.args.map((a) => a.value ?? a.description ?? '').join(' ');
    consoleLines.push(`${message.params.type}: ${text}`);
    if (message.params.type === 'error' || message.params.type === 'assert') errors.push(text);
    if (text.startsWith('clamber-viewer: ready')) readyResolve(text);
  } else if (message.method === 'Runtime.exceptionThrown') {
    errors.push(message.params.exceptionDetails.exception?.description ?? message.params.exceptionDetails.text);
  } else if (message.method === 'Log.entryAdded' && message.params.entry.level === 'error') {
    errors.push(`${message.params.entry.source}: ${message.params.entry.text}`);
  }
});

try {
  const { targetInfos } = await send('Target.getTargets');
  const pageTarget = targetInfos.find((t) => t.type === 'page');
  const { sessionId } = await send('Target.attachToTarget', { targetId: pageTarget.targetId, flatten: true });
  await send('Runtime.enable', {}, sessionId);
  await send('Log.enable', {}, sessionId);
  await send('Page.enable', {}, sessionId);
  const started = Date.now();
  const url = pathToFileURL(path.resolve(page)).href + '#frame=' + frames[0];
  await send('Page.navigate', { url }, sessionId);
  const readyLine = await Promise.race([ready, new Promise((resolve) => setTimeout(() => resolve(null), 120000))]);
  const readyMs = Date.now() - started;
  const screenshots = [];
  if (readyLine) {
    for (const frame of frames) {
      // Pose the frame, then wait two animation frames so that it is on screen.
      await send('Runtime.evaluate', {
        expression: `window.clamberViewer.setFrame(${Number(frame)}); new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r)))`,
        awaitPromise: true,
      }, sessionId);
      const { data } = await send('Page.captureScreenshot', { format: 'png' }, sessionId);
      const file = path.join(outDir, `frame-${frame}.png`);
      writeFileSync(file, Buffer.from(data, 'base64'));
      screenshots.push(file);
    }
  }
  console.log(JSON.stringify({ ready: readyLine, ready_ms: readyMs, console: consoleLines, errors, screenshots }));
  clearTimeout(watchdog);
  await finish(0);
} catch (error) {
  await finish(3, error.stack ?? String(error));
}
