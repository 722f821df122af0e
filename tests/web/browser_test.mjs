// sleigh-web in a real browser: a real sleighd (its default fleet) and sleigh-web on loopback,
// Debian's headless Chromium on the page, every check made through what the page shows or does
// (clicks, typed text), every claim about the server checked against what the server published.
//   node --test browser_test.mjs     with SLEIGH_SLEIGHD, SLEIGH_WEB, SLEIGH_TEST_DOMAIN,
//                                     SLEIGH_ARTIFACTS (where the screenshot goes), CYCLONEDDS_URI
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { spawn } from 'node:child_process';
import readline from 'node:readline';
import fs from 'node:fs';
import path from 'node:path';
import { launch } from './chromium.mjs';

const env = (name) => {
  const v = process.env[name];
  if (!v) throw new Error(`${name} is not set (run through ctest: bash tests/run.sh -R web.browser)`);
  return v;
};
if (!process.env.CYCLONEDDS_URI) throw new Error('CYCLONEDDS_URI is not set: DDS processes here use the loopback-only config');
const domain = env('SLEIGH_TEST_DOMAIN');
const artifacts = env('SLEIGH_ARTIFACTS');

const children = [];
function start(bin, args) {
  const p = spawn(bin, args, { stdio: ['ignore', 'pipe', 'inherit'] });
  children.push(p);
  return p;
}

let page, browser, url;
const app = (f, arg) => page.evaluate(f, arg);  // runs in the page: window.sleighWeb is the app

// Polls the page until f() is truthy (within `ms`); returns its value.
async function until(f, arg, ms = 15000, what = 'condition') {
  const end = Date.now() + ms;
  for (;;) {
    const v = await app(f, arg);
    if (v) return v;
    if (Date.now() > end) throw new Error(`timed out waiting for ${what}`);
    await new Promise((ok) => setTimeout(ok, 100));
  }
}

// Does `action` (clicks, typing) and returns the answer line under the map that it brought: a
// newer one (data-seq counts them) than before, naming `command`.
async function answerTo(command, action) {
  const seq = () => Number(document.getElementById('error').dataset.seq || 0);
  const before = await app(seq);
  await action();
  return until(({ c, before }) => {
    const e = document.getElementById('error');
    return Number(e.dataset.seq || 0) > before && e.textContent.startsWith(c) ? { text: e.textContent, code: e.dataset.code } : null;
  }, { c: command, before }, 10000, `the answer to ${command}`);
}

// Pixels of the map canvas within `r` px of a world point [m]: is one of them this instance's
// colour? A colour C drawn with alpha a over white is P = a C + (1 - a) 255 in every channel, so
// (255 - P) / (255 - C) is the same a in all three: grid lines and other instances' hues fail.
async function drawnNear(id, x, y, r = 3) {
  return app(({ id, x, y, r }) => {
    const a = window.sleighWeb;
    const probe = document.createElement('canvas').getContext('2d');
    probe.fillStyle = a.colourOf(id);  // hsl(..) read back as #rrggbb
    const want = [1, 3, 5].map((i) => parseInt(probe.fillStyle.slice(i, i + 2), 16));
    const q = a.map.screenOf(x, y);
    const dpr = window.devicePixelRatio || 1;
    const side = Math.round((2 * r + 1) * dpr);
    const d = a.map.canvas.getContext('2d').getImageData(Math.round((q.x - r) * dpr), Math.round((q.y - r) * dpr), side, side).data;
    for (let i = 0; i < d.length; i += 4) {
      const alpha = [0, 1, 2].map((k) => (255 - d[i + k]) / (255 - want[k]));
      if (Math.min(...alpha) > 0.15 && Math.max(...alpha) - Math.min(...alpha) < 0.12) return true;
    }
    return false;
  }, { id, x, y, r });
}

before(async () => {
  const sleighd = start(env('SLEIGH_SLEIGHD'), ['--domain', domain, '--log-level', 'warn']);
  sleighd.stdout.resume();
  const web = start(env('SLEIGH_WEB'), ['--domain', domain, '--port', '0']);
  const line = await new Promise((ok, fail) => {
    const timer = setTimeout(() => fail(new Error('sleigh-web printed no URL within 20 s')), 20000);
    readline.createInterface({ input: web.stdout }).once('line', (l) => { clearTimeout(timer); ok(l); });
  });
  url = line.match(/(http:\/\/127\.0\.0\.1:\d+\/)/)[1];
  browser = await launch({ width: 1280, height: 800 });
  page = browser.page;
  page.on('pageerror', (e) => console.error('page error:', e.message));
  await page.goto(url);
});

after(async () => {
  if (browser) await browser.close();
  for (const p of children) if (p.exitCode === null) p.kill('SIGTERM');  // by PID, the ones started here
  await Promise.all(children.map((p) => (p.exitCode === null ? new Promise((ok) => p.once('exit', ok)) : null)));
});

test('the page lists the default fleet', async () => {
  const ids = await until(() => {
    const rows = [...document.querySelectorAll('#fleet-table tbody tr[data-id]')].map((r) => r.dataset.id);
    return rows.length >= 3 ? rows : null;
  }, null, 20000, 'three fleet rows');
  assert.deepEqual(ids, ['circler', 'cruiser', 'tumbler']);
  const models = await app(() => [...window.sleighWeb.infos.values()].map((i) => `${i.id}:${i.model}:${i.mode}`).sort());
  assert.deepEqual(models, ['circler:viscous:path', 'cruiser:viscous:speed_heading', 'tumbler:passive_rotor:none']);
});

test('positions advance and the clock runs', async () => {
  await until(() => window.sleighWeb.states.size === 3, null, 10000, 'states of all three');
  const read = () => app(() => {
    const s = window.sleighWeb.states.get('cruiser');
    return { t: s.t, x: s.x[0], y: s.x[1], clock: Number(document.querySelector('.clock .sim-time').textContent) };
  });
  const a = await read();
  await new Promise((ok) => setTimeout(ok, 1500));
  const b = await read();
  assert.ok(b.t > a.t + 0.5, `simulated time advanced: ${a.t} -> ${b.t}`);
  assert.ok(Math.hypot(b.x - a.x, b.y - a.y) > 0.05, `cruiser moved: (${a.x}, ${a.y}) -> (${b.x}, ${b.y})`);
  assert.ok(b.clock > a.clock, `the clock shown advanced: ${a.clock} -> ${b.clock}`);
  assert.ok(await app(() => window.sleighWeb.frames > 10), 'frames keep coming');
});

test('the circle of a path goal is drawn', async () => {
  const goal = await app(() => window.sleighWeb.infos.get('circler').goal);
  assert.equal(goal.path.kind, 'circle');
  assert.equal(goal.path.radius, 10);
  await app(() => { window.sleighWeb.map.fit(); window.sleighWeb.map.draw(); });
  // Points of the circle away from the sleighs and their trails: the dashed line is there.
  let hits = 0;
  for (let k = 0; k < 16; k++) {
    const a = (2 * Math.PI * k) / 16;
    if (await drawnNear('circler', goal.path.cx + 10 * Math.cos(a), goal.path.cy + 10 * Math.sin(a))) hits++;
  }
  assert.ok(hits >= 12, `the circle seen at ${hits} of 16 points`);
  assert.ok(!(await drawnNear('circler', goal.path.cx, goal.path.cy)), 'and not at its centre');
});

test('pause stops the clock; step moves it by the ticks asked; resume starts it', async () => {
  assert.match((await answerTo('pause', () => page.click('#pause'))).text, /^pause: ok/);
  await until(() => document.querySelector('.clock .paused'), null, 5000, 'PAUSED');
  const held = await app(() => ({ clock: document.querySelector('.clock .sim-time').textContent, t: window.sleighWeb.states.get('cruiser').t }));
  await new Promise((ok) => setTimeout(ok, 1500));
  const still = await app(() => ({ clock: document.querySelector('.clock .sim-time').textContent, t: window.sleighWeb.states.get('cruiser').t }));
  assert.deepEqual(still, held, 'nothing moves while paused');

  const before = await app(() => window.sleighWeb.clocks[0].tick);
  await page.fill('#step-n', '25');
  const stepped = await answerTo('step', () => page.click('#step'));
  assert.equal(stepped.text, `step: ok (tick ${before + 25})`);
  await until((t) => window.sleighWeb.clocks[0].tick === t, before + 25, 5000, 'the clock at the stepped tick');

  assert.match((await answerTo('resume', () => page.click('#resume'))).text, /^resume: ok/);
  await until(() => !document.querySelector('.clock .paused'), null, 5000, 'PAUSED gone');
  const t0 = await app(() => window.sleighWeb.states.get('cruiser').t);
  await until((t) => window.sleighWeb.states.get('cruiser').t > t + 0.3, t0, 5000, 'time running again');
});

test('a goal of clicked waypoints is applied by the server and drawn', async () => {
  await page.click('#fleet-table tr[data-id="cruiser"]');
  await until(() => !document.getElementById('selected').hidden, null, 5000, 'cruiser selected');
  await page.click('#waypoints');
  await app(() => { const m = window.sleighWeb.map; m.follow = false; m.fit(); });
  const start = await app(() => { const s = window.sleighWeb.states.get('cruiser'); return [s.x[0], s.x[1]]; });
  const clicks = [[start[0] + 4, start[1] + 3], [start[0] + 8, start[1] - 1]];
  const box = await page.locator('#map').boundingBox();
  for (const [x, y] of clicks) {
    const q = await app(([x, y]) => window.sleighWeb.map.screenOf(x, y), [x, y]);
    await page.mouse.click(box.x + q.x, box.y + q.y);
  }
  assert.equal(await app(() => window.sleighWeb.map.pending.length), 2);
  assert.match((await answerTo('goal', () => page.click('#wp-apply'))).text, /^goal: ok/);

  // What the server holds now, as its catalogue says: a waypoint path from where the sleigh was
  // through the two points clicked (to a pixel's precision at this zoom).
  const goal = await until(() => {
    const g = window.sleighWeb.infos.get('cruiser').goal;
    return g.kind === 'path' && g.path.kind === 'waypoints' ? g : null;
  }, null, 5000, 'the waypoint goal in the catalogue');
  const pixel = await app(() => 1 / window.sleighWeb.map.scale);
  assert.equal(goal.path.points.length, 3);
  for (const [i, [x, y]] of clicks.entries()) {
    assert.ok(Math.hypot(goal.path.points[i + 1][0] - x, goal.path.points[i + 1][1] - y) < 2 * pixel,
              `waypoint ${i + 1} at (${goal.path.points[i + 1]}), clicked at (${x}, ${y})`);
  }
  assert.equal(await app(() => window.sleighWeb.infos.get('cruiser').mode), 'path');
  await until(() => [...document.querySelectorAll('#log li')].some((li) => li.dataset.kind === 'goal_set' && li.textContent.includes('cruiser')),
              null, 5000, 'goal_set in the event log');
  await app(() => window.sleighWeb.map.draw());
  const [p1, p2] = [goal.path.points[1], goal.path.points[2]];
  assert.ok(await drawnNear('cruiser', (p1[0] + p2[0]) / 2, (p1[1] + p2[1]) / 2), 'the path between the clicked points is drawn');
  assert.ok(await drawnNear('cruiser', p2[0], p2[1], 4), 'the last waypoint is drawn');
});

test('a NaN torque typed in the box shows the server\'s INVALID_TORQUE', async () => {
  await page.click('#fleet-table tr[data-id="circler"]');
  await until(() => document.querySelector('.sel-id').textContent === 'circler', null, 5000, 'circler selected');
  await page.fill('#torque-box', 'nan');
  const a = await answerTo('torque', () => page.press('#torque-box', 'Enter'));
  assert.equal(a.code, 'INVALID_TORQUE');
  assert.match(a.text, /^torque rejected: INVALID_TORQUE: .*nan/);
  assert.ok(!a.text.includes('(not sent)'), 'the server answered it');
  // The server's own record of the rejection, on sleigh/events, in the page's log.
  await until(() => [...document.querySelectorAll('#log li')].some((li) => li.dataset.kind === 'command_rejected' && li.dataset.code === 'INVALID_TORQUE'),
              null, 5000, 'command_rejected INVALID_TORQUE in the event log');
});

test('the torque slider sends its value; a sleigh without an actuator says NOT_ACTUATED', async () => {
  await page.click('#fleet-table tr[data-id="tumbler"]');
  await until(() => document.querySelector('.sel-id').textContent === 'tumbler', null, 5000, 'tumbler selected');
  await page.$eval('#torque-slider', (e) => {
    e.value = '0.5';
    e.dispatchEvent(new Event('input'));
  });
  assert.equal(await page.inputValue('#torque-box'), '0.5');
  const a = await answerTo('torque', () => page.$eval('#torque-slider', (e) => e.dispatchEvent(new Event('change'))));
  assert.equal(a.code, 'NOT_ACTUATED');
});

test('the plots of the selected instance fill, and a screenshot is kept', async () => {
  await page.click('#fleet-table tr[data-id="circler"]');
  await until(() => window.sleighWeb.plots.size > 20, null, 10000, 'plot samples');
  await new Promise((ok) => setTimeout(ok, 1000));
  fs.mkdirSync(artifacts, { recursive: true });
  await page.screenshot({ path: path.join(artifacts, 'sleigh-web.png') });
  await page.screenshot({ path: path.join(artifacts, 'sleigh-web.jpg'), type: 'jpeg', quality: 70 });
  assert.ok(fs.statSync(path.join(artifacts, 'sleigh-web.png')).size > 20000);
});

// After the screenshot: this takes cruiser off its waypoints.
test('the torque slider drives an actuated sleigh: the server holds the torque it sent', async () => {
  await page.click('#fleet-table tr[data-id="cruiser"]');
  await until(() => document.querySelector('.sel-id').textContent === 'cruiser', null, 5000, 'cruiser selected');
  // The slider snaps to its step (the torque limit / 200): the torque is what it shows.
  const a = await answerTo('torque', () => page.$eval('#torque-slider', (e) => {
    e.value = String(0.25 * Number(e.max));
    e.dispatchEvent(new Event('input'));
    e.dispatchEvent(new Event('change'));
  }));
  assert.match(a.text, /^torque: ok/);
  const sent = Number(await page.inputValue('#torque-box'));
  const limit = await app(() => window.sleighWeb.infos.get('cruiser').torque_limit);
  assert.ok(Math.abs(sent - 0.25 * limit) <= limit / 200, `the box shows ${sent}, a quarter of the limit ${limit}`);
  // The server's own states say so: the torque held and the mode external (the controller gone).
  await until((sent) => {
    const s = window.sleighWeb.states.get('cruiser');
    return s.tau === sent && s.mode === 'external';
  }, sent, 5000, `cruiser at tau ${sent} in external mode`);
  // The catalogue follows (sleigh-web reads it twice a second).
  await until(() => window.sleighWeb.infos.get('cruiser').mode === 'external', null, 5000, 'the catalogue at external');
});
