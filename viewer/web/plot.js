// The SMS's estimate of the gripper-tip height against the actual height (the world's truth
// `tip.z`), with the Kalman gain K and η on a second axis (uPlot).

import uPlot from 'uplot';

export class EstimatePlot {
  constructor(root, model, handlers) {
    this.root = root;
    this.model = model;
    this.handlers = handlers;   // {setTick(t)}
    this.tick = 0;
    this.plot = null;
    this.shown = -1;            // the model revision drawn
  }

  data() {
    const m = this.model;
    const rows = new Map();
    const row = (t) => {
      let r = rows.get(t);
      if (!r) rows.set(t, r = [t, null, null, null, null, null]);
      return r;
    };
    for (const e of m.estimates) {
      const r = row(e.tick);
      r[1] = e.tip_z; r[2] = e.measured_z; r[4] = e.gain; r[5] = e.eta;
    }
    for (const t of m.truth) {
      const z = t.data['tip.z'];
      if (typeof z === 'number') row(t.tick)[3] = z;
    }
    const sorted = [...rows.values()].sort((a, b) => a[0] - b[0]);
    return [0, 1, 2, 3, 4, 5].map((k) => sorted.map((r) => r[k]));
  }

  render() {
    if (this.shown === this.model.revision) return;
    this.shown = this.model.revision;
    const data = this.data();
    if (!data[0].length) {
      if (this.plot) { this.plot.destroy(); this.plot = null; }
      this.root.innerHTML = '<div class="none">No SMS estimate in this trace.</div>';
      return;
    }
    const hasTruth = data[3].some((v) => v !== null);
    if (this.plot && this.plot.hasTruth === hasTruth) {
      this.plot.setData(data);
      return;
    }
    if (this.plot) this.plot.destroy();
    this.root.innerHTML = '';
    const self = this;
    const opts = {
      width: Math.max(300, this.root.clientWidth),
      height: 300,
      scales: {x: {time: false}, k: {range: [0, 2]}},
      axes: [
        {label: 'tick'},
        {label: 'tip height (m)', size: 60},
        {label: 'K, η', scale: 'k', side: 1, grid: {show: false}},
      ],
      series: [
        {label: 'tick'},
        {label: 'estimate', stroke: '#1c7ed6', width: 2},
        {label: 'measured', stroke: '#868e96', width: 0, points: {show: true, size: 3, fill: '#868e96'}},
        {label: hasTruth ? 'actual (truth tip.z)' : 'actual (not in this trace)', stroke: '#212529', width: 1.5, dash: [6, 4]},
        {label: 'K', stroke: '#f08c00', width: 1.5, scale: 'k'},
        {label: 'η', stroke: '#2b8a3e', width: 1.5, scale: 'k'},
      ],
      legend: {live: true},
      cursor: {drag: {x: false, y: false}},
      hooks: {
        draw: [(u) => {
          const x = u.valToPos(self.tick, 'x', true);
          const g = u.ctx;
          g.save();
          g.strokeStyle = '#d33';
          g.lineWidth = 2;
          g.beginPath();
          g.moveTo(x, u.bbox.top);
          g.lineTo(x, u.bbox.top + u.bbox.height);
          g.stroke();
          g.restore();
        }],
      },
    };
    this.plot = new uPlot(opts, data, this.root);
    this.plot.hasTruth = hasTruth;
    this.plot.over.addEventListener('click', (ev) => {
      const r = this.plot.over.getBoundingClientRect();
      const t = Math.round(this.plot.posToVal(ev.clientX - r.left, 'x'));
      this.handlers.setTick(Math.max(0, Math.min(this.model.maxTick, t)));
    });
  }

  // The red line at the tick, and the legend's values there.
  setTick(tick) {
    this.tick = tick;
    if (!this.plot) return;
    this.plot.redraw(false, false);
    this.plot.setCursor({left: this.plot.valToPos(tick, 'x'), top: -10});
  }

  resize() {
    if (this.plot) this.plot.setSize({width: Math.max(300, this.root.clientWidth), height: 300});
  }
}
