// Live plots of the selected instance over the last minute of simulated time, with Debian's
// dygraphs (the global Dygraph): u, omega, tau, energy and the controller's reported errors.
// The samples come from sleigh-web (its plot history, one per 0.1 s of simulated time).

const WINDOW = 60;        // [s] simulated
const REDRAW_MS = 250;    // at most 4 redraws a second

const SERIES = [
  { title: 'u [m/s]', keys: ['u'] },
  { title: 'ω [rad/s]', keys: ['omega'] },
  { title: 'τ [N m]', keys: ['tau'] },
  { title: 'energy [J]', keys: ['energy'] },
  { title: 'controller errors: speed (rel.), heading [rad], cross-track [m]',
    keys: ['speed_error', 'heading_error', 'cross_track'] },
];

export class Plots {
  constructor(container) {
    this.container = container;
    this.rows = [];   // [t, u, omega, tau, energy, speed_error, heading_error, cross_track]
    this.graphs = [];
    this.timer = null;
  }

  // Creates the charts the first time they are visible (dygraphs needs a laid-out container).
  ensure() {
    if (this.graphs.length || typeof Dygraph === 'undefined') return;
    for (const s of SERIES) {
      const cell = document.createElement('div');
      cell.className = 'plot-cell';
      const title = document.createElement('div');
      title.className = 'plot-title';
      title.textContent = s.title;
      title.title = s.title;
      const div = document.createElement('div');
      div.className = 'plot';
      cell.append(title, div);
      this.container.append(cell);
      const g = new Dygraph(div, [[0].concat(s.keys.map(() => null))], {
        labels: ['t'].concat(s.keys),
        legend: 'follow',
        axisLabelFontSize: 10,
        xAxisHeight: 16,
        yAxisLabelWidth: 44,
        connectSeparatedPoints: false,
        drawPoints: false,
        strokeWidth: 1.3,
        colors: ['#1f5fbf', '#c0542a', '#2f7d4a'],
      });
      this.graphs.push({ g, keys: s.keys });
    }
  }

  // The whole history of a newly selected instance.
  reset(samples) {
    this.rows = [];
    this.append(samples);
  }

  append(samples) {
    for (const p of samples) this.rows.push(p);
    if (this.rows.length) {
      const newest = this.rows[this.rows.length - 1].t;
      let drop = 0;
      while (drop < this.rows.length && this.rows[drop].t < newest - WINDOW) drop++;
      if (drop) this.rows.splice(0, drop);
    }
    if (!this.timer) this.timer = setTimeout(() => this.redraw(), REDRAW_MS);
  }

  redraw() {
    this.timer = null;
    this.ensure();
    for (const { g, keys } of this.graphs) {
      const data = this.rows.map((p) => [p.t].concat(keys.map((k) => (p[k] === null ? null : p[k]))));
      g.updateOptions({ file: data.length ? data : [[0].concat(keys.map(() => null))] });
    }
  }

  // Count of samples held (the browser test reads it).
  get size() { return this.rows.length; }
}
