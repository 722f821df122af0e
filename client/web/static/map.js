// The top-down map: every instance's pose and heading, a fading trail, the reference of path
// goals (line, circle, waypoints), and the waypoints being clicked. World frame: x right, y up,
// metres; theta from the x axis, counter-clockwise. Zoom with the wheel (about the cursor), pan
// by dragging, click an instance to select it; "follow" keeps the selected one in the middle.

const TRAIL_SECONDS = 20;      // wall time a trail point lives (it fades out over this)
const TRAIL_SPACING_MS = 200;  // at most one trail point per instance per this much wall time
const PICK_PX = 14;            // a click this close to an instance selects it

// A stable colour per id (golden-angle hues).
export function colourOf(id) {
  let h = 0;
  for (const c of id) h = (h * 31 + c.charCodeAt(0)) >>> 0;
  return `hsl(${(h * 137.508) % 360}, 65%, 42%)`;
}

// 1, 2 or 5 times a power of ten, the first at least `min`.
function niceStep(min) {
  const p = Math.pow(10, Math.floor(Math.log10(min)));
  for (const m of [1, 2, 5, 10]) if (m * p >= min) return m * p;
  return 10 * p;
}

export class MapView {
  constructor(canvas, { onPick, onAddWaypoint, onCursor }) {
    this.canvas = canvas;
    this.ctx = canvas.getContext('2d');
    this.onPick = onPick;
    this.onAddWaypoint = onAddWaypoint;
    this.onCursor = onCursor;
    this.scale = 20;           // px per metre
    this.centre = { x: 0, y: 0 };  // world point at the canvas centre
    this.states = new Map();   // id -> State
    this.infos = new Map();    // id -> InstanceInfo
    this.trails = new Map();   // id -> [{x, y, w}] (w: wall ms)
    this.selected = '';
    this.follow = false;
    this.adding = false;       // clicks add waypoints
    this.pending = [];         // [[x, y]] clicked, not sent
    this.fitted = false;
    this.dirty = true;
    this.drag = null;
    this.bindInput();
    new ResizeObserver(() => this.resize()).observe(canvas);
    this.resize();
    const loop = () => {
      if (this.dirty) this.draw();
      requestAnimationFrame(loop);
    };
    requestAnimationFrame(loop);
  }

  resize() {
    const r = this.canvas.getBoundingClientRect();
    const dpr = window.devicePixelRatio || 1;
    this.canvas.width = Math.max(1, Math.round(r.width * dpr));
    this.canvas.height = Math.max(1, Math.round(r.height * dpr));
    this.ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    this.w = r.width;
    this.h = r.height;
    this.dirty = true;
  }

  // World [m] to CSS pixels of the canvas, and back.
  screenOf(x, y) {
    return { x: this.w / 2 + (x - this.centre.x) * this.scale, y: this.h / 2 - (y - this.centre.y) * this.scale };
  }
  worldOf(px, py) {
    return { x: this.centre.x + (px - this.w / 2) / this.scale, y: this.centre.y - (py - this.h / 2) / this.scale };
  }

  setCatalogue(infos) {
    this.infos = infos;
    for (const id of [...this.trails.keys()]) if (!infos.has(id)) this.trails.delete(id);
    this.dirty = true;
  }

  setStates(states, wallMs) {
    this.states = states;
    for (const [id, s] of states) {
      let trail = this.trails.get(id);
      if (!trail) this.trails.set(id, (trail = []));
      const last = trail[trail.length - 1];
      if (!last || wallMs - last.w >= TRAIL_SPACING_MS) trail.push({ x: s.x[0], y: s.x[1], w: wallMs });
      while (trail.length && wallMs - trail[0].w > TRAIL_SECONDS * 1000) trail.shift();
    }
    if (!this.fitted && states.size) this.fit();
    if (this.follow && states.has(this.selected)) {
      const s = states.get(this.selected);
      this.centre = { x: s.x[0], y: s.x[1] };
    }
    this.dirty = true;
  }

  // Every instance and every path goal in view, with a margin.
  fit() {
    const xs = [], ys = [];
    for (const s of this.states.values()) { xs.push(s.x[0]); ys.push(s.x[1]); }
    for (const info of this.infos.values()) {
      const p = info.goal && info.goal.path;
      if (!p) continue;
      if (p.kind === 'circle') { xs.push(p.cx - p.radius, p.cx + p.radius); ys.push(p.cy - p.radius, p.cy + p.radius); }
      if (p.kind === 'waypoints') for (const [x, y] of p.points) { xs.push(x); ys.push(y); }
    }
    if (!xs.length) return;
    const [x0, x1, y0, y1] = [Math.min(...xs), Math.max(...xs), Math.min(...ys), Math.max(...ys)];
    this.centre = { x: (x0 + x1) / 2, y: (y0 + y1) / 2 };
    const span = Math.max(x1 - x0, y1 - y0, 4);
    this.scale = Math.min(this.w, this.h) / (span * 1.3);
    this.fitted = true;
    this.dirty = true;
  }

  bindInput() {
    const c = this.canvas;
    c.addEventListener('wheel', (e) => {
      e.preventDefault();
      const before = this.worldOf(e.offsetX, e.offsetY);
      this.scale = Math.min(5000, Math.max(0.05, this.scale * Math.exp(-e.deltaY * 0.0015)));
      const after = this.worldOf(e.offsetX, e.offsetY);
      this.centre.x += before.x - after.x;
      this.centre.y += before.y - after.y;
      this.dirty = true;
    }, { passive: false });
    c.addEventListener('mousedown', (e) => { this.drag = { x: e.offsetX, y: e.offsetY, moved: false }; });
    c.addEventListener('mousemove', (e) => {
      const p = this.worldOf(e.offsetX, e.offsetY);
      if (this.onCursor) this.onCursor(p);
      if (!this.drag) return;
      const dx = e.offsetX - this.drag.x, dy = e.offsetY - this.drag.y;
      if (!this.drag.moved && Math.hypot(dx, dy) < 4) return;
      this.drag.moved = true;
      this.centre.x -= dx / this.scale;
      this.centre.y += dy / this.scale;
      this.drag.x = e.offsetX;
      this.drag.y = e.offsetY;
      this.follow = false;
      document.getElementById('follow').checked = false;
      this.dirty = true;
    });
    window.addEventListener('mouseup', (e) => {
      const d = this.drag;
      this.drag = null;
      if (!d || d.moved || e.target !== c) return;
      const p = this.worldOf(e.offsetX, e.offsetY);
      if (this.adding) {
        this.onAddWaypoint(p);
        return;
      }
      let best = '', bestD = PICK_PX;
      for (const [id, s] of this.states) {
        const q = this.screenOf(s.x[0], s.x[1]);
        const dist = Math.hypot(q.x - e.offsetX, q.y - e.offsetY);
        if (dist < bestD) { best = id; bestD = dist; }
      }
      if (best) this.onPick(best);
    });
  }

  draw() {
    this.dirty = false;
    const g = this.ctx;
    g.clearRect(0, 0, this.w, this.h);
    this.drawGrid(g);
    for (const [id, info] of this.infos) this.drawGoal(g, info, colourOf(id), id === this.selected);
    const now = performance.timeOrigin + performance.now();
    for (const [id, trail] of this.trails) this.drawTrail(g, trail, colourOf(id), now);
    this.drawPending(g);
    const labels = this.states.size <= 60;
    for (const [id, s] of this.states) this.drawSleigh(g, id, s, labels || id === this.selected);
  }

  drawGrid(g) {
    const step = niceStep(60 / this.scale);
    const tl = this.worldOf(0, 0), br = this.worldOf(this.w, this.h);
    g.lineWidth = 1;
    g.font = '11px system-ui, sans-serif';
    g.fillStyle = '#8a90a0';
    for (let x = Math.ceil(tl.x / step) * step; x <= br.x; x += step) {
      const p = this.screenOf(x, 0);
      g.strokeStyle = Math.abs(x) < step / 2 ? '#b8bfcc' : '#e6e8ee';
      g.beginPath(); g.moveTo(p.x, 0); g.lineTo(p.x, this.h); g.stroke();
      g.fillText(`${+x.toFixed(6)}`, p.x + 2, this.h - 4);
    }
    for (let y = Math.ceil(br.y / step) * step; y <= tl.y; y += step) {
      const p = this.screenOf(0, y);
      g.strokeStyle = Math.abs(y) < step / 2 ? '#b8bfcc' : '#e6e8ee';
      g.beginPath(); g.moveTo(0, p.y); g.lineTo(this.w, p.y); g.stroke();
      g.fillText(`${+y.toFixed(6)}`, 3, p.y - 2);
    }
    g.fillText(`grid ${step} m`, this.w - 70, 16);
  }

  drawGoal(g, info, colour, selected) {
    const goal = info.goal;
    if (!goal || goal.kind !== 'path' || !goal.path) return;
    const p = goal.path;
    g.save();
    g.strokeStyle = colour;
    g.globalAlpha = selected ? 0.9 : 0.45;
    g.lineWidth = selected ? 2 : 1.5;
    g.setLineDash([6, 4]);
    g.beginPath();
    if (p.kind === 'line') {
      const far = 2 * Math.hypot(this.w, this.h) / this.scale + Math.hypot(p.x0 - this.centre.x, p.y0 - this.centre.y);
      const a = this.screenOf(p.x0 - far * Math.cos(p.direction), p.y0 - far * Math.sin(p.direction));
      const b = this.screenOf(p.x0 + far * Math.cos(p.direction), p.y0 + far * Math.sin(p.direction));
      g.moveTo(a.x, a.y);
      g.lineTo(b.x, b.y);
    } else if (p.kind === 'circle') {
      const c = this.screenOf(p.cx, p.cy);
      g.arc(c.x, c.y, p.radius * this.scale, 0, 2 * Math.PI);
    } else if (p.kind === 'waypoints') {
      p.points.forEach(([x, y], i) => {
        const q = this.screenOf(x, y);
        if (i === 0) g.moveTo(q.x, q.y); else g.lineTo(q.x, q.y);
      });
    }
    g.stroke();
    if (p.kind === 'waypoints') {
      g.setLineDash([]);
      g.fillStyle = colour;
      for (const [x, y] of p.points) {
        const q = this.screenOf(x, y);
        g.beginPath(); g.arc(q.x, q.y, 3.5, 0, 2 * Math.PI); g.fill();
      }
    }
    g.restore();
  }

  // Older points fainter: the trail in a few bands of age, each one path.
  drawTrail(g, trail, colour, now) {
    if (trail.length < 2) return;
    const bands = 5;
    g.save();
    g.strokeStyle = colour;
    g.lineWidth = 2;
    g.lineJoin = 'round';
    for (let b = 0; b < bands; b++) {
      const newest = (TRAIL_SECONDS * 1000 * b) / bands, oldest = (TRAIL_SECONDS * 1000 * (b + 1)) / bands;
      g.globalAlpha = 0.7 * (1 - b / bands);
      g.beginPath();
      let open = false;
      for (let i = 1; i < trail.length; i++) {
        const age = now - trail[i].w;
        if (age < newest || age > oldest) { open = false; continue; }
        const a = this.screenOf(trail[i - 1].x, trail[i - 1].y), c = this.screenOf(trail[i].x, trail[i].y);
        if (!open) { g.moveTo(a.x, a.y); open = true; }
        g.lineTo(c.x, c.y);
      }
      g.stroke();
    }
    g.restore();
  }

  drawPending(g) {
    if (!this.adding) return;
    const s = this.states.get(this.selected);
    const pts = (s ? [[s.x[0], s.x[1]]] : []).concat(this.pending);
    g.save();
    g.strokeStyle = '#d98a00';
    g.fillStyle = '#d98a00';
    g.lineWidth = 2;
    g.setLineDash([3, 3]);
    g.beginPath();
    pts.forEach(([x, y], i) => {
      const q = this.screenOf(x, y);
      if (i === 0) g.moveTo(q.x, q.y); else g.lineTo(q.x, q.y);
    });
    g.stroke();
    g.setLineDash([]);
    g.font = 'bold 11px system-ui, sans-serif';
    this.pending.forEach(([x, y], i) => {
      const q = this.screenOf(x, y);
      g.beginPath(); g.arc(q.x, q.y, 5, 0, 2 * Math.PI); g.fill();
      g.fillText(String(i + 1), q.x + 7, q.y - 6);
    });
    g.restore();
  }

  // A sleigh: a triangle along its heading (theta), 14 px long whatever the zoom.
  drawSleigh(g, id, s, label) {
    const q = this.screenOf(s.x[0], s.x[1]);
    const th = s.x[2];
    const c = Math.cos(th), sn = Math.sin(th);
    const len = 14, half = 6;
    // Screen y points down: a world direction (c, s) is (c, -s) on screen.
    const tip = { x: q.x + len * 0.6 * c, y: q.y - len * 0.6 * sn };
    const l = { x: q.x - len * 0.4 * c - half * sn, y: q.y + len * 0.4 * sn - half * c };
    const r = { x: q.x - len * 0.4 * c + half * sn, y: q.y + len * 0.4 * sn + half * c };
    g.save();
    if (id === this.selected) {
      g.strokeStyle = '#1d2330';
      g.lineWidth = 1.5;
      g.beginPath(); g.arc(q.x, q.y, 13, 0, 2 * Math.PI); g.stroke();
    }
    g.fillStyle = s.status === 'fault' ? '#b0301f' : colourOf(id);
    g.beginPath(); g.moveTo(tip.x, tip.y); g.lineTo(l.x, l.y); g.lineTo(r.x, r.y); g.closePath(); g.fill();
    if (label) {
      g.fillStyle = '#1d2330';
      g.font = '11px system-ui, sans-serif';
      g.fillText(id, q.x + 10, q.y + 14);
    }
    g.restore();
  }
}
