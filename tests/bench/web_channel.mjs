// Drives sleigh-web-channel-bench from Debian's Chromium: SSE and WebSocket in turn, `rounds`
// times each, `seconds` each; prints one JSON object (run_web_channel.sh).
//   node web_channel.mjs BENCH_BINARY --instances N --hz R [--seconds S] [--rounds K]
import { spawn } from 'node:child_process';
import readline from 'node:readline';
import os from 'node:os';
import { launch } from '../web/chromium.mjs';

const [bin, ...rest] = process.argv.slice(2);
const opt = { instances: 1000, hz: 20, seconds: 10, rounds: 2 };
for (let i = 0; i + 1 < rest.length; i += 2) opt[rest[i].replace(/^--/, '')] = Number(rest[i + 1]);

const server = spawn(bin, ['--instances', String(opt.instances), '--hz', String(opt.hz)], { stdio: ['pipe', 'pipe', 'inherit'] });
const first = await new Promise((ok) => readline.createInterface({ input: server.stdout }).once('line', ok));
const [, base, wsport] = first.match(/^(\S+) ws (\d+)$/);

const pct = (v, p) => { const s = [...v].sort((a, b) => a - b); return s.length ? s[Math.min(s.length - 1, Math.floor(p * s.length))] : null; };
const { page, close } = await launch();
const runs = [];
for (let k = 0; k < opt.rounds; k++) {
  for (const mode of ['sse', 'ws']) {
    await page.goto(`${base}channel.html?mode=${mode}&seconds=${opt.seconds}&wsport=${wsport}`);
    await page.waitForFunction(() => window.result && window.result.done, null, { timeout: (opt.seconds + 30) * 1000 });
    const r = await page.evaluate(() => window.result);
    const ages = r.ages.slice(Math.round(opt.hz));  // the first second (connection) left out
    runs.push({
      mode, frames_per_s: (r.frames - 1) / ((r.last - r.first) / 1000), expected_per_s: opt.hz,
      frame_kB: r.bytes / r.frames / 1024,
      age_ms_p50: pct(ages, 0.5), age_ms_p99: pct(ages, 0.99), age_ms_max: Math.max(...ages),
      parse_ms_mean: r.parse_ms / r.frames,
      server_cpu_ms_per_s: (1000 * r.cpu) / opt.seconds,
    });
  }
}
await close();
server.stdin.end();
console.log(JSON.stringify({ date: new Date().toISOString(), load: os.loadavg(), ...opt, runs }, null, 1));
