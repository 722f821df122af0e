// What the web view costs sleighd: one sleighd with N viscous instances (open-loop periodic
// input) at 100 Hz, measured in windows that alternate between "off" (no sleigh-web) and "on"
// (sleigh-web on the same domain and Debian's headless Chromium showing its page, one instance
// selected so that its plots stream too). The same server process throughout, so only the web
// view differs; run by tests/bench/run_web_cost.sh, which writes build/bench/web_cost.json.
//
// Per window, from the server's own topics (one `sleighctl topic clock` and one `topic
// servers` reader run through every window, on and off alike): ticks executed, ticks missed
// (sleigh/clock missed_ticks), lateness p50/p99 and the simulation thread's busy share
// (sleigh/servers, at the window's end: its last 1000 ticks); CPU time of sleighd and of
// sleigh-web (/proc/PID/stat) per second of wall time; the frames the page received per second.
//   node web_cost.mjs --bin BUILD/bin --domain D [--instances N] [--window S] [--rounds K]
import { spawn } from 'node:child_process';
import readline from 'node:readline';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { launch } from '../web/chromium.mjs';

const opt = { bin: '', domain: 212, instances: 1000, window: 20, warmup: 8, rounds: 3 };
const argv = process.argv.slice(2);
for (let i = 0; i + 1 < argv.length; i += 2) {
  const k = argv[i].replace(/^--/, '');
  opt[k] = k === 'bin' ? argv[i + 1] : Number(argv[i + 1]);
}
if (!process.env.CYCLONEDDS_URI) throw new Error('CYCLONEDDS_URI is not set (run through run_web_cost.sh)');
const sleep = (ms) => new Promise((ok) => setTimeout(ok, ms));
const children = [];
function start(name, args, stdout = 'ignore') {
  const p = spawn(path.join(opt.bin, name), args, { stdio: ['ignore', stdout, 'inherit'] });
  children.push(p);
  return p;
}
// Ends a child we started, by its PID, and waits for it.
async function end(p) {
  if (p.exitCode !== null) return;
  const gone = new Promise((ok) => p.once('exit', ok));
  p.kill('SIGTERM');
  await gone;
}
const TICK = 100;  // USER_HZ on Linux: the clock ticks per second of /proc/PID/stat
function cpuSeconds(pid) {
  const f = fs.readFileSync(`/proc/${pid}/stat`, 'utf8');
  const rest = f.slice(f.lastIndexOf(')') + 2).split(' ');
  return (Number(rest[11]) + Number(rest[12])) / TICK;  // utime + stime
}
const load1 = () => Number(fs.readFileSync('/proc/loadavg', 'utf8').split(' ')[0]);

// The server, its fleet, and the two readers of its own figures.
const fleet = Array.from({ length: opt.instances }, (_, i) => ({ id: `v${i}`, model: 'viscous', goal: 'periodic:A=2,Omega=1' }));
const config = path.join(fs.mkdtempSync(path.join(os.tmpdir(), 'sleigh-webcost-')), 'fleet.json');
fs.writeFileSync(config, JSON.stringify({ name: 'bench', rate_hz: 100, capacity: opt.instances, fleet }));
const d = ['--domain', String(opt.domain)];
const sleighd = start('sleighd', ['--config', config, ...d, '--log-level', 'warn']);
let clock = null, info = null;
const follow = (p, f) => readline.createInterface({ input: p.stdout }).on('line', (l) => { try { f(JSON.parse(l)); } catch {} });
follow(start('sleighctl', [...d, 'topic', 'clock'], 'pipe'), (c) => { clock = c; });
follow(start('sleighctl', [...d, 'topic', 'servers'], 'pipe'), (s) => { info = s; });

let web = null, browser = null, page = null;
async function webOn() {
  web = start('sleigh-web', [...d, '--port', '0'], 'pipe');
  const line = await new Promise((ok) => readline.createInterface({ input: web.stdout }).once('line', ok));
  const url = line.match(/(http:\/\/127\.0\.0\.1:\d+\/)/)[1];
  browser = await launch({ width: 1280, height: 800 });
  page = browser.page;
  await page.goto(url);
  await page.waitForFunction((n) => window.sleighWeb && window.sleighWeb.states.size >= n, opt.instances, { timeout: 60000 });
  await page.click('#fleet-table tr[data-id="v0"]');  // its plots stream too
  await sleep(2000);
}
async function webOff() {
  await browser.close();
  await end(web);
  web = browser = page = null;
}

async function window_(arm) {
  const c0 = clock, cpu0 = cpuSeconds(sleighd.pid), web0 = web ? cpuSeconds(web.pid) : 0;
  const frames0 = page ? await page.evaluate(() => window.sleighWeb.frames) : 0;
  const l0 = load1();
  await sleep(opt.window * 1000);
  const c1 = clock, i1 = info;
  const wall = c1.wall_time - c0.wall_time;
  const executed = c1.tick - c0.tick, missed = c1.missed_ticks - c0.missed_ticks;
  const r = {
    arm, window_s: wall, ticks: executed, missed_ticks: missed,
    missed_fraction: missed / (executed + missed),
    lateness_p50_ms: 1e3 * i1.lateness_p50, lateness_p99_ms: 1e3 * i1.lateness_p99, server_busy: i1.load,
    sleighd_cpu_ms_per_s: (1e3 * (cpuSeconds(sleighd.pid) - cpu0)) / wall,
    loadavg_1min_before: l0, loadavg_1min_after: load1(),
  };
  if (web) {
    r.web_cpu_ms_per_s = (1e3 * (cpuSeconds(web.pid) - web0)) / wall;
    r.page_frames_per_s = ((await page.evaluate(() => window.sleighWeb.frames)) - frames0) / wall;
  }
  console.error(`${arm}: missed ${missed}/${executed + missed} (${(100 * r.missed_fraction).toFixed(2)} %), p99 ${r.lateness_p99_ms.toFixed(2)} ms, ` +
                `sleighd ${r.sleighd_cpu_ms_per_s.toFixed(0)} ms/s` + (web ? `, sleigh-web ${r.web_cpu_ms_per_s.toFixed(0)} ms/s, ${r.page_frames_per_s.toFixed(1)} frames/s` : '') +
                `, load ${l0}`);
  return r;
}

const runs = [];
try {
  const t0 = Date.now();
  while (!(clock && info && info.instances === opt.instances)) {
    if (Date.now() - t0 > 120000) throw new Error('sleighd did not come up with its fleet within 120 s');
    await sleep(200);
  }
  await sleep(opt.warmup * 1000);
  for (let k = 0; k < opt.rounds; k++) {
    runs.push(await window_('off'));
    await webOn();
    runs.push(await window_('on'));
    await webOff();
  }
} finally {
  if (browser) await browser.close();
  for (const p of children.reverse()) await end(p);
}
const sum = (arm, key) => runs.filter((r) => r.arm === arm).reduce((a, r) => a + r[key], 0);
const summary = Object.fromEntries(['off', 'on'].map((arm) => [arm, {
  missed_fraction: sum(arm, 'missed_ticks') / (sum(arm, 'missed_ticks') + sum(arm, 'ticks')),
  sleighd_cpu_ms_per_s: sum(arm, 'sleighd_cpu_ms_per_s') / opt.rounds,
}]));
console.log(JSON.stringify({ date: new Date().toISOString(), cpus: os.cpus().length, ...opt, summary, runs }, null, 1));
