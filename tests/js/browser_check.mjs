#!/usr/bin/env node
// Loads a teleop report (report.html of a run or a study) in headless Chromium from file:// and
// checks that it works in a real browser. No npm package: Chromium is driven over the DevTools
// protocol on a pipe (--remote-debugging-pipe: the browser reads commands from its fd 3 and writes
// replies and events to its fd 4, each message one JSON text ended by a NUL byte; see
// https://chromedevtools.github.io/devtools-protocol/). Node 18's standard library only.
//
//   node tests/js/browser_check.mjs REPORT.html [--kind run|study] [--video] [--charts-min N]
//        [--screenshot OUT.png] [--bench N] [--chromium PATH] [--timeout-ms MS]
//
// Checks (exit 1 with every failure listed, 0 when all pass):
//   - no console error or warning, no uncaught exception, no failed load (Runtime and Log
//     domains), and window.teleopReport.errors empty;
//   - run: window.teleopReport.rendered reaches .charts (at least --charts-min), and every chart's
//     canvas has drawn pixels inside its plot area (not blank, not one colour); with the mouse
//     (Input domain) on the first chart, the wheel narrows every chart's time axis alike, a drag
//     pans them all, hovering shows values, a double-click restores the whole run;
//   - --video: the <video> element loads its metadata and knows a finite, positive duration;
//   - study: a click on a figure's header sorts the rows by it (ascending, then descending), the
//     rows come failures first, every run's link resolves to an existing file, and with more runs
//     than a page "next" shows the next ones;
//   - run and study: every relative link and src resolves to an existing file.
// --bench N loads the page N times, each in a new tab, and prints per load the milliseconds from
// navigation start to the last chart drawn and to the load event (JSON on stdout).
// TELEOP_TIMING=1 prints on stderr when the browser started, the page loaded, the checks ended.
import { spawn } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { pathToFileURL, fileURLToPath } from 'node:url';

function parseArgs(argv) {
  const a = { kind: 'run', video: false, chartsMin: 1, screenshot: '', bench: 0,
              chromium: process.env.CHROMIUM || '/usr/bin/chromium', timeoutMs: 30000 };
  const rest = [];
  for (let i = 0; i < argv.length; ++i) {
    const v = argv[i];
    const next = () => {
      if (i + 1 >= argv.length) throw new Error(`${v} needs a value`);
      return argv[++i];
    };
    if (v === '--kind') a.kind = next();
    else if (v === '--video') a.video = true;
    else if (v === '--charts-min') a.chartsMin = Number(next());
    else if (v === '--screenshot') a.screenshot = next();
    else if (v === '--bench') a.bench = Number(next());
    else if (v === '--chromium') a.chromium = next();
    else if (v === '--timeout-ms') a.timeoutMs = Number(next());
    else if (v.startsWith('--')) throw new Error(`unknown option ${v}`);
    else rest.push(v);
  }
  if (rest.length !== 1) throw new Error('expected one report.html');
  if (a.kind !== 'run' && a.kind !== 'study') throw new Error('--kind is run or study');
  a.report = path.resolve(rest[0]);
  return a;
}

// Chromium on a pipe: send(method, params, sessionId) → the result; events to the listeners
class Browser {
  constructor(executable) {
    this.profile = fs.mkdtempSync(path.join(os.tmpdir(), 'teleop-chromium-'));
    const flags = ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic',
      '--no-first-run', '--disable-background-networking', '--disable-component-update',
      '--disable-sync', '--disable-extensions', '--mute-audio', '--hide-scrollbars',
      '--window-size=1400,1000', `--user-data-dir=${this.profile}`, '--remote-debugging-pipe',
      'about:blank'];
    this.child = spawn(executable, flags, { stdio: ['ignore', 'ignore', 'pipe', 'pipe', 'pipe'] });
    this.stderr = '';
    this.child.stderr.on('data', (d) => { this.stderr = (this.stderr + d).slice(-4000); });
    this.nextId = 1;
    this.pending = new Map();
    this.listeners = [];
    this.buffer = Buffer.alloc(0);
    this.exited = new Promise((resolve) => this.child.on('exit', resolve));
    this.child.on('error', (e) => this.fail(e));
    this.child.on('exit', (code, signal) => this.fail(new Error(
      `chromium exited (${code ?? signal}): ${this.stderr.trim().split('\n').slice(-3).join(' | ')}`)));
    this.child.stdio[4].on('data', (chunk) => this.receive(chunk));
  }
  fail(error) {
    for (const { reject } of this.pending.values()) reject(error);
    this.pending.clear();
  }
  receive(chunk) {
    this.buffer = Buffer.concat([this.buffer, chunk]);
    for (let end = this.buffer.indexOf(0); end >= 0; end = this.buffer.indexOf(0)) {
      const message = JSON.parse(this.buffer.subarray(0, end).toString('utf8'));
      this.buffer = this.buffer.subarray(end + 1);
      if (message.id !== undefined && this.pending.has(message.id)) {
        const { resolve, reject, method } = this.pending.get(message.id);
        this.pending.delete(message.id);
        if (message.error) reject(new Error(`${method}: ${message.error.message}`));
        else resolve(message.result);
      } else if (message.method) {
        for (const listener of this.listeners) listener(message);
      }
    }
  }
  send(method, params = {}, sessionId = undefined) {
    const id = this.nextId++;
    const message = { id, method, params };
    if (sessionId) message.sessionId = sessionId;
    return new Promise((resolve, reject) => {
      this.pending.set(id, { resolve, reject, method });
      this.child.stdio[3].write(JSON.stringify(message) + '\0');
    });
  }
  on(listener) { this.listeners.push(listener); }
  async close() {
    try {
      await Promise.race([this.send('Browser.close'), new Promise((r) => setTimeout(r, 2000).unref())]);
    } catch (e) { /* it is going anyway */ }
    const killer = setTimeout(() => this.child.kill('SIGKILL'), 3000);
    await this.exited;
    clearTimeout(killer);
    fs.rmSync(this.profile, { recursive: true, force: true });
  }
}

const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

// a new tab on `url`, with the console and exceptions collected into `problems`
async function openPage(browser, url, problems) {
  const { targetId } = await browser.send('Target.createTarget', { url: 'about:blank' });
  const { sessionId } = await browser.send('Target.attachToTarget', { targetId, flatten: true });
  let loaded = false;
  browser.on((m) => {
    if (m.sessionId !== sessionId) return;
    if (m.method === 'Runtime.consoleAPICalled' && (m.params.type === 'error' || m.params.type === 'warning' || m.params.type === 'assert')) {
      problems.push(`console.${m.params.type}: ${m.params.args.map((x) => x.value ?? x.description).join(' ')}`);
    } else if (m.method === 'Runtime.exceptionThrown') {
      const d = m.params.exceptionDetails;
      problems.push(`exception: ${d.exception?.description ?? d.text} (${d.url ?? ''}:${d.lineNumber})`);
    } else if (m.method === 'Log.entryAdded' && (m.params.entry.level === 'error' || m.params.entry.level === 'warning')) {
      problems.push(`log ${m.params.entry.level}: ${m.params.entry.text} ${m.params.entry.url ?? ''}`);
    } else if (m.method === 'Page.loadEventFired') {
      loaded = true;
    }
  });
  const send = (method, params) => browser.send(method, params, sessionId);
  await send('Runtime.enable');
  await send('Log.enable');
  await send('Page.enable');
  await send('Emulation.setDeviceMetricsOverride', { width: 1400, height: 1000, deviceScaleFactor: 1, mobile: false });
  const nav = await send('Page.navigate', { url });
  if (nav.errorText) problems.push(`navigation: ${nav.errorText}`);
  const evaluate = async (expression, awaitPromise = false) => {
    const r = await send('Runtime.evaluate', { expression, returnByValue: true, awaitPromise });
    if (r.exceptionDetails) throw new Error(`${expression.slice(0, 60)}: ${r.exceptionDetails.exception?.description ?? r.exceptionDetails.text}`);
    return r.result.value;
  };
  return { targetId, sessionId, send, evaluate, isLoaded: () => loaded };
}

async function waitFor(predicate, timeoutMs, what) {
  const start = Date.now();
  for (;;) {
    const value = await predicate();
    if (value) return value;
    if (Date.now() - start > timeoutMs) throw new Error(`timed out after ${timeoutMs} ms waiting for ${what}`);
    await sleep(25);
  }
}

// every chart's canvas: drawn pixels inside the plot area (the canvas's middle 80 %)
const kCanvasCheck = `(() => Array.from(document.querySelectorAll('#charts canvas')).map((c) => {
  const ctx = c.getContext('2d');
  const x0 = Math.floor(c.width * 0.1), y0 = Math.floor(c.height * 0.15);
  const w = Math.max(1, Math.floor(c.width * 0.8)), h = Math.max(1, Math.floor(c.height * 0.7));
  const d = ctx.getImageData(x0, y0, w, h).data;
  let drawn = 0; const colours = new Set();
  for (let i = 0; i < d.length; i += 4) {
    if (d[i + 3] > 0 && !(d[i] > 245 && d[i + 1] > 245 && d[i + 2] > 245)) ++drawn;
    if (colours.size < 64) colours.add((d[i] << 16) | (d[i + 1] << 8) | d[i + 2] | (d[i + 3] << 24));
  }
  return { id: c.parentElement.id, width: c.width, height: c.height, drawn, colours: colours.size };
}))()`;

// every relative href/src of the page, resolved against it
const kLinks = `Array.from(document.querySelectorAll('a[href], video[src], img[src]'))
  .map((e) => e.getAttribute('href') ?? e.getAttribute('src'))
  .filter((u) => !u.startsWith('#') && !u.startsWith('data:'))
  .map((u) => new URL(u, location.href).href)`;

async function checkRun(page, args, problems, result) {
  const state = await waitFor(async () => {
    const s = await page.evaluate('JSON.stringify(window.teleopReport || null)');
    const r = JSON.parse(s);
    if (r && r.errors.length > 0) return r;
    return r && r.charts > 0 && r.rendered >= r.charts ? r : (r && r.charts === 0 && page.isLoaded() && !(await page.evaluate('!!document.getElementById("charts")')) ? r : null);
  }, args.timeoutMs, 'every chart to render');
  result.charts = state.charts;
  result.rendered = state.rendered;
  result.renderedAtMs = state.renderedAt;
  for (const e of state.errors) problems.push(`teleopReport.errors: ${e}`);
  if (state.charts < args.chartsMin) problems.push(`${state.charts} charts, expected at least ${args.chartsMin}`);
  if (state.rendered !== state.charts) problems.push(`${state.rendered} of ${state.charts} charts rendered`);
  const canvases = await page.evaluate(kCanvasCheck);
  result.canvases = canvases.length;
  if (canvases.length !== state.charts) problems.push(`${canvases.length} canvases for ${state.charts} charts`);
  for (const c of canvases) {
    if (c.width < 100 || c.height < 100) problems.push(`${c.id}: canvas ${c.width}x${c.height}, too small to show`);
    // axes and a legend alone draw a few hundred pixels; the lines many more, in several colours
    if (c.drawn < 500 || c.colours < 3) problems.push(`${c.id}: blank plot area (${c.drawn} drawn pixels, ${c.colours} colours)`);
  }
  if (state.charts > 0) await checkZoom(page, problems, result);
  if (args.video) {
    const v = await page.evaluate(`new Promise((resolve) => {
      const v = document.querySelector('video');
      if (!v) return resolve({ found: false });
      const done = () => resolve({ found: true, duration: v.duration, readyState: v.readyState,
        error: v.error ? v.error.code + ' ' + v.error.message : null,
        width: v.videoWidth, height: v.videoHeight,
        h264: v.canPlayType('video/mp4; codecs="avc1.64001f"') });
      if (v.readyState >= 1 || v.error) return done();
      v.addEventListener('loadedmetadata', done);
      v.addEventListener('error', done);
      setTimeout(done, ${Math.floor(args.timeoutMs / 2)});  // in the page
    })`, true);
    result.video = v;
    if (!v.found) problems.push('no <video> element');
    else if (v.error) problems.push(`video: error ${v.error} (canPlayType H.264: "${v.h264}")`);
    else if (!(Number.isFinite(v.duration) && v.duration > 0)) problems.push(`video: duration ${v.duration} (readyState ${v.readyState})`);
  }
}

// the time range of every chart (Chart.getChart: Chart.js 3's own lookup by canvas)
const kRanges = `Array.from(document.querySelectorAll('#charts canvas')).map((c) => {
  const x = Chart.getChart(c).scales.x; return [x.min, x.max]; })`;
const kFrames = 'new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(() => r(true))))';

// as a user would, with the mouse on the first chart: the wheel zooms every chart's time axis
// alike, a drag pans them, hovering shows values, a double-click shows the whole run again
async function checkZoom(page, problems, result) {
  const box = await page.evaluate(`(() => { const c = document.querySelector('#charts canvas');
    c.scrollIntoView({ block: 'center' }); const r = c.getBoundingClientRect();
    return { x: r.left + r.width / 2, y: r.top + r.height / 2 }; })()`);
  const mouse = (type, x, extra = {}) => page.send('Input.dispatchMouseEvent',
    { type, x, y: box.y, button: 'left', buttons: type === 'mouseReleased' ? 0 : 1, ...extra });
  const full = await page.evaluate(kRanges);
  await page.send('Input.dispatchMouseEvent', { type: 'mouseWheel', x: box.x, y: box.y, deltaX: 0, deltaY: -400 });
  await page.evaluate(kFrames, true);
  const zoomed = await page.evaluate(kRanges);
  const same = (ranges) => ranges.every((r) => r[0] === ranges[0][0] && r[1] === ranges[0][1]);
  const span = (r) => r[1] - r[0];
  if (!same(zoomed)) problems.push(`after a wheel zoom the charts show different ranges: ${JSON.stringify(zoomed)}`);
  if (!(span(zoomed[0]) < 0.8 * span(full[0]))) problems.push(`a wheel zoom did not narrow the time axis: ${full[0]} → ${zoomed[0]}`);
  await mouse('mousePressed', box.x, { clickCount: 1 });
  await mouse('mouseMoved', box.x + 40);
  await mouse('mouseMoved', box.x + 80);
  await mouse('mouseReleased', box.x + 80, { clickCount: 1 });
  await page.evaluate(kFrames, true);
  const panned = await page.evaluate(kRanges);
  if (!same(panned) || !(panned[0][0] < zoomed[0][0]) || Math.abs(span(panned[0]) - span(zoomed[0])) > 1e-9 * span(full[0])) {
    problems.push(`a drag to the right did not pan every chart back in time: ${zoomed[0]} → ${panned[0]}`);
  }
  await page.send('Input.dispatchMouseEvent', { type: 'mouseMoved', x: box.x, y: box.y, buttons: 0 });
  await page.evaluate(kFrames, true);
  const hovered = await page.evaluate(`Chart.getChart(document.querySelector('#charts canvas')).tooltip.getActiveElements().length`);
  if (hovered < 1) problems.push('hovering over a chart shows no value');
  await page.send('Input.dispatchMouseEvent', { type: 'mousePressed', x: box.x, y: box.y, button: 'left', buttons: 1, clickCount: 1 });
  await page.send('Input.dispatchMouseEvent', { type: 'mouseReleased', x: box.x, y: box.y, button: 'left', buttons: 0, clickCount: 1 });
  await page.send('Input.dispatchMouseEvent', { type: 'mousePressed', x: box.x, y: box.y, button: 'left', buttons: 1, clickCount: 2 });
  await page.send('Input.dispatchMouseEvent', { type: 'mouseReleased', x: box.x, y: box.y, button: 'left', buttons: 0, clickCount: 2 });
  await page.evaluate(kFrames, true);
  const reset = await page.evaluate(kRanges);
  if (JSON.stringify(reset) !== JSON.stringify(full)) problems.push(`a double-click did not show the whole run again: ${reset[0]} (whole: ${full[0]})`);
  result.zoom = { full: full[0], zoomed: zoomed[0], panned: panned[0], hoveredItems: hovered };
}

async function checkStudy(page, args, problems, result) {
  await waitFor(async () => page.isLoaded() && await page.evaluate('!!(window.teleopReport && window.teleopReport.table)'), args.timeoutMs, 'the results table');
  const rows = () => page.evaluate(`Array.from(document.querySelectorAll('#results tbody tr')).map((r) => Array.from(r.cells).map((c) => c.textContent))`);
  const headers = await page.evaluate(`Array.from(document.querySelectorAll('#results thead th')).map((h) => h.textContent)`);
  const before = await rows();
  result.rows = before.length;
  if (before.length === 0) problems.push('the results table has no rows');
  const status = headers.indexOf('status');
  // failures first: error, failed, then ok
  const rank = { error: 0, failed: 1, ok: 2 };
  for (let i = 1; i < before.length; ++i) {
    if (rank[before[i][status]] < rank[before[i - 1][status]]) { problems.push('rows are not failures first'); break; }
  }
  // a figure column with different numbers in it: click its header, twice
  let column = -1;
  for (let c = status + 2; c < headers.length && column < 0; ++c) {
    const values = before.map((r) => r[c]).filter((x) => x !== '').map(Number);
    if (values.length >= 2 && values.every(Number.isFinite) && new Set(values).size >= 2) column = c;
  }
  if (column < 0) {
    problems.push('no figure column with two different values to sort by');
  } else {
    result.sortedBy = headers[column];
    for (const direction of [1, -1]) {
      await page.evaluate(`document.querySelectorAll('#results thead th')[${column}].click()`);
      const values = (await rows()).map((r) => r[column]).filter((x) => x !== '').map(Number);
      for (let i = 1; i < values.length; ++i) {
        if ((values[i] - values[i - 1]) * direction < 0) {
          problems.push(`clicking "${headers[column]}" ${direction > 0 ? 'once' : 'twice'} does not sort it ${direction > 0 ? 'ascending' : 'descending'}: ${values.join(', ')}`);
          break;
        }
      }
    }
  }
  // every run's link (the table shows a page of the runs; the script lists them all)
  const runLinks = await page.evaluate('(window.teleopReport.runLinks || []).map((u) => new URL(u, location.href).href)');
  result.runLinks = runLinks.length;
  for (const link of runLinks) {
    if (!fs.existsSync(fileURLToPath(link))) problems.push(`a run's link to a missing file: ${link}`);
  }
  const runs = await page.evaluate('window.teleopReport.runs');
  if (runs !== before.length && before.length !== 200) problems.push(`${before.length} rows shown of ${runs} runs`);
  if (runs > before.length) {
    // the next page: the rows after the first page
    await page.evaluate(`Array.from(document.querySelectorAll('#pager button')).find((b) => b.textContent.startsWith('next')).click()`);
    const next = await rows();
    if (next.length === 0 || next[0][0] === before[0][0]) problems.push('"next" did not show the next page of runs');
    result.pages = true;
  }
  result.images = await page.evaluate(`Array.from(document.images).filter((i) => i.complete && i.naturalWidth > 0).length + '/' + document.images.length`);
  const [shown, all] = result.images.split('/').map(Number);
  if (shown !== all) problems.push(`${all - shown} of ${all} plot images did not load`);
}

async function main() {
  const args = parseArgs(process.argv.slice(2));
  if (!fs.existsSync(args.report)) throw new Error(`${args.report}: no such file`);
  const url = pathToFileURL(args.report).href;
  const t0 = Date.now(); const browser = new Browser(args.chromium);
  const problems = [];
  const result = { report: args.report, kind: args.kind };
  try {
    await browser.send('Browser.getVersion').then((v) => { result.browser = v.product; }); if (process.env.TELEOP_TIMING) console.error('started', Date.now() - t0);
    if (args.bench > 0) {
      result.loads = [];
      for (let i = 0; i < args.bench; ++i) {
        const page = await openPage(browser, url, problems);
        const r = await waitFor(async () => {
          const s = JSON.parse(await page.evaluate('JSON.stringify(window.teleopReport || null)'));
          const load = await page.evaluate(`(performance.getEntriesByType('navigation')[0] || {}).loadEventEnd || 0`);
          return s && s.rendered >= s.charts && load > 0 ? { rendered: s.renderedAt, load } : null;
        }, args.timeoutMs, 'every chart to render');
        result.loads.push({ renderedMs: Math.round(r.rendered), loadEventMs: Math.round(r.load) });
        await browser.send('Target.closeTarget', { targetId: page.targetId });
      }
    } else {
      const page = await openPage(browser, url, problems);
      await waitFor(async () => page.isLoaded(), args.timeoutMs, 'the load event');
      if (process.env.TELEOP_TIMING) console.error('loaded', Date.now() - t0);
      if (args.kind === 'run') await checkRun(page, args, problems, result);
      else await checkStudy(page, args, problems, result);
      const links = await page.evaluate(kLinks);
      result.links = links.length;
      for (const link of links) {
        if (!link.startsWith('file:')) { problems.push(`link outside the folder: ${link}`); continue; }
        if (!fs.existsSync(fileURLToPath(link))) problems.push(`link to a missing file: ${link}`);
      }
      const errors = await page.evaluate('(window.teleopReport && window.teleopReport.errors) || []');
      for (const e of errors) if (!problems.includes(`teleopReport.errors: ${e}`)) problems.push(`teleopReport.errors: ${e}`);
      if (args.screenshot) {
        // the whole page: the viewport grown to it first, and the charts given time to redraw at
        // that size (capturing beyond the viewport resizes it while the canvases are cleared)
        const metrics = await page.send('Page.getLayoutMetrics');
        const height = Math.ceil(metrics.cssContentSize.height);
        await page.send('Emulation.setDeviceMetricsOverride', { width: 1400, height, deviceScaleFactor: 1, mobile: false });
        await page.evaluate('new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(() => setTimeout(r, 200))))', true);
        const shot = await page.send('Page.captureScreenshot', { format: 'png' });
        fs.writeFileSync(args.screenshot, Buffer.from(shot.data, 'base64'));
      }
      await sleep(100);  // a late console message still counts
    }
  } finally {
    if (process.env.TELEOP_TIMING) console.error('checked', Date.now() - t0);
    await browser.close();
    if (process.env.TELEOP_TIMING) console.error('closed', Date.now() - t0);
  }
  result.problems = problems;
  console.log(JSON.stringify(result, null, 1));
  if (problems.length > 0) {
    console.error(`browser_check: ${args.report}: ${problems.length} problem(s):\n  ${problems.join('\n  ')}`);
    process.exit(1);
  }
}

main().catch((e) => {
  console.error(`browser_check: ${e.message}`);
  process.exit(2);
});
