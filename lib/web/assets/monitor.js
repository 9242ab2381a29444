// The web view of `ddmr monitor --web`: reads JSON messages from the monitor's WebSocket
// (/ws; their fields are lib/web/src/json_messages.cpp's) and draws the fleet and the
// selected robot on canvases. No framework, no build step, nothing from elsewhere.
// Read-only: it sends nothing.
'use strict';

const COLUMNS = ['t_s', 'x_m', 'y_m', 'ref_x_m', 'ref_y_m', 'e_x_m', 'e_y_m', 'e_theta_rad', 'e_m',
  'kp', 'ki', 'kd', 'wheel_left_cmd_rad_s', 'wheel_right_cmd_rad_s', 'wheel_left_rad_s',
  'wheel_right_rad_s'];
const MAX_POINTS = 20000;  // per robot; beyond, every other point is kept
const DEG = 180 / Math.PI;

const robots = new Map();  // id -> {roster, state, stats, event, trace}
let selected = null;       // robot id chosen by a click, or the first live one
let dirty = true;

function robot(id) {
  let r = robots.get(id);
  if (!r) {
    const trace = {};
    for (const c of COLUMNS) trace[c] = [];
    r = { roster: null, state: null, stats: null, event: null, trace };
    robots.set(id, r);
  }
  return r;
}

function append(trace, s) {
  const t = trace.t_s;
  if (t.length > 0 && s.t_s < t[t.length - 1]) {  // a new run with this id
    for (const c of COLUMNS) trace[c] = [];
  }
  for (const c of COLUMNS) trace[c].push(s[c]);
  if (trace.t_s.length > MAX_POINTS) {
    for (const c of COLUMNS) trace[c] = trace[c].filter((_, i) => i % 2 === 0);
  }
}

function onMessage(m) {
  switch (m.type) {
    case 'state': { const r = robot(m.robot); r.state = m; append(r.trace, m); break; }
    case 'latest': robot(m.robot).state = m; break;  // a new page's: already in the history
    case 'stats': robot(m.robot).stats = m; break;
    case 'event': robot(m.robot).event = m; break;
    case 'history': {
      const r = robot(m.robot);
      for (const c of COLUMNS) r.trace[c] = m.points[c].slice();
      break;
    }
    case 'roster':
      document.getElementById('domain').textContent = 'DDS domain ' + m.domain;
      document.getElementById('web-stats').textContent =
        `web: ${m.web.clients} client(s), ${m.web.sent} sent, ${m.web.dropped} dropped`;
      for (const e of m.robots) robot(e.robot).roster = e;
      renderTable();
      break;
  }
  dirty = true;
}

function fmt(v, digits) {
  return v === null || v === undefined || Number.isNaN(v) ? '-' : Number(v).toFixed(digits);
}

function currentId() {
  if (selected && robots.has(selected)) return selected;
  const ids = [...robots.keys()].sort();
  return ids.find(id => robots.get(id).roster && !robots.get(id).roster.gone) || ids[0] || null;
}

function renderTable() {
  const body = document.querySelector('#robots tbody');
  const ids = [...robots.keys()].filter(id => robots.get(id).roster).sort();
  document.getElementById('no-robots').hidden = ids.length > 0;
  const cur = currentId();
  const rows = ids.map(id => {
    const e = robots.get(id).roster;
    const tr = document.createElement('tr');
    tr.dataset.robot = id;
    tr.dataset.gone = e.gone ? 'true' : 'false';
    tr.dataset.state = e.run_state || '';
    if (e.gone) tr.classList.add('gone');
    if (id === cur) tr.classList.add('selected');
    const cells = [
      [id, ''], [e.run_state || '-', 'state'], [fmt(e.e_m === null ? null : e.e_m * 1e3, 3), 'num e'],
      [e.link_health || '-', 'link'], [fmt(e.wake_p99_us, 0), 'num p99'],
      [e.gone ? `gone (${e.gone_reason})` : `${fmt(e.age_s, 1)} s ago`, 'seen'],
    ];
    for (const [text, cls] of cells) {
      const td = document.createElement('td');
      td.textContent = text;
      if (cls) td.className = cls;
      tr.appendChild(td);
    }
    tr.addEventListener('click', () => { selected = id; renderTable(); dirty = true; });
    return tr;
  });
  body.replaceChildren(...rows);
}

// --- charts -------------------------------------------------------------------------------

function niceStep(span, count) {
  const raw = span / Math.max(1, count);
  const p = Math.pow(10, Math.floor(Math.log10(raw)));
  for (const m of [1, 2, 5, 10]) if (m * p >= raw) return m * p;
  return 10 * p;
}

function range(arrays) {
  let lo = Infinity, hi = -Infinity;
  for (const a of arrays) for (const v of a) {
    if (v === null || !Number.isFinite(v)) continue;  // a NaN arrives as null: not a 0
    if (v < lo) lo = v; if (v > hi) hi = v;
  }
  if (!Number.isFinite(lo)) return [0, 1];
  if (hi - lo < 1e-12) { lo -= 0.5; hi += 0.5; }
  return [lo, hi];
}

function prepare(canvas) {
  const g = canvas.getContext('2d');
  g.clearRect(0, 0, canvas.width, canvas.height);
  g.font = '11px system-ui, sans-serif';
  return g;
}

// Grid, ticks and frame. yLog: y is log10 of the value, ticked at whole decades.
function axes(g, box, xr, yr, sx, sy, yLog) {
  g.strokeStyle = '#eee'; g.fillStyle = '#666'; g.lineWidth = 1;
  const xs = xr ? niceStep(xr[1] - xr[0], 6) : 0;
  const ys = yLog ? Math.max(1, Math.round(niceStep(yr[1] - yr[0], 5))) : niceStep(yr[1] - yr[0], 5);
  g.textAlign = 'center'; g.textBaseline = 'top';
  for (let x = xr ? Math.ceil(xr[0] / xs) * xs : 1; xr && x <= xr[1]; x += xs) {
    const px = sx(x);
    g.beginPath(); g.moveTo(px, box.y0); g.lineTo(px, box.y1); g.stroke();
    g.fillText(+x.toPrecision(6) + '', px, box.y1 + 3);
  }
  g.textAlign = 'right'; g.textBaseline = 'middle';
  for (let y = Math.ceil(yr[0] / ys) * ys; y <= yr[1]; y += ys) {
    const py = sy(y);
    g.beginPath(); g.moveTo(box.x0, py); g.lineTo(box.x1, py); g.stroke();
    g.fillText(yLog ? +Math.pow(10, y).toPrecision(3) + '' : +y.toPrecision(6) + '', box.x0 - 4, py);
  }
  g.strokeStyle = '#999';
  g.strokeRect(box.x0, box.y0, box.x1 - box.x0, box.y1 - box.y0);
}

// A point with an unknown (null) coordinate breaks the line rather than drawing it to 0.
function polyline(g, xs, ys, sx, sy, stride) {
  g.beginPath();
  let pen = false;
  const point = (i) => {
    if (xs[i] === null || ys[i] === null) { pen = false; return; }
    const px = sx(xs[i]), py = sy(ys[i]);
    if (pen) g.lineTo(px, py); else g.moveTo(px, py);
    pen = true;
  };
  for (let i = 0; i < xs.length; i += stride) point(i);
  const last = xs.length - 1;
  if (last > 0 && last % stride !== 0) point(last);
  g.stroke();
}

// v * k, or null if v is unknown (a NaN on the wire).
function scaled(v, k) { return v === null || v === undefined ? null : v * k; }

function legend(g, box, series) {
  let x = box.x0 + 6;
  g.textAlign = 'left'; g.textBaseline = 'top';
  const width = series.reduce((w, s) => w + 30 + g.measureText(s.label).width, 0);
  g.fillStyle = 'rgba(255, 255, 255, 0.85)';
  g.fillRect(box.x0 + 1, box.y0 + 1, width + 6, 16);
  for (const s of series) {
    g.strokeStyle = s.color; g.setLineDash(s.dash || []); g.lineWidth = 2;
    g.beginPath(); g.moveTo(x, box.y0 + 8); g.lineTo(x + 18, box.y0 + 8); g.stroke();
    g.setLineDash([]); g.fillStyle = '#333';
    g.fillText(s.label, x + 22, box.y0 + 2);
    x += 30 + g.measureText(s.label).width;
  }
}

// A time series chart: series = [{ys, color, label, dash}], all against t; yLog: a log
// scale (for the gains, which span decades: Table II's K_I is a thousand times K_D).
function timeChart(canvas, t, series, yLog) {
  const g = prepare(canvas);
  const box = { x0: 48, y0: 8, x1: canvas.width - 8, y1: canvas.height - 20 };
  if (yLog) {
    yLog = series.every(s => s.ys.every(v => v > 0));
    if (yLog) series = series.map(s => ({ ...s, ys: s.ys.map(Math.log10) }));
  }
  const xr = range([t]), yr = range(series.map(s => s.ys));
  const pad = 0.05 * (yr[1] - yr[0]); yr[0] -= pad; yr[1] += pad;
  const sx = x => box.x0 + (x - xr[0]) / (xr[1] - xr[0]) * (box.x1 - box.x0);
  const sy = y => box.y1 - (y - yr[0]) / (yr[1] - yr[0]) * (box.y1 - box.y0);
  axes(g, box, xr, yr, sx, sy, yLog);
  const stride = Math.max(1, Math.floor(t.length / (2 * (box.x1 - box.x0))));
  for (const s of series) {
    g.strokeStyle = s.color; g.lineWidth = 1.5; g.setLineDash(s.dash || []);
    polyline(g, t, s.ys, sx, sy, stride);
  }
  g.setLineDash([]);
  legend(g, box, series);
  g.fillStyle = '#666'; g.textAlign = 'right'; g.textBaseline = 'bottom';
  g.fillText('t (s)', box.x1, box.y1 - 2);
}

// The estimate's 3-sigma position ellipse: the eigen-decomposition of the 2x2 (x, y) block in
// closed form (eigenvalues m +- r, m the mean of the diagonal, r = hypot((a - d) / 2, b); the
// major axis at atan2(2b, a - d) / 2), as estimation::position_ellipse. Null when unknown.
function ellipse3Sigma(s) {
  if (!s) return null;
  const a = s.cov_xx_m2, b = s.cov_xy_m2, d = s.cov_yy_m2;
  if (![a, b, d].every(Number.isFinite)) return null;
  const m = (a + d) / 2, r = Math.hypot((a - d) / 2, b);
  return { major_m: 3 * Math.sqrt(Math.max(0, m + r)), minor_m: 3 * Math.sqrt(Math.max(0, m - r)),
    angle_rad: 0.5 * Math.atan2(2 * b, a - d) };
}

const ELLIPSE_COLOR = '#ff6f00';

// The ellipse around the robot at (cx, cy) px. A few millimetres are a pixel on a path of
// metres: then it is drawn magnified by a power of ten, and the chart says by how much. What
// was drawn is in the canvas's data-ellipse-* attributes (the browser test reads them).
function drawEllipse(g, canvas, s, cx, cy, scale) {
  const e = ellipse3Sigma(s);
  const d = canvas.dataset;
  if (!e || !(e.major_m > 0)) { d.ellipse = 'none'; return; }
  let mag = 1;
  while (e.major_m * scale * mag < 12 && mag < 1e6) mag *= 10;
  const rx = e.major_m * scale * mag, ry = e.minor_m * scale * mag;
  g.strokeStyle = ELLIPSE_COLOR; g.lineWidth = 2; g.setLineDash([]);
  g.beginPath(); g.ellipse(cx, cy, rx, Math.max(ry, 0.5), -e.angle_rad, 0, 2 * Math.PI); g.stroke();
  g.fillStyle = ELLIPSE_COLOR; g.textAlign = 'left'; g.textBaseline = 'bottom';
  g.fillText(mag > 1 ? `3σ ×${mag}` : '3σ', cx + rx + 4, cy - 4);
  Object.assign(d, { ellipse: 'drawn', ellipseMajorMm: String(e.major_m * 1e3),
    ellipseMinorMm: String(e.minor_m * 1e3), ellipseAngleRad: String(e.angle_rad),
    ellipseScale: String(mag), ellipseCx: String(cx), ellipseCy: String(cy), ellipseRxPx: String(rx),
    covXx: String(s.cov_xx_m2), covXy: String(s.cov_xy_m2), covYy: String(s.cov_yy_m2) });
}

// The path as Fig. 7: desired and actual x-y with one scale on both axes, and the estimate's
// 3-sigma position ellipse around the robot.
function pathChart(canvas, tr, s) {
  const g = prepare(canvas);
  const box = { x0: 40, y0: 8, x1: canvas.width - 8, y1: canvas.height - 20 };
  let xr = range([tr.ref_x_m, tr.x_m]), yr = range([tr.ref_y_m, tr.y_m]);
  const w = box.x1 - box.x0, h = box.y1 - box.y0;
  const scale = 0.95 * Math.min(w / (xr[1] - xr[0]), h / (yr[1] - yr[0]));
  const cx = (xr[0] + xr[1]) / 2, cy = (yr[0] + yr[1]) / 2;
  xr = [cx - w / 2 / scale, cx + w / 2 / scale]; yr = [cy - h / 2 / scale, cy + h / 2 / scale];
  const sx = x => box.x0 + (x - xr[0]) * scale;
  const sy = y => box.y1 - (y - yr[0]) * scale;
  axes(g, box, xr, yr, sx, sy);
  const stride = Math.max(1, Math.floor(tr.x_m.length / 4000));
  g.lineWidth = 1.5;
  g.strokeStyle = '#888'; g.setLineDash([6, 4]); polyline(g, tr.ref_x_m, tr.ref_y_m, sx, sy, stride);
  g.strokeStyle = '#1565c0'; g.setLineDash([]); polyline(g, tr.x_m, tr.y_m, sx, sy, stride);
  const n = tr.x_m.length - 1;
  if (n >= 0) {
    g.fillStyle = '#c62828';
    g.beginPath(); g.arc(sx(tr.x_m[n]), sy(tr.y_m[n]), 4, 0, 2 * Math.PI); g.fill();
    g.strokeStyle = '#888';
    g.beginPath(); g.arc(sx(tr.ref_x_m[n]), sy(tr.ref_y_m[n]), 5, 0, 2 * Math.PI); g.stroke();
    drawEllipse(g, canvas, s, sx(tr.x_m[n]), sy(tr.y_m[n]), scale);
  }
  legend(g, box, [{ color: '#888', dash: [6, 4], label: 'desired' }, { color: '#1565c0', label: 'actual' },
    { color: ELLIPSE_COLOR, label: 'estimate 3σ' }]);
  g.fillStyle = '#666'; g.textAlign = 'right'; g.textBaseline = 'bottom';
  g.fillText('x (m)', box.x1, box.y1 - 2);
}

// LoopStats carries percentiles, not the histogram: drawn as what they are.
function latencyChart(canvas, st) {
  const g = prepare(canvas);
  const box = { x0: 48, y0: 20, x1: canvas.width - 8, y1: canvas.height - 34 };
  if (!st) { g.fillStyle = '#666'; g.fillText('no loop statistics yet', box.x0, box.y0 + 20); return; }
  const bars = [['wake p50', st.wake_p50_us, '#1565c0'], ['wake p99', st.wake_p99_us, '#1565c0'],
    ['wake p99.9', st.wake_p999_us, '#1565c0'], ['wake max', st.wake_max_us, '#0d47a1'],
    ['exec p50', st.exec_p50_us, '#2e7d32'], ['exec p99', st.exec_p99_us, '#2e7d32'],
    ['exec max', st.exec_max_us, '#1b5e20']];
  const hi = Math.max(1, ...bars.map(b => b[1])) * 1.1;
  const sy = y => box.y1 - y / hi * (box.y1 - box.y0);
  axes(g, box, null, [0, hi], null, sy);  // no x axis: categories
  const bw = (box.x1 - box.x0) / bars.length;
  bars.forEach(([label, v, color], i) => {
    const x = box.x0 + i * bw + bw * 0.15;
    g.fillStyle = color; g.fillRect(x, sy(v), bw * 0.7, box.y1 - sy(v));
    g.fillStyle = '#333'; g.textAlign = 'center'; g.textBaseline = 'bottom';
    g.fillText(fmt(v, 0), x + bw * 0.35, sy(v) - 2);
    g.textBaseline = 'top'; g.fillText(label, x + bw * 0.35, box.y1 + 16);
  });
  g.textAlign = 'left'; g.textBaseline = 'top'; g.fillStyle = '#666';
  g.fillText(`${st.cycles} cycles, ${st.overruns} overruns, dds drops ${st.dds_drops}`, box.x0, 3);
}

function renderDetail() {
  const id = currentId();
  const detail = document.getElementById('detail');
  detail.hidden = id === null;
  if (id === null) return;
  const r = robots.get(id);
  const s = r.state;
  const sel = document.getElementById('selected');
  sel.textContent = id; sel.dataset.robot = id;
  const set = (eid, text) => { document.getElementById(eid).textContent = text; };
  set('run-state', s ? s.run_state : '-');
  set('link-health', s ? s.link_health : '-');
  set('t-s', s ? fmt(s.t_s, 2) : '-');
  set('progress', s ? fmt(scaled(s.progress, 100), 1) : '-');
  set('e-mm', s ? fmt(scaled(s.e_m, 1e3), 3) : '-');
  set('e-theta-deg', s ? fmt(scaled(s.e_theta_rad, DEG), 3) : '-');
  set('kp', s ? fmt(s.kp, 3) : '-');
  set('ki', s ? fmt(s.ki, 3) : '-');
  set('kd', s ? fmt(s.kd, 3) : '-');
  set('overruns', r.stats ? r.stats.overruns : '-');
  set('last-event', r.event ? `#${r.event.number} ${r.event.kind}: ${r.event.text}` : '-');
  const tr = r.trace;
  const path = document.getElementById('path');
  path.dataset.points = String(tr.x_m.length);
  pathChart(path, tr, s);
  const mm = a => a.map(v => scaled(v, 1e3));
  timeChart(document.getElementById('errors'), tr.t_s, [
    { ys: mm(tr.e_x_m), color: '#1565c0', label: 'e_x mm' },
    { ys: mm(tr.e_y_m), color: '#2e7d32', label: 'e_y mm' },
    { ys: tr.e_theta_rad.map(v => scaled(v, DEG)), color: '#c62828', label: 'e_θ deg' }]);
  timeChart(document.getElementById('gains'), tr.t_s, [
    { ys: tr.kp, color: '#1565c0', label: 'K_P' },
    { ys: tr.ki, color: '#2e7d32', label: 'K_I' },
    { ys: tr.kd, color: '#c62828', label: 'K_D' }], true);
  timeChart(document.getElementById('wheels'), tr.t_s, [
    { ys: tr.wheel_left_cmd_rad_s, color: '#1565c0', dash: [5, 3], label: 'left cmd' },
    { ys: tr.wheel_left_rad_s, color: '#1565c0', label: 'left' },
    { ys: tr.wheel_right_cmd_rad_s, color: '#c62828', dash: [5, 3], label: 'right cmd' },
    { ys: tr.wheel_right_rad_s, color: '#c62828', label: 'right' }]);
  latencyChart(document.getElementById('latency'), r.stats);
}

setInterval(() => { if (dirty) { dirty = false; renderDetail(); } }, 100);

// --- the WebSocket, reconnected when it closes -------------------------------------------

function connect() {
  const conn = document.getElementById('conn');
  const ws = new WebSocket((location.protocol === 'https:' ? 'wss://' : 'ws://') + location.host + '/ws');
  ws.onopen = () => {
    conn.textContent = 'connected'; conn.dataset.state = 'open';
    robots.clear(); dirty = true;
  };
  ws.onmessage = ev => onMessage(JSON.parse(ev.data));
  ws.onclose = () => {
    conn.textContent = 'disconnected: retrying'; conn.dataset.state = 'closed';
    setTimeout(connect, 2000);
  };
}
connect();
