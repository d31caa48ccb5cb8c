#!/usr/bin/env node
// Loads plan.html in headless Chromium through the DevTools protocol (over a pipe: no packages
// needed) and checks it against plan.json: no console error, exception or network request;
// as many rooms listed, levels, SVG levels and rooms as plan.json has; the 3D view drawn
// (WebGL pixels that are not background); the page's panels laid out side by side.
//   node chromium_check.js PLAN.html PLAN.json [--max-bytes N] [--screenshot FILE.png]
// Exit 0 pass, 1 fail, 77 no Chromium (ctest skips).
'use strict';
const { spawn, execFileSync } = require('child_process');
const fs = require('fs');
const os = require('os');
const path = require('path');

const args = process.argv.slice(2);
const option = (name) => { const i = args.indexOf(name); return i >= 0 ? args.splice(i, 2)[1] : undefined; };
const maxBytes = Number(option('--max-bytes') || 0);
const screenshot = option('--screenshot');
const [htmlPath, planPath] = args;
if (!htmlPath || !planPath) {
  console.error('usage: chromium_check.js PLAN.html PLAN.json [--max-bytes N] [--screenshot FILE]');
  process.exit(2);
}
let chromium = null;
for (const name of ['chromium', 'chromium-browser']) {
  try { chromium = execFileSync('sh', ['-c', `command -v ${name}`]).toString().trim(); break; } catch (e) { /* next */ }
}
if (!chromium) {
  console.log('viewer test: chromium not installed (scripts/setup-deps.sh --test): skipped');
  process.exit(77);
}

const failures = [];
const fail = (what) => failures.push(what);
const size = fs.statSync(htmlPath).size;
if (maxBytes && size > maxBytes) fail(`plan.html is ${size} bytes, more than ${maxBytes}`);
const plan = JSON.parse(fs.readFileSync(planPath, 'utf8'));

const profile = fs.mkdtempSync(path.join(os.tmpdir(), 'floorscan-chromium-'));
const browser = spawn(chromium, [
  '--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
  '--disable-background-networking', '--disable-component-update', '--disable-sync',
  '--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--window-size=1400,900',
  `--user-data-dir=${profile}`, '--remote-debugging-pipe', 'about:blank',
], { stdio: ['ignore', 'ignore', 'pipe', 'pipe', 'pipe'] });
let browserLog = '';
browser.stderr.on('data', (d) => { browserLog += d; });
const toBrowser = browser.stdio[3], fromBrowser = browser.stdio[4];

let nextId = 0;
const pending = new Map();
const problems = [];
function send(method, params = {}, sessionId) {
  const message = { id: ++nextId, method, params };
  if (sessionId) message.sessionId = sessionId;
  toBrowser.write(JSON.stringify(message) + '\0');
  return new Promise((resolve, reject) => pending.set(message.id, { resolve, reject, method }));
}
function onEvent(m) {
  const p = m.params || {};
  if (m.method === 'Runtime.exceptionThrown') {
    problems.push('exception: ' + (p.exceptionDetails.exception ? p.exceptionDetails.exception.description : p.exceptionDetails.text));
  } else if (m.method === 'Runtime.consoleAPICalled' && (p.type === 'error' || p.type === 'assert')) {
    problems.push('console.' + p.type + ': ' + p.args.map((a) => a.value || a.description).join(' '));
  } else if (m.method === 'Log.entryAdded' && p.entry.level === 'error') {
    problems.push('log: ' + p.entry.text + (p.entry.url ? ' ' + p.entry.url : ''));
  } else if (m.method === 'Network.requestWillBeSent') {
    const url = p.request.url;
    if (!url.startsWith('file:') && !url.startsWith('data:') && !url.startsWith('about:')) problems.push('network request: ' + url);
  }
}
let buffer = '';
fromBrowser.on('data', (chunk) => {
  buffer += chunk;
  for (let i; (i = buffer.indexOf('\0')) >= 0;) {
    const m = JSON.parse(buffer.slice(0, i));
    buffer = buffer.slice(i + 1);
    if (m.id && pending.has(m.id)) {
      const { resolve, reject, method } = pending.get(m.id);
      pending.delete(m.id);
      if (m.error) reject(new Error(`${method}: ${m.error.message}`)); else resolve(m.result);
    } else if (m.method) {
      onEvent(m);
    }
  }
});
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

async function main() {
  const { targetId } = await send('Target.createTarget', { url: 'about:blank' });
  const { sessionId } = await send('Target.attachToTarget', { targetId, flatten: true });
  for (const domain of ['Runtime', 'Log', 'Page', 'Network']) await send(domain + '.enable', {}, sessionId);
  const url = 'file://' + path.resolve(htmlPath) + '#selfcheck';
  await send('Page.navigate', { url }, sessionId);
  const evaluate = async (expression) =>
    (await send('Runtime.evaluate', { expression, returnByValue: true }, sessionId)).result.value;
  let check = null;
  for (let waited = 0; waited < 90000 && !check; waited += 250) {
    await sleep(250);
    const text = await evaluate("(document.getElementById('selfcheck') || {}).textContent || ''");
    if (text) check = JSON.parse(text);
  }
  if (!check) throw new Error('the page wrote no self-check within 90 s');
  const panels = await evaluate(`[...['#plan-view', '#model-canvas', '#rooms-list', 'header']].map((s) => {
      const r = document.querySelector(s).getBoundingClientRect();
      return { s, x: r.x, y: r.y, w: r.width, h: r.height }; })`);
  // A click on a room shows its numbers: a point inside the first room's outline, on screen.
  const target = await evaluate(`(() => {
      const path = document.querySelector('g.level [data-room] path');
      if (!path) return null;
      const b = path.getBBox(), m = path.getScreenCTM();
      for (let i = 1; i < 20; ++i) for (let j = 1; j < 20; ++j) {
        const p = new DOMPoint(b.x + b.width * i / 20, b.y + b.height * j / 20);
        if (!path.isPointInFill(p)) continue;
        const s = p.matrixTransform(m);
        const hit = document.elementFromPoint(s.x, s.y);
        if (hit && hit.closest('[data-room]') === path.parentNode)
          return { x: s.x, y: s.y, room: Number(path.parentNode.dataset.room) };
      }
      return null; })()`);
  let clicked = null;
  if (target) {
    for (const type of ['mousePressed', 'mouseReleased']) {
      await send('Input.dispatchMouseEvent', { type, x: target.x, y: target.y, button: 'left', clickCount: 1 }, sessionId);
    }
    await sleep(200);
    clicked = { room: target.room, shown: await evaluate("(document.querySelector('#selection h2') || {}).textContent || ''") };
  }
  if (screenshot) {
    const shot = await send('Page.captureScreenshot', { format: 'png' }, sessionId);
    fs.writeFileSync(screenshot, Buffer.from(shot.data, 'base64'));
  }
  return { check, panels, clicked };
}

function compare({ check, panels, clicked }) {
  const levels = plan.levels.length;
  const rooms = plan.levels.reduce((n, l) => n + l.rooms.length, 0);
  const walls = plan.levels.reduce((n, l) => n + l.walls.length, 0);
  for (const e of check.errors) fail('page error: ' + e);
  const expect = (ok, what) => { if (!ok) fail(what); };
  expect(check.levels === levels, `page has ${check.levels} levels, plan.json ${levels}`);
  expect(check.rooms_listed === rooms, `${check.rooms_listed} rooms listed, plan.json has ${rooms}`);
  expect(check.levels_listed === levels, `${check.levels_listed} level switches for ${levels} levels`);
  expect(check.svg_levels === levels, `${check.svg_levels} levels in the SVG for ${levels}`);
  expect(check.svg_rooms === rooms, `${check.svg_rooms} rooms in the SVG for ${rooms}`);
  expect(check.svg_walls >= walls, `${check.svg_walls} wall pieces in the SVG for ${walls} walls`);
  expect(check.svg_width > 300 && check.svg_height > 300, `plan drawn ${check.svg_width} x ${check.svg_height} px`);
  expect(check.webgl, 'no WebGL context');
  expect(walls === 0 || check.walls_3d >= walls, `${check.walls_3d} wall pieces in 3D for ${walls} walls`);
  const pixels = check.canvas_width * check.canvas_height;
  expect(pixels > 0 && check.canvas_nonblank > 0.02 * pixels,
    `3D view: ${check.canvas_nonblank} of ${pixels} pixels drawn`);
  if (rooms > 0) {
    const room = clicked && plan.levels[0].rooms[clicked.room];
    expect(clicked && room && clicked.shown === (room.name || room.id),
      `a click on a room shows ${clicked ? JSON.stringify(clicked.shown) : 'nothing'}`);
  }
  const box = Object.fromEntries(panels.map((p) => [p.s, p]));
  for (const p of panels) expect(p.w > 50 && p.h > 20, `${p.s} is ${p.w} x ${p.h} px`);
  const plan2d = box['#plan-view'], model = box['#model-canvas'];
  expect(plan2d.x + plan2d.w <= model.x + 1, 'the 3D view is not beside the plan');
  expect(box.header.y + box.header.h <= plan2d.y + 1, 'the plan is not below the toolbar');
  return { levels, rooms, walls };
}

const timeout = setTimeout(() => { fail('timed out'); finish(); }, 150000);
let finished = false;
function finish(summary) {
  if (finished) return;
  finished = true;
  clearTimeout(timeout);
  for (const p of problems) fail(p);
  try { toBrowser.write(JSON.stringify({ id: ++nextId, method: 'Browser.close' }) + '\0'); } catch (e) { /* gone */ }
  setTimeout(() => {
    browser.kill('SIGKILL');
    fs.rmSync(profile, { recursive: true, force: true });
    if (failures.length) {
      console.error(`viewer test: ${htmlPath}: FAILED`);
      for (const f of failures) console.error('  ' + f);
      if (/error/i.test(browserLog) && failures.some((f) => f.startsWith('no WebGL'))) console.error(browserLog.slice(-2000));
      process.exit(1);
    }
    console.log(`viewer test: ${htmlPath}: ${size} bytes, ${summary.levels} level(s), ${summary.rooms} rooms, ${summary.walls} walls: ok`);
    process.exit(0);
  }, 300);
}
main().then((result) => finish(compare(result))).catch((e) => { fail(String(e.message || e)); finish(); });
