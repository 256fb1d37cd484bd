// aftc dashboard page: plots of the decimated stream (live) or of a recorded run (replay),
// the health table and the controls. Charts: Debian's dygraphs (min/mean/max per bucket as
// custom bars, so that a one-sample spike still shows).
'use strict';
const token = new URLSearchParams(location.search).get('token');
const $ = (id) => document.getElementById(id);
const PLOTS = [
  { title: 'fault front [N]', series: ['f_f', 'fhat_f'], labels: ['f', 'f-hat'] },
  { title: 'fault rear [N]', series: ['f_r', 'fhat_r'], labels: ['f', 'f-hat'] },
  { title: 'suspension deflection [m]', series: ['defl_f', 'defl_r'], labels: ['front', 'rear'] },
  { title: "body accelerations: zs'' [m/s²], phi'' [rad/s²]", series: ['zs_ddot', 'phi_ddot'], labels: ["zs''", "phi''"] },
  { title: 'forces front [N]', series: ['u_f', 'uN_f', 'uC_f'], labels: ['u', 'uN', 'uC'] },
  { title: 'forces rear [N]', series: ['u_r', 'uN_r', 'uC_r'], labels: ['u', 'uN', 'uC'] },
  { title: 'loop round trip, sample to command at the plant [µs]', series: ['round_trip_us'], labels: ['round trip'], roundTrip: true },
];
let config = null, charts = [], rows = [], windowS = 10, source = null, redrawPending = false, rangeFromZoom = false;
// replay: the newest case request (an older answer arriving later is dropped) and the case plotted
let caseRequest = 0, shownCase = null;

function api(path, options = {}) {
  options.headers = Object.assign({ 'Content-Type': 'application/json' }, options.headers || {});
  if (token) options.headers.Authorization = 'Bearer ' + token;
  return fetch(path, options).then(async (r) => ({ status: r.status, body: await r.json().catch(() => ({})) }));
}

// A server row [t, count, late, min0, mean0, max0, ...] as one chart's data row.
function chartRow(row, plot) {
  const out = [row[0]];
  for (const name of plot.series) {
    const c = 3 + 3 * config.channels.indexOf(name);
    out.push(row[c] === null ? null : [row[c], row[c + 1], row[c + 2]]);
  }
  return out;
}

function makeCharts(live) {
  $('plots').innerHTML = '';
  charts = PLOTS.filter((p) => !p.roundTrip || config.round_trip).map((plot, i) => {
    const box = document.createElement('div');
    box.innerHTML = `<div class="plot-title">${plot.title}</div><div class="plot" id="plot-${i}"></div>`;
    $('plots').appendChild(box);
    const g = new Dygraph(box.lastChild, [[0].concat(plot.series.map(() => null))], {
      labels: ['t'].concat(plot.labels), customBars: true, xlabel: 't [s]', legend: 'always',
      labelsSeparateLines: false, animatedZooms: false,
      zoomCallback: live ? null : (lo, hi) => zoomTo(lo, hi, g),
    });
    g.plot = plot;
    return g;
  });
}

function redraw(dateWindow) {
  for (const g of charts) {
    const opts = { file: rows.length ? rows.map((r) => chartRow(r, g.plot)) : [[0].concat(g.plot.series.map(() => null))] };
    if (dateWindow !== undefined) {
      opts.dateWindow = dateWindow;
      opts.valueRange = null;  // new data for a new range: the y axis fits it again
    }
    g.updateOptions(opts);
  }
  showClock();
}

// The header's clock: the time of the newest row.
function showClock() {
  if (rows.length) $('clock').textContent = `t = ${rows[rows.length - 1][0].toFixed(2)} s`;
}

// Redraws of the live plots: at most 10 per second, and never more than a quarter of the page's
// time (the gap grows with the cost of the last redraw), so that on a busy machine the page stays
// responsive to its controls instead of redrawing every pushed batch.
const MIN_REDRAW_GAP_MS = 100;
const redrawStats = { count: 0, lastMs: 0, lastEnd: 0 };
function scheduleRedraw() {
  if (redrawPending) return;
  redrawPending = true;
  const gap = Math.max(MIN_REDRAW_GAP_MS, 3 * redrawStats.lastMs);
  setTimeout(() => requestAnimationFrame(() => {
    redrawPending = false;
    const start = performance.now();
    redraw();
    redrawStats.lastEnd = performance.now();
    redrawStats.lastMs = redrawStats.lastEnd - start;
    redrawStats.count++;
  }), Math.max(0, redrawStats.lastEnd + gap - performance.now()));
}

// ---------------------------------------------------------------- live
function connect() {
  if (source) source.close();
  rows = [];
  const url = `/api/stream?window=${windowS}` + (token ? `&token=${encodeURIComponent(token)}` : '');
  source = new EventSource(url);
  source.onopen = () => { $('link').textContent = 'streaming'; $('link').className = 'good'; };
  source.onerror = () => { $('link').textContent = 'stream lost, reconnecting'; $('link').className = 'bad'; };
  source.addEventListener('buckets', (ev) => {
    const b = JSON.parse(ev.data);
    if (b.reset) rows = [];
    rows.push(...b.rows);
    const last = rows.length ? rows[rows.length - 1][0] : 0;
    let drop = 0;
    while (drop < rows.length && rows[drop][0] < last - windowS) drop++;
    if (drop) rows.splice(0, drop);
    showClock();  // at once: the plots may wait for their redraw
    scheduleRedraw();
  });
  source.addEventListener('health', (ev) => showHealth(JSON.parse(ev.data)));
}

function cell(text, cls) {
  const td = document.createElement('td');
  td.textContent = text;
  if (cls) td.className = cls;
  return td;
}

/// "rear stuck -700 N, 12 commands limited": one actuator's isolated kind (its factor or stuck
/// force) and how many of its commands the actuator's limits clipped.
function isolationText(side, s) {
  let t = `${side} ${s.kind}`;
  if (s.kind === 'loss') t += ` ${s.effectiveness.toFixed(2)}`;
  if (s.kind === 'stuck') t += ` ${s.stuck_force_n.toFixed(0)} N`;
  if (s.limited_commands > 0) t += ` (${s.limited_commands} commands limited)`;
  return t;
}

/// "preview active, confidence 0.99, 72.0 km/h (measured 71.8)": the wheelbase preview's state
/// (why it is withheld, if it is), its estimator's confidence and the speed it believes.
function previewText(v) {
  let t = `preview ${v.state}, confidence ${v.confidence.toFixed(2)}, ${(3.6 * v.speed_believed_m_s).toFixed(1)} km/h`;
  if (v.speed_measured_m_s > 0) t += ` (measured ${(3.6 * v.speed_measured_m_s).toFixed(1)})`;
  return t;
}

function showHealth(h) {
  const body = $('health').tBodies[0];
  body.innerHTML = '';
  const comps = h.components || {};
  for (const name of Object.keys(comps).sort()) {
    const c = comps[name];
    const tr = document.createElement('tr');
    tr.id = 'row-' + name;
    tr.className = c.alive ? 'alive' : 'dead';
    [cell(name), cell(c.alive ? 'yes' : 'DEAD', 'alive'), cell(c.host), cell(c.pid), cell(c.security_subject ? 'yes' : 'no'),
      cell(c.state), cell(c.loop_rate_hz.toFixed(1)), cell(`${c.deadline_missed_reader}/${c.deadline_missed_writer}`),
      cell(c.late_commands), cell(c.rejected_inputs), cell(c.detail, 'detail')].forEach((td) => tr.appendChild(td));
    body.appendChild(tr);
  }
  const p = comps.plant, k = comps.controller;
  const parts = [];
  if (p) parts.push(`fault ${p.fault_n[0].toFixed(1)} N / ${p.fault_n[1].toFixed(1)} N (front/rear)`);
  if (p && p.last_fault_command.id) parts.push(`last fault command '${p.last_fault_command.id}' ${p.last_fault_command.accepted ? 'accepted' : 'REJECTED: ' + p.last_fault_command.reason}`);
  if (k) parts.push(`controller ${['passive', 'I', 'II'][k.controller_type]}, compensation ${['auto', 'on', 'off'][k.compensation_mode]} (${k.compensation_on ? 'ON' : 'off'})`);
  if (k && k.isolation) parts.push('isolation ' + ['front', 'rear'].map((side) => isolationText(side, k.isolation[side])).join(', '));
  if (k && k.preview && (k.preview.state !== 'off' || k.preview.speed_believed_m_s > 0)) parts.push(previewText(k.preview));
  $('vehicle').textContent = parts.join('; ');
}

function showResult(r) {
  $('result').textContent = r.body.message || r.body.error || `HTTP ${r.status}`;
  $('result').className = r.status === 200 ? 'ok' : 'error';
}

function faultBody(form, clear) {
  const body = { actuator: form.actuator.value };
  if (!clear) {
    body.kind = form.kind.value;
    body.unit = form.unit.value;
    const v = form.value.value.trim();
    body.value = v === '' ? 0 : (isNaN(Number(v)) ? v : Number(v));  // a non-number goes as text: the server says why
  }
  const at = form.at.value.trim();
  if (at !== '') body.at = isNaN(Number(at)) ? at : Number(at);
  return JSON.stringify(body);
}

function setupControls() {
  const form = $('inject-form');
  form.addEventListener('submit', (ev) => {
    ev.preventDefault();
    $('result').textContent = 'sending...';
    api('/api/inject', { method: 'POST', body: faultBody(form, false) }).then(showResult);
  });
  $('clear').addEventListener('click', () => api('/api/clear', { method: 'POST', body: faultBody(form, true) }).then(showResult));
  $('mode-form').addEventListener('submit', (ev) => {
    ev.preventDefault();
    const f = ev.target, body = {};
    if (f.controller.value) body.controller = f.controller.value;
    if (f.compensation.value) body.compensation = f.compensation.value;
    if (f.preview.value) body.preview = f.preview.value;
    const v = f.speed_kmh.value.trim();
    if (v !== '') body.speed_kmh = isNaN(Number(v)) ? v : Number(v);  // a non-number goes as text: the server says why
    api('/api/mode', { method: 'POST', body: JSON.stringify(body) }).then(showResult);
  });
}

// ---------------------------------------------------------------- replay
function loadCase(t0, t1, keepWindow) {
  const name = $('case').value;
  const q = `/api/case?name=${encodeURIComponent(name)}&points=1000` + (t1 > t0 ? `&t0=${t0}&t1=${t1}` : '');
  const request = ++caseRequest;
  api(q).then((r) => {
    if (request !== caseRequest) return;  // a newer case or zoom was asked for since
    if (r.status !== 200) return showResult(r);
    rows = r.body.rows;
    shownCase = name;
    redraw(keepWindow ? [r.body.t0, r.body.t1] : null);
  });
}

function zoomTo(lo, hi, from) {
  if (rangeFromZoom) return;
  rangeFromZoom = true;
  for (const g of charts) if (g !== from) g.updateOptions({ dateWindow: [lo, hi] });
  rangeFromZoom = false;
  loadCase(lo, hi, true);  // finer buckets for the zoomed range
}

function showReport(report) {
  const cols = [['name', (c) => c.name], ['controller', (c) => c.controller], ['fault', (c) => c.fault],
    ['compensation', (c) => c.compensation], ['status', (c) => c.status]];
  for (const k of ['zs_ddot', 'defl_f', 'defl_r', 'u_f', 'u_r']) cols.push([`rms ${k}`, (c) => c.rms[k].toPrecision(4)]);
  cols.push(['f-hat error % (f/r)', (c) => ['front', 'rear'].map((s) => {
    const e = c.fault_estimation[s].error_percent_of_rms;
    return e === null || e === undefined ? '–' : Number(e).toFixed(1);
  }).join(' / ')]);
  const head = document.createElement('tr');
  cols.forEach(([n]) => head.appendChild(Object.assign(document.createElement('th'), { textContent: n })));
  $('report').tHead.appendChild(head);
  for (const c of report.cases) {
    const tr = document.createElement('tr');
    cols.forEach(([, f]) => tr.appendChild(cell(f(c))));
    $('report').tBodies[0].appendChild(tr);
    $('case').appendChild(Object.assign(document.createElement('option'), { textContent: c.name, value: c.name }));
  }
}

// ---------------------------------------------------------------- start
api('/api/config').then((r) => {
  if (r.status !== 200) return ($('mode').textContent = r.body.error || `HTTP ${r.status}`);
  config = r.body;
  const live = config.mode === 'live';
  $('mode').textContent = live ? (config.read_only ? 'live (read-only)' : 'live') : `replay of ${config.run_dir}`;
  makeCharts(live);
  if (live) {
    $('controls').hidden = config.read_only;
    if (!config.read_only) setupControls();
    $('window').addEventListener('change', (ev) => { windowS = Number(ev.target.value); connect(); });
    connect();
  } else {
    $('window-box').hidden = true;
    $('health-box').hidden = true;
    $('link').hidden = true;
    $('case-box').hidden = false;
    $('report-box').hidden = false;
    api('/api/report').then((rep) => {
      showReport(rep.body);
      $('case').addEventListener('change', () => loadCase(0, 0, false));
      loadCase(0, 0, false);
    });
  }
});
