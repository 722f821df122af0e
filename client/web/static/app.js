// sleigh-web's page: one server-sent event stream (/api/stream) feeds the map, the fleet table,
// the clocks, the event log and the plots of the selected instance; the controls send commands
// (controls.js). Field names are those of the protocol types (sleighctl topic prints the same).

import { MapView, colourOf } from './map.js';
import { Plots } from './plots.js';
import { command, numberOf, showRejected } from './controls.js';

const $ = (id) => document.getElementById(id);
const MAX_ROWS = 200;    // fleet table rows (the map shows them all)
const MAX_LOG = 300;     // event log lines
const TABLE_MS = 250;    // fleet table refresh

const app = {
  hello: null,
  infos: new Map(),    // id -> InstanceInfo (the catalogue, with each goal)
  states: new Map(),   // id -> State (newest frame)
  clocks: [],          // Clock per server
  servers: [],         // ServerInfo per server
  rtf: new Map(),      // server -> {sim, wall, value}: the measured real-time factor
  selected: '',
  frames: 0,
  frameAgeMs: [],      // the last frames' age on arrival (sent -> here), for the measurement
  source: null,
};
window.sleighWeb = app;  // for the browser test and the curious

const plots = new Plots($('plots'));
const map = new MapView($('map'), {
  onPick: select,
  onAddWaypoint: (p) => { map.pending.push([p.x, p.y]); map.dirty = true; },
  onCursor: (p) => { $('cursor-pos').textContent = `${p.x.toFixed(2)}, ${p.y.toFixed(2)} m`; },
});
app.map = map;
app.plots = plots;
app.colourOf = colourOf;

// ---- the stream -----------------------------------------------------------------------------

function connect() {
  if (app.source) app.source.close();
  const url = '/api/stream' + (app.selected ? `?focus=${encodeURIComponent(app.selected)}` : '');
  const es = new EventSource(url);
  app.source = es;
  let firstFocus = true;
  es.onopen = () => { $('link').textContent = 'live'; $('link').className = 'link up'; };
  es.onerror = () => { $('link').textContent = 'reconnecting'; $('link').className = 'link down'; firstFocus = true; };
  es.addEventListener('hello', (e) => {
    app.hello = JSON.parse(e.data);
    $('log').innerHTML = '';  // the events kept come again after the hello
  });
  es.addEventListener('catalogue', (e) => onCatalogue(JSON.parse(e.data)));
  es.addEventListener('events', (e) => onEvents(JSON.parse(e.data)));
  es.addEventListener('frame', (e) => onFrame(JSON.parse(e.data)));
  es.addEventListener('focus', (e) => {
    const f = JSON.parse(e.data);
    if (f.id !== app.selected) return;
    if (firstFocus) plots.reset(f.samples); else plots.append(f.samples);
    firstFocus = false;
    app.controller = f.controller;
    showController(f.controller);
  });
}

function onCatalogue(list) {
  app.infos = new Map(list.map((i) => [i.id, i]));
  map.setCatalogue(app.infos);
  if (app.selected && !app.infos.has(app.selected)) select('');
  renderTable();
  showSelected();
}

function onFrame(f) {
  app.frames++;
  app.frameAgeMs.push(Date.now() - f.sent);
  if (app.frameAgeMs.length > 200) app.frameAgeMs.shift();
  app.states = new Map(f.states.map((s) => [s.id, s]));
  app.clocks = f.clocks;
  app.servers = f.servers;
  map.setStates(app.states, performance.timeOrigin + performance.now());
  renderClocks();
  renderServers();
}

function onEvents(list) {
  const log = $('log');
  for (const e of list) {
    const li = document.createElement('li');
    li.className = e.severity;
    li.dataset.kind = e.kind;
    li.dataset.code = e.code;
    const t = document.createElement('span');
    t.className = 't';
    t.textContent = `t=${(e.sim_time ?? 0).toFixed(2)} `;
    li.append(t, `${e.kind}${e.id ? ' ' + e.id : ''}: ${e.text}`);
    log.prepend(li);
  }
  while (log.children.length > MAX_LOG) log.lastChild.remove();
}

// ---- clocks, fleet, selection ---------------------------------------------------------------

function renderClocks() {
  const div = $('clocks');
  const parts = app.clocks.map((c) => {
    // Measured RTF: simulated over wall time across at least a second of this server's clock.
    let m = app.rtf.get(c.server);
    if (!m || c.wall_time < m.wall) m = { sim: c.sim_time, wall: c.wall_time, value: null };
    if (c.wall_time - m.wall >= 1) m = { sim: c.sim_time, wall: c.wall_time, value: (c.sim_time - m.sim) / (c.wall_time - m.wall) };
    app.rtf.set(c.server, m);
    const info = app.servers.find((s) => s.name === c.server);
    // The clock says paused (published at the change, best-effort); ServerInfo (reliable, 1 Hz)
    // says so too when it is at least as new as the clock, in case that one sample was lost.
    const paused = c.paused || (info && info.paused && info.ticks >= c.tick);
    const measured = paused ? 0 : m.value;
    return `<span class="clock" data-server="${c.server}">${c.server}: t <b class="sim-time">${c.sim_time.toFixed(2)}</b> s` +
      ` · tick ${c.tick} · RTF <b>${measured === null ? '…' : measured.toFixed(2)}</b>` +
      ` (set ${c.as_fast_as_possible ? 'afap' : c.rtf}) · ${c.rate_hz} Hz` +
      ` · missed <b class="missed">${c.missed_ticks}</b>` +
      (info ? ` · load ${(100 * info.load).toFixed(0)}% · ${info.time_mode}` : '') +
      (paused ? ' · <span class="paused">PAUSED</span>' : '') + '</span>';
  });
  div.innerHTML = parts.join('') || '<span>no server on this domain yet</span>';
}

function renderServers() {
  const names = app.servers.map((s) => s.name);
  const sel = $('server');
  if (sel.dataset.names !== names.join(',')) {
    sel.dataset.names = names.join(',');
    sel.innerHTML = names.map((n) => `<option>${n}</option>`).join('');
    $('server-row').hidden = names.length < 2;
    const models = [...new Set(app.servers.flatMap((s) => s.models))].sort();
    const m = $('spawn-model');
    const keep = m.value;
    m.innerHTML = models.map((id) => `<option>${id}</option>`).join('');
    if (models.includes(keep)) m.value = keep;
  }
}
// World control names the server only when the domain has several (else the only one).
const server = () => (app.servers.length > 1 ? $('server').value : undefined);

function renderTable() {
  const body = $('fleet-table').tBodies[0];
  const ids = [...app.infos.keys()].sort();
  $('fleet-count').textContent = `(${ids.length})`;
  body.innerHTML = '';
  for (const id of ids.slice(0, MAX_ROWS)) {
    const info = app.infos.get(id);
    const tr = document.createElement('tr');
    tr.dataset.id = id;
    if (id === app.selected) tr.className = 'sel';
    if (info.status === 'fault') tr.classList.add('fault');
    tr.innerHTML = `<td><span class="swatch" style="background:${colourOf(id)}"></span>${id}</td>` +
      `<td>${info.model}</td><td>${info.mode}</td><td></td><td></td><td></td><td></td>`;
    tr.onclick = () => select(id);
    body.append(tr);
  }
  if (ids.length > MAX_ROWS) {
    const tr = document.createElement('tr');
    tr.innerHTML = `<td colspan="7">… and ${ids.length - MAX_ROWS} more (on the map)</td>`;
    body.append(tr);
  }
  updateTableValues();
}

function updateTableValues() {
  for (const tr of $('fleet-table').tBodies[0].rows) {
    const s = app.states.get(tr.dataset.id);
    if (!s) continue;
    const cells = tr.cells;
    cells[3].textContent = s.x[0].toFixed(2);
    cells[4].textContent = s.x[1].toFixed(2);
    cells[5].textContent = (s.x[s.nq] ?? NaN).toFixed(3);
    cells[6].textContent = s.tau === null ? '–' : s.tau.toFixed(3);
  }
}
setInterval(updateTableValues, TABLE_MS);

function select(id) {
  if (id === app.selected) return;
  app.selected = id;
  map.selected = id;
  map.dirty = true;
  setAdding(false);
  plots.reset([]);
  for (const tr of $('fleet-table').tBodies[0].rows) tr.classList.toggle('sel', tr.dataset.id === id);
  showSelected();
  connect();  // the stream's focus: the plots of this instance
}

function goalText(goal) {
  if (!goal || goal.kind === 'none') return 'no server-side goal';
  const p = goal.path;
  const num = (v) => (v === null || v === undefined ? '–' : +Number(v).toFixed(4));
  if (goal.kind === 'path' && p.kind === 'circle') return `path: circle centre (${num(p.cx)}, ${num(p.cy)}), r ${num(p.radius)} m, v ${num(goal.speed)} m/s`;
  if (goal.kind === 'path' && p.kind === 'line') return `path: line through (${num(p.x0)}, ${num(p.y0)}), direction ${num(p.direction)} rad, v ${num(goal.speed)} m/s`;
  if (goal.kind === 'path') return `path: ${p.points.length} waypoints, v ${num(goal.speed)} m/s, then ${goal.end}`;
  if (goal.kind === 'speed_heading') return `speed ${num(goal.speed)} m/s` + (goal.heading === null ? '' : `, heading ${num(goal.heading)} rad`);
  if (goal.kind === 'periodic') return `periodic: A ${num(goal.torque.A)} N m, Ω ${num(goal.torque.Omega)} rad/s`;
  return goal.kind;
}

function showSelected() {
  const info = app.infos.get(app.selected);
  $('selected').hidden = !info;
  $('plots-hint').hidden = !!info;
  $('plots').style.visibility = info ? 'visible' : 'hidden';
  if (!info) return;
  for (const e of document.querySelectorAll('.sel-id')) e.textContent = info.id;
  $('sel-model').textContent = `${info.model} · ${info.mode} · ${info.status}`;
  $('sel-goal').textContent = goalText(info.goal);
  const limit = info.torque_limit > 0 && Number.isFinite(info.torque_limit) ? info.torque_limit : 5;
  const slider = $('torque-slider');
  slider.min = -limit;
  slider.max = limit;
  slider.step = limit / 200;
  plots.ensure();
}

function showController(c) {
  if (!c) return;
  const info = app.infos.get(app.selected);
  if (info) $('sel-goal').textContent = `${goalText(info.goal)} · ${c.method}${c.converged ? ' · converged' : ''}${c.finished ? ' · finished' : ''}`;
}

// ---- controls -------------------------------------------------------------------------------

function setAdding(on) {
  map.adding = on;
  map.pending = [];
  map.dirty = true;
  $('map').classList.toggle('adding', on);
  $('waypoint-bar').hidden = !on;
  $('waypoints').classList.toggle('on', on);
}

$('pause').onclick = () => command('pause', { server: server() });
$('resume').onclick = () => command('resume', { server: server() });
$('step').onclick = () => command('step', { ticks: numberOf($('step-n')), server: server() });
$('rate').onclick = () => command('rate', {
  hz: numberOf($('rate-hz')), rtf: numberOf($('rate-rtf')), mode: $('rate-mode').value || undefined, server: server(),
});
$('spawn').onclick = async () => {
  const a = await command('spawn', {
    model: $('spawn-model').value,
    id: $('spawn-id').value.trim() || undefined,
    goal: $('spawn-goal').value.trim() || undefined,
    server: server(),
  });
  if (a.ok) select(a.id);
};
$('kill').onclick = () => command('kill', { id: app.selected });
$('reset').onclick = () => command('reset', { id: app.selected });
$('goal').onclick = () => command('goal', { id: app.selected, goal: $('goal-text').value.trim() });
$('fit').onclick = () => map.fit();
$('follow').onchange = (e) => { map.follow = e.target.checked; };

// The slider sends its number when let go; the box sends its text as typed ("nan" included:
// the server's check answers it).
$('torque-slider').oninput = (e) => { $('torque-box').value = e.target.value; };
$('torque-slider').onchange = (e) => command('torque', { id: app.selected, tau: Number(e.target.value) });
const sendBox = () => command('torque', { id: app.selected, tau: $('torque-box').value.trim() });
$('torque').onclick = sendBox;
$('torque-box').onkeydown = (e) => { if (e.key === 'Enter') sendBox(); };

// Waypoints: from where the instance is now through the clicked points.
$('waypoints').onclick = () => setAdding(!map.adding);
$('wp-cancel').onclick = () => setAdding(false);
$('wp-undo').onclick = () => { map.pending.pop(); map.dirty = true; };
$('wp-apply').onclick = async () => {
  const s = app.states.get(app.selected);
  if (!map.pending.length) {
    showRejected('goal', { code: 'INVALID_GOAL', message: 'click at least one waypoint on the map', sent: false });
    return;
  }
  const start = s ? [[s.x[0], s.x[1]]] : [];
  const points = start.concat(map.pending).map(([x, y]) => `${x.toFixed(3)},${y.toFixed(3)}`).join(';');
  const v = $('wp-speed').value.trim() || '0.2';
  const a = await command('goal', { id: app.selected, goal: `path:waypoints:${points},v=${v}` });
  if (a.ok) setAdding(false);
};

connect();
