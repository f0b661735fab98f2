// The trace as the page uses it: events indexed by cycle and by tick, built one event at a
// time so that the live page (events streamed by `lida run --view`) and the file page (the
// trace embedded by `lida view`) share it. Format: docs/trace_format.md.

export class TraceModel {
  constructor() {
    this.events = [];
    this.version = 1;        // 2 when the first line is the `trace` event
    this.agent = '';
    this.seed = null;
    this.maxTick = 0;
    this.modules = [];       // lanes: the summaries' (agent-file) order, else first appearance
    this.moduleSet = new Set();
    this.cycles = [];        // one per broadcast: {cycle, tick, index (of the broadcast event)}
    this.cycleIndex = new Map();   // cycle number → position in this.cycles
    this.byCycle = new Map();      // cycle number → its events
    this.summaries = new Map();    // cycle number → {module: summary}
    this.estimates = [];     // sms `estimate` events: {tick, tip_z, measured_z, gain, eta, plan}
    this.truth = [];         // world `truth` events: {tick, data}
    this.geometries = [];    // world `world_geometry` events: {tick, data}
    this.poses = [];         // world `world_pose` events: {tick, bodies}
    this.ordered = false;    // whether the lanes follow a summaries event's order
    this.revision = 0;       // bumped by every add()
  }

  add(e) {
    const index = this.events.length;
    this.events.push(e);
    this.revision++;
    if (e.tick > this.maxTick) this.maxTick = e.tick;
    const kind = e.event, data = e.data || {};
    if (kind === 'trace' && e.module === 'agent') {
      this.version = data.version || 2;
      this.agent = data.agent || this.agent;
      if (data.seed !== undefined) this.seed = data.seed;
      return;
    }
    if (kind === 'start' && e.module === 'agent') {
      this.agent = data.agent || this.agent;
      if (data.seed !== undefined) this.seed = data.seed;
    }
    this.addModule(e.module);
    let list = this.byCycle.get(e.cycle);
    if (!list) this.byCycle.set(e.cycle, list = []);
    list.push(index);
    switch (kind) {
      case 'broadcast':
        this.cycleIndex.set(e.cycle, this.cycles.length);
        this.cycles.push({cycle: e.cycle, tick: e.tick, index});
        break;
      case 'summaries': {
        const modules = data.modules || {};
        this.summaries.set(e.cycle, modules);
        // The agent file's order for the lanes, from the first summaries on; modules that
        // only other events name come after.
        if (!this.ordered) {
          const known = Object.keys(modules);
          this.modules = [...known, ...this.modules.filter((m) => !(m in modules))];
          known.forEach((m) => this.moduleSet.add(m));
          this.ordered = true;
        }
        break;
      }
      case 'estimate':
        this.estimates.push({tick: e.tick, tip_z: num(data.tip_z), measured_z: num(data.measured_z),
          gain: num(data.gain), eta: num(data.eta), plan: data.plan || ''});
        break;
      case 'truth':
        this.truth.push({tick: e.tick, data});
        break;
      case 'world_geometry':
        this.geometries.push({tick: e.tick, index, data});
        break;
      case 'world_pose':
        this.poses.push({tick: e.tick, index, bodies: data.bodies || {}});
        break;
    }
  }

  addModule(name) {
    if (!this.moduleSet.has(name)) {
      this.moduleSet.add(name);
      this.modules.push(name);
    }
  }

  // The cycle a tick lies in: the last broadcast at or before it (0: before the first).
  cycleAt(tick) {
    let lo = 0, hi = this.cycles.length - 1, found = -1;
    while (lo <= hi) {
      const mid = (lo + hi) >> 1;
      if (this.cycles[mid].tick <= tick) { found = mid; lo = mid + 1; } else hi = mid - 1;
    }
    return found < 0 ? 0 : this.cycles[found].cycle;
  }

  // The first and last tick of a cycle: from its broadcast to the tick before the next one
  // (the trace's last tick for the last cycle).
  cycleSpan(cycle) {
    const i = this.cycleIndex.get(cycle);
    if (i === undefined) return [0, this.cycles.length ? this.cycles[0].tick : this.maxTick];
    const start = this.cycles[i].tick;
    const next = this.cycles[i + 1];
    return [start, next ? Math.max(start, next.tick - 1) : Math.max(start, this.maxTick)];
  }

  eventsOf(cycle) {
    return (this.byCycle.get(cycle) || []).map((i) => this.events[i]);
  }

  // The last element of `list` (sorted by tick) whose tick is at most `tick`.
  static lastAt(list, tick) {
    let lo = 0, hi = list.length - 1, found = -1;
    while (lo <= hi) {
      const mid = (lo + hi) >> 1;
      if (list[mid].tick <= tick) { found = mid; lo = mid + 1; } else hi = mid - 1;
    }
    return found < 0 ? null : list[found];
  }

  // The last event of `kind` (optionally of `module`) before the event at `index`.
  lastBefore(index, kind, module) {
    for (let i = index - 1; i >= 0; --i) {
      const e = this.events[i];
      if (e.event === kind && (!module || e.module === module)) return e;
    }
    return null;
  }

  tickSeconds() {
    // From the truth's "time" channel when there is one.
    if (this.truth.length >= 2) {
      const a = this.truth[0], b = this.truth[this.truth.length - 1];
      if (typeof a.data.time === 'number' && typeof b.data.time === 'number' && b.tick > a.tick)
        return (b.data.time - a.data.time) / (b.tick - a.tick);
    }
    return null;
  }
}

function num(v) {
  return typeof v === 'number' && Number.isFinite(v) ? v : null;
}
