// The selected cycle: what each module held then (the `summaries` after the broadcast) and
// what the cycle's events say: the coalitions that competed, the winner, the CSM, the
// behaviours instantiated and selected, the motor plan, the estimate.

import {TraceModel} from './trace.js';
import {fmt} from './timeline.js';

const EVENTS_SHOWN = 30;   // per module; the rest is counted

export function renderCycle(root, model, cycle) {
  root.replaceChildren();
  const at = model.cycleIndex.get(cycle);
  if (at === undefined) {
    root.append(div('cycle-winner', 'no cycle selected'));
    return;
  }
  const c = model.cycles[at];
  const bev = model.events[c.index];
  const b = bev.data || {};
  const [start, end] = model.cycleSpan(cycle);
  const events = model.eventsOf(cycle);
  const dt = model.tickSeconds();

  const head = document.createElement('div');
  head.textContent = `cycle ${cycle} · ticks ${start}–${end}` +
      (dt ? ` · t = ${(start * dt).toFixed(3)}–${((end + 1) * dt).toFixed(3)} s` : '');
  root.append(head);
  const winner = div('', '');
  winner.id = 'cycle-winner';
  winner.textContent = `winner: ${b.codelet || '?'} · activation ${fmt(b.activation)}` + (b.trigger ? ` · trigger ${b.trigger}` : '');
  root.append(winner);
  root.append(section('Broadcast content'), kvTable(b.content || {}));

  const coalitions = Array.isArray(b.coalitions) ? b.coalitions : coalitionEvents(model, c);
  root.append(section(`Coalitions that competed (${coalitions.length})`));
  if (coalitions.length) {
    root.append(table(['codelet', 'activation', 'content'], coalitions.map((k) => ({
      cells: [k.codelet, num(k.activation), compact(k.content)],
      winner: k.codelet === b.codelet && k.activation === b.activation,
    }))));
  } else root.append(none('none recorded'));

  const csm = model.lastBefore(c.index, 'csm_update');
  root.append(section('Current situational model at the broadcast'));
  root.append(csm ? kvTable(csm.data.csm || {}) : none('no csm_update before this broadcast'));
  const entered = events.filter((e) => e.event === 'csm_update');
  if (entered.length) {
    root.append(section('Entered the CSM during the cycle'), table(['tick', 'entered'],
        entered.map((e) => ({cells: [String(e.tick), (e.data.entered || []).join(', ')]}))));
  }
  const percepts = events.filter((e) => e.event === 'percept');
  if (percepts.length) {
    const last = percepts[percepts.length - 1];
    root.append(section(`Percepts (${percepts.length}; the last, tick ${last.tick})`), kvTable(last.data.nodes || last.data));
  }

  // What the episodic memories recalled when cued, and what was learned, when the agent has them.
  const recalls = events.filter((e) => e.event === 'local_association');
  if (recalls.length) {
    const answered = recalls.filter((e) => (e.data.labels || []).length).length;
    const recall = section(`Episodic recall during the cycle (${recalls.length} cues, ${answered} recalled)`);
    recall.id = 'episodic-recall';
    root.append(recall, table(['tick', 'memory', 'cue', 'recalled', 'reads'], recalls.map((e) => ({cells: [
      String(e.tick), e.module, (e.data.cue || []).join(', '), (e.data.labels || []).join(', ') || '—',
      `${e.data.iterations}${e.data.converged ? '' : ', not converged'}`]}))));
  }
  const learned = events.filter((e) => ['pam_learning', 'codelet_learning', 'scheme_learning'].includes(e.event));
  if (learned.length) {
    const h = section(`Learning during the cycle (${learned.length})`);
    h.id = 'learning';
    root.append(h, table(['tick', 'module', 'what', 'base level'], learned.map((e) => ({cells: [String(e.tick), e.module,
      ...learningCells(e)]}))));
  }

  const behaviours = events.filter((e) => e.event === 'behaviour_instantiated');
  root.append(section(`Behaviours instantiated (${behaviours.length})`));
  root.append(behaviours.length ? table(['scheme', 'action', 'activation'],
      behaviours.map((e) => ({cells: [e.data.scheme, e.data.action, num(e.data.activation)]}))) : none('none'));
  const selected = events.filter((e) => e.event === 'action_selected');
  root.append(section('Behaviour selected'));
  root.append(selected.length ? table(['tick', 'scheme', 'action', 'activation', 'threshold'],
      selected.map((e) => ({cells: [String(e.tick), e.data.scheme, e.data.action, num(e.data.activation), num(e.data.threshold)]})))
    : none('none'));

  root.append(section('Motor plan'));
  const plans = events.filter((e) => ['motor_plan', 'motor_state', 'motor_plan_done'].includes(e.event));
  const running = plans.length ? null : model.lastBefore(c.index, 'motor_plan');
  if (plans.length) {
    root.append(table(['tick', 'event', 'plan'], plans.map((e) => ({cells: [String(e.tick), e.event, compact(e.data)]}))));
  } else {
    root.append(running ? none(`still running: ${running.data.action || ''} (${running.data.scheme || ''}, from tick ${running.tick})`)
      : none('none'));
  }
  const est = TraceModel.lastAt(model.estimates, end);
  if (est) {
    root.append(section(`Estimate at tick ${est.tick}`), kvTable({
      'estimated tip z (m)': est.tip_z, 'measured z (m)': est.measured_z, 'gain K': est.gain, 'η': est.eta, plan: est.plan,
    }));
  }

  const summaries = model.summaries.get(cycle);
  root.append(section('Each module at this cycle'));
  if (summaries) {
    root.append(table(['module', 'summary'], Object.entries(summaries).map(([m, s]) => ({cells: [m, String(s)]}))));
  } else root.append(none('this trace has no module summaries (a trace of version 1)'));

  root.append(section(`The cycle's events (${events.length})`));
  const byModule = new Map();
  for (const e of events) {
    if (!byModule.has(e.module)) byModule.set(e.module, []);
    byModule.get(e.module).push(e);
  }
  for (const name of model.modules) {
    const list = byModule.get(name);
    if (!list) continue;
    const d = document.createElement('details');
    const s = document.createElement('summary');
    const kinds = [...new Set(list.map((e) => e.event))].join(', ');
    s.textContent = `${name}: ${list.length} (${kinds})`;
    d.append(s);
    d.addEventListener('toggle', () => {
      if (!d.open || d.childElementCount > 1) return;
      for (const e of list.slice(0, EVENTS_SHOWN)) {
        const p = document.createElement('pre');
        p.textContent = `${e.tick} ${e.event} ${JSON.stringify(e.data)}`;
        d.append(p);
      }
      if (list.length > EVENTS_SHOWN) d.append(none(`… ${list.length - EVENTS_SHOWN} more`));
    });
    root.append(d);
  }
}

// A trace of version 1 has no coalitions in its broadcasts: the `coalition` events between
// the previous broadcast and this one.
function coalitionEvents(model, c) {
  const out = [];
  for (let i = c.index - 1; i >= 0; --i) {
    const e = model.events[i];
    if (e.event === 'broadcast') break;
    if (e.event === 'coalition') out.unshift(e.data);
  }
  return out;
}

// A learning event as (what, base level): a PAM node's, a codelet's or a scheme's new base level.
function learningCells(e) {
  const d = e.data || {};
  if (e.event === 'pam_learning') return ['nodes', compact(d.nodes)];
  const change = `${fmt(d.before)} → ${fmt(d.base_level)}`;
  if (e.event === 'codelet_learning') return [`codelet ${d.codelet}`, change];
  return [`scheme ${d.scheme} (${d.outcome})`, change];
}

function section(text) {
  const h = document.createElement('h3');
  h.textContent = text;
  return h;
}

function div(cls, text) {
  const d = document.createElement('div');
  if (cls) d.className = cls;
  d.textContent = text;
  return d;
}

function none(text) {
  return div('none', text);
}

function num(v) {
  return {num: true, text: fmt(v)};
}

function compact(v) {
  if (v === null || v === undefined) return '';
  if (typeof v !== 'object') return String(v);
  return Object.entries(v).map(([k, x]) => `${k}: ${typeof x === 'number' ? +x.toFixed(4) : JSON.stringify(x)}`).join(', ');
}

function table(columns, rows) {
  const t = document.createElement('table');
  const h = t.createTHead().insertRow();
  for (const c of columns) {
    const th = document.createElement('th');
    th.textContent = c;
    h.append(th);
  }
  const body = t.createTBody();
  for (const r of rows) {
    const tr = body.insertRow();
    if (r.winner) tr.className = 'winner';
    for (const cell of r.cells) {
      const td = tr.insertCell();
      if (cell && typeof cell === 'object') {
        td.textContent = cell.text;
        if (cell.num) td.className = 'num';
      } else td.textContent = cell === undefined ? '' : String(cell);
    }
  }
  return t;
}

function kvTable(obj) {
  const entries = Object.entries(obj || {});
  if (!entries.length) return none('empty');
  return table(['', ''], entries.map(([k, v]) => ({cells: [k, typeof v === 'number' ? num(v) : compact(v)]})));
}
