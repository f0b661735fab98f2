// The timeline of cognitive cycles: a row of `.cycle` elements (one per broadcast, placed by
// tick) above one lane per module, where each event is a mark at its tick.

const LANE = 16;
const KIND_COLOURS = {
  broadcast: '#d9480f', coalition: '#f08c00', percept: '#2b8a3e', csm_update: '#5c940d',
  behaviour_instantiated: '#1971c2', action_selected: '#1864ab', motor_plan: '#862e9c',
  motor_state: '#9c36b5', motor_command: '#ae3ec9', motor_plan_done: '#6741d9', estimate: '#0b7285',
  trial_eta: '#0c8599', sensed: '#868e96', truth: '#adb5bd', world_pose: '#ced4da', summaries: '#495057',
};

function colourOf(kind) {
  if (KIND_COLOURS[kind]) return KIND_COLOURS[kind];
  let h = 0;
  for (const c of kind) h = (h * 31 + c.charCodeAt(0)) >>> 0;
  return `hsl(${h % 360} 55% 45%)`;
}

export class Timeline {
  constructor(root, model, handlers) {
    this.root = root;
    this.model = model;
    this.handlers = handlers;   // {selectCycle(c), setTick(t)}
    this.selected = null;
    this.tick = 0;
    root.innerHTML = '';
    this.labels = el('div', 'lane-labels');
    this.track = el('div', 'track');
    this.cyclesRow = el('div', 'cycles');
    this.canvas = el('canvas', 'lanes');
    this.cursor = el('div', 'cursor');
    this.track.append(this.cyclesRow, this.canvas, this.cursor);
    root.append(this.labels, this.track);
    this.cyclesRow.addEventListener('click', (ev) => {
      const c = ev.target.closest('.cycle');
      if (c) this.handlers.selectCycle(Number(c.dataset.cycle));
    });
    this.canvas.addEventListener('click', (ev) => {
      const r = this.canvas.getBoundingClientRect();
      this.handlers.setTick(Math.max(0, Math.min(this.model.maxTick, Math.floor((ev.clientX - r.left) / this.px))));
    });
    this.drawnCycles = 0;
    this.px = 1;
  }

  render() {
    const m = this.model;
    const width = Math.max(200, this.root.clientWidth - 150);
    const px = Math.max(3, Math.min(40, width / (m.maxTick + 1)));
    const relayout = px !== this.px;
    this.px = px;
    const total = Math.ceil(px * (m.maxTick + 1));
    this.cyclesRow.style.width = total + 'px';
    if (this.labels.childElementCount !== m.modules.length || relayout) {
      this.labels.replaceChildren(...m.modules.map((name) => {
        const d = el('div', 'lane-label');
        d.textContent = name;
        d.title = name;
        return d;
      }));
    }
    // The cycles: rebuilt when the scale changed, else only the new ones (live) and the last
    // one, whose end moves as ticks come.
    if (relayout) {
      this.cyclesRow.replaceChildren();
      this.drawnCycles = 0;
    }
    if (this.drawnCycles > 0) this.cyclesRow.lastChild.remove(), this.drawnCycles--;
    const frag = document.createDocumentFragment();
    for (let i = this.drawnCycles; i < m.cycles.length; ++i) frag.append(this.cycleElement(m.cycles[i]));
    this.cyclesRow.append(frag);
    this.drawnCycles = m.cycles.length;
    this.drawLanes(total);
    this.markSelected();
    this.moveCursor();
  }

  cycleElement(c) {
    const m = this.model;
    const [start, end] = m.cycleSpan(c.cycle);
    const b = m.events[c.index].data || {};
    const d = el('div', 'cycle');
    d.dataset.cycle = String(c.cycle);
    d.style.left = (start * this.px) + 'px';
    d.style.width = Math.max(2, (end - start + 1) * this.px - 1) + 'px';
    d.textContent = (end - start + 1) * this.px > 70 ? `${c.cycle} ${b.codelet || ''}` : String(c.cycle);
    d.title = `cycle ${c.cycle} · ticks ${start}–${end} · ${b.codelet || '?'} (${fmt(b.activation)})`;
    return d;
  }

  drawLanes(total) {
    const m = this.model;
    const dpr = window.devicePixelRatio || 1;
    const h = Math.max(1, m.modules.length) * LANE;
    this.canvas.width = Math.ceil(total * dpr);
    this.canvas.height = Math.ceil(h * dpr);
    this.canvas.style.width = total + 'px';
    this.canvas.style.height = h + 'px';
    const g = this.canvas.getContext('2d');
    g.setTransform(dpr, 0, 0, dpr, 0, 0);
    const lane = new Map(m.modules.map((name, i) => [name, i]));
    m.modules.forEach((_, i) => {
      g.fillStyle = i % 2 ? '#f4f6f9' : '#fbfcfd';
      g.fillRect(0, i * LANE, total, LANE);
    });
    g.fillStyle = '#b9c6dc';
    for (const c of m.cycles) g.fillRect(c.tick * this.px, 0, 1, h);
    const w = Math.max(1.5, this.px - 1);
    // One colour at a time: far fewer state changes than event by event.
    const byColour = new Map();
    for (const e of m.events) {
      const i = lane.get(e.module);
      if (i === undefined) continue;
      const colour = colourOf(e.event);
      let list = byColour.get(colour);
      if (!list) byColour.set(colour, list = []);
      list.push(e.tick * this.px, i * LANE + 3);
    }
    for (const [colour, xy] of byColour) {
      g.fillStyle = colour;
      for (let k = 0; k < xy.length; k += 2) g.fillRect(xy[k], xy[k + 1], w, LANE - 6);
    }
  }

  select(cycle) {
    this.selected = cycle;
    this.markSelected();
  }

  markSelected() {
    const old = this.cyclesRow.querySelector('.cycle.selected');
    if (old) old.classList.remove('selected');
    if (this.selected === null) return;
    const now = this.cyclesRow.querySelector(`.cycle[data-cycle="${this.selected}"]`);
    if (now) now.classList.add('selected');
  }

  setTick(tick) {
    this.tick = tick;
    this.moveCursor();
  }

  moveCursor() {
    const x = this.tick * this.px + this.px / 2 - 1;
    this.cursor.style.left = x + 'px';
    // Keep the cursor in view while playing or scrubbing.
    const t = this.track;
    if (x < t.scrollLeft || x > t.scrollLeft + t.clientWidth - 10) t.scrollLeft = Math.max(0, x - t.clientWidth / 2);
  }
}

function el(tag, cls) {
  const d = document.createElement(tag);
  if (cls) d.className = cls;
  return d;
}

export function fmt(v, digits = 3) {
  return typeof v === 'number' ? v.toFixed(digits) : v === null || v === undefined ? '–' : String(v);
}
