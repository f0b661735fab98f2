// The viewer page of lida (docs/viewer.md): a trace embedded by `lida view`, or the events
// of a running agent streamed by `lida run --view` (live mode). Element ids and the URL hash
// options (#tick=N, #cycle=C, #panel=scene) are the page's interface for tests and links.

import 'uplot/dist/uPlot.min.css';
import './style.css';
import {TraceModel} from './trace.js';
import {Timeline} from './timeline.js';
import {renderCycle} from './detail.js';
import {EstimatePlot} from './plot.js';
import {SceneView} from './scene.js';

const $ = (id) => document.getElementById(id);
const config = JSON.parse($('lida-config').textContent || '{}');
const model = new TraceModel();
const hash = parseHash(location.hash);

const state = {tick: 0, cycle: null, playing: false, speed: 1, last: 0, carry: 0};
const handlers = {selectCycle, setTick};
const timeline = new Timeline($('timeline'), model, handlers);
const plot = new EstimatePlot($('estimate-plot'), model, handlers);
const scene = new SceneView($('scene'), model);

if (hash.panel === 'scene') document.body.classList.add('panel-scene');

function parseHash(text) {
  const out = {};
  for (const part of text.replace(/^#/, '').split('&')) {
    const [k, v] = part.split('=');
    if (k) out[decodeURIComponent(k)] = v === undefined ? '' : decodeURIComponent(v);
  }
  return out;
}

function setTick(tick, fromCycle = false) {
  tick = Math.max(0, Math.min(model.maxTick, Math.round(tick)));
  state.tick = tick;
  const s = $('scrubber');
  s.max = String(model.maxTick);
  s.value = String(tick);
  const dt = model.tickSeconds();
  $('tick-label').textContent = `tick ${tick}` + (dt ? ` · ${(tick * dt).toFixed(2)} s` : '') + ` · cycle ${model.cycleAt(tick)}`;
  timeline.setTick(tick);
  plot.setTick(tick);
  scene.setTick(tick);
  if (!fromCycle) {
    const c = model.cycleAt(tick);
    if (model.cycleIndex.has(c) && c !== state.cycle) selectCycle(c, false);
  }
}

function selectCycle(cycle, moveTick = true) {
  state.cycle = cycle;
  timeline.select(cycle);
  renderCycle($('cycle-detail'), model, cycle);
  if (moveTick) {
    const [start] = model.cycleSpan(cycle);
    setTick(start, true);
  }
}

function refresh() {
  timeline.render();
  plot.render();
  setTick(state.tick, true);
}

// Play: advances the tick at the speed chosen, 1× being real time when the trace has the
// world's time (truth "time"), else 60 ticks a second.
function frame(now) {
  if (!state.playing) return;
  const dt = model.tickSeconds() || 1 / 60;
  state.carry += ((now - state.last) / 1000) * state.speed / dt;
  state.last = now;
  const step = Math.floor(state.carry);
  if (step > 0) {
    state.carry -= step;
    if (state.tick >= model.maxTick) {
      if (!config.live) return setPlaying(false);
    } else setTick(state.tick + step);
  }
  requestAnimationFrame(frame);
}

function setPlaying(on) {
  state.playing = on;
  $('play').innerHTML = on ? '&#10074;&#10074; pause' : '&#9654; play';
  if (on) {
    if (state.tick >= model.maxTick && !config.live) setTick(0);
    state.last = performance.now();
    state.carry = 0;
    requestAnimationFrame(frame);
  }
}

$('play').addEventListener('click', () => setPlaying(!state.playing));
$('speed').addEventListener('change', (ev) => { state.speed = Number(ev.target.value); });
$('scrubber').addEventListener('input', (ev) => setTick(Number(ev.target.value)));
document.addEventListener('keydown', (ev) => {
  if (ev.target.tagName === 'INPUT' || ev.target.tagName === 'SELECT') return;
  if (ev.key === ' ') { ev.preventDefault(); setPlaying(!state.playing); }
  if (ev.key === 'ArrowRight') setTick(state.tick + 1);
  if (ev.key === 'ArrowLeft') setTick(state.tick - 1);
});
window.addEventListener('resize', () => { timeline.render(); plot.resize(); });

function ready() {
  const ms = performance.now();
  document.body.dataset.loadMs = ms.toFixed(0);
  $('status').textContent = `${model.events.length} events, ${model.cycles.length} cycles, ticks 0–${model.maxTick}` +
      ` · trace format version ${model.version} · ready in ${ms.toFixed(0)} ms`;
  document.body.dataset.ready = 'true';
}

function startFromHash() {
  if (hash.cycle !== undefined && model.cycleIndex.has(Number(hash.cycle))) selectCycle(Number(hash.cycle));
  else if (hash.tick !== undefined) setTick(Number(hash.tick));
  else if (model.cycles.length) selectCycle(model.cycles[0].cycle);
  else setTick(0);
}

if (!config.live) {
  const events = JSON.parse($('lida-trace').textContent || '[]');
  for (const e of events) model.add(e);
  if (config.title) document.title = config.title;
  timeline.render();
  plot.render();
  startFromHash();
  ready();
} else {
  startLive();
}

// Live mode: the events so far, then each new one, from `events` (server-sent events), and
// the run's state (`event: state`); the step buttons post to `control`.
function startLive() {
  $('live-controls').hidden = false;
  let pending = false;
  let shownMax = 0;
  let fromHash = hash.tick !== undefined || hash.cycle !== undefined;
  // The page follows the newest tick while its tick is the newest shown; a tick or cycle
  // chosen further back stays.
  const schedule = () => {
    if (pending) return;
    pending = true;
    requestAnimationFrame(() => {
      pending = false;
      const follow = state.tick >= shownMax;
      shownMax = model.maxTick;
      timeline.render();
      plot.render();
      if (fromHash && model.cycles.length) {
        fromHash = false;
        startFromHash();
      } else if (follow && !state.playing) setTick(model.maxTick);
      else setTick(state.tick, true);
    });
  };
  const source = new EventSource('events');
  source.onmessage = (msg) => {
    model.add(JSON.parse(msg.data));
    schedule();
  };
  source.addEventListener('state', (msg) => {
    const s = JSON.parse(msg.data);
    const el = $('live-state');
    el.dataset.tick = String(s.tick);
    el.dataset.cycle = String(s.cycle);
    el.dataset.waiting = String(!!s.waiting);
    el.dataset.ended = String(!!s.ended);
    el.textContent = `tick ${s.tick} · cycle ${s.cycle} · ` + (s.ended ? 'ended' : s.waiting ? 'waiting' : 'running');
    for (const id of ['btn-cycle', 'btn-tick', 'btn-continue', 'btn-pause']) $(id).disabled = !!s.ended;
    if (s.ended) source.close();
  });
  source.onopen = () => {
    if (document.body.dataset.ready !== 'true') {
      timeline.render();
      plot.render();
      setTick(0);
      ready();
    }
  };
  source.onerror = () => {
    if (source.readyState === EventSource.CLOSED) $('live-state').textContent += ' · disconnected';
  };
  const control = (command) => fetch('control', {method: 'POST', body: command, headers: {'Content-Type': 'text/plain'}})
    .then((r) => r.ok ? r.json() : r.text().then((t) => Promise.reject(new Error(t))))
    .catch((err) => { $('status').textContent = `control ${command}: ${err.message}`; });
  $('btn-cycle').addEventListener('click', () => control('cycle'));
  $('btn-tick').addEventListener('click', () => control('tick'));
  $('btn-continue').addEventListener('click', () => control('continue'));
  $('btn-pause').addEventListener('click', () => control('pause'));
}
