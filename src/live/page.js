// The live page: follows /events, keeps the same model as the server's /state, and draws it.
// No framework; textContent only, so nothing from the run is ever parsed as HTML.
'use strict';
const token = new URLSearchParams(location.search).get('token') || '';
let model = null;
let drawQueued = false;
const colours = { initial: '#2558a8', z180: '#2c7a3f', y180: '#b7791f', x180: '#8e3ba8' };
const $ = (id) => document.getElementById(id);

function vec(v, digits) {
  if (!v) return '-';
  return '(' + v.map((x) => Number(x).toFixed(digits)).join(', ') + ')';
}
function clock(s) {
  if (s === null || s === undefined) return '-';
  s = Math.round(s);
  const m = Math.floor(s / 60);
  return m + ':' + String(s % 60).padStart(2, '0');
}
function colourOf(sweep) { return colours[sweep] || '#555'; }

// Equal-area azimuthal projection of a direction onto one of two discs (z >= 0 left, z < 0 right).
function project(t, w, h) {
  const n = Math.hypot(t[0], t[1], t[2]) || 1;
  const x = t[0] / n, y = t[1] / n, z = t[2] / n;
  const r0 = Math.min(w / 4, h / 2) - 8;
  const upper = z >= 0;
  const k = Math.sqrt(1 / (1 + Math.abs(z)));   // Lambert: radius sqrt(2) sin(theta/2), scaled to 1 at the equator
  const cx = upper ? w / 4 : 3 * w / 4;
  return [cx + r0 * k * x, h / 2 - r0 * k * y];
}
function discs(ctx, w, h) {
  const r0 = Math.min(w / 4, h / 2) - 8;
  ctx.clearRect(0, 0, w, h);
  ctx.strokeStyle = '#c2cad3';
  for (const cx of [w / 4, 3 * w / 4]) {
    ctx.beginPath(); ctx.arc(cx, h / 2, r0, 0, 2 * Math.PI); ctx.stroke();
  }
  ctx.fillStyle = '#66707a';
  ctx.fillText('+z', 6, 12); ctx.fillText('-z', w / 2 + 6, 12);
}
// A sensor's name as coverage entries and readings carry it (older events name none).
function sensorOf(entry) { return typeof entry.sensor === 'string' ? entry.sensor : 'sensor'; }
// One coverage map per sensor, in the order the sensors appeared (the primary first), each made
// the first time its sensor has a point; before any point, one empty map as for one sensor.
function coverageMap(i) {
  const maps = $('coverage-maps');
  while (maps.children.length <= i) {
    const box = document.createElement('div');
    box.className = 'coverage-map';
    const title = document.createElement('h3');
    title.className = 'map-title';
    const canvas = document.createElement('canvas');
    canvas.width = 440; canvas.height = 230;
    const legend = document.createElement('div');
    legend.className = 'legend';
    box.append(title, canvas, legend);
    maps.appendChild(box);
  }
  return maps.children[i];
}
function drawCoverage() {
  const coverage = model.coverage || [];
  const sensors = [...new Set(coverage.map(sensorOf))];
  const maps = $('coverage-maps');
  const n = Math.max(1, sensors.length);
  while (maps.children.length > n) maps.lastChild.remove();
  for (let i = 0; i < n; ++i) {
    const box = coverageMap(i);
    const name = sensors[i];
    box.dataset.sensor = name || '';
    const title = box.querySelector('.map-title');
    title.textContent = name || '';
    title.hidden = sensors.length < 2;   // one sensor: the map as it always was
    const points = coverage.filter((p) => sensorOf(p) === name);
    const c = box.querySelector('canvas'), ctx = c.getContext('2d');
    discs(ctx, c.width, c.height);
    for (const p of points) {
      const [x, y] = project(p.target_ut, c.width, c.height);
      ctx.fillStyle = colourOf(p.sweep);
      ctx.beginPath(); ctx.arc(x, y, 3, 0, 2 * Math.PI); ctx.fill();
    }
    const legend = box.querySelector('.legend');
    legend.textContent = '';
    for (const s of [...new Set(points.map((p) => p.sweep))]) {
      const span = document.createElement('span');
      span.style.color = colourOf(s);
      span.textContent = '\u25cf ' + s + ' (' + points.filter((p) => p.sweep === s).length + ')';
      legend.appendChild(span);
    }
  }
}
function drawResiduals() {
  const c = $('residuals'), ctx = c.getContext('2d');
  discs(ctx, c.width, c.height);
  const p = model.preview;
  if (!p || !p.residuals) return;
  const scale = 3 * (p.residual_std_ut || 1e-9);
  for (const r of p.residuals) {
    const [x, y] = project(r.target_ut, c.width, c.height);
    const a = Math.min(1, Math.abs(r.residual_ut) / scale);
    ctx.fillStyle = r.residual_ut < 0 ? `rgba(37,88,168,${0.15 + 0.85 * a})` : `rgba(184,50,50,${0.15 + 0.85 * a})`;
    ctx.beginPath(); ctx.arc(x, y, 3.5, 0, 2 * Math.PI); ctx.fill();
  }
}
// The playback: the field commanded and the reference's reading after each update, per axis.
const axisColours = ['#2558a8', '#2c7a3f', '#b7791f'];
const kTargetColour = '#9aa3ad';
function drawPlayback() {
  const pb = model.playback;
  $('playback-section').hidden = !pb;
  if (!pb) return;
  $('playback-text').textContent = `update ${pb.updates_done}/${pb.updates_total} (profile t ${pb.t_s.toFixed(1)} s), ` +
    `tracking ${pb.tracking_ut.toFixed(3)} uT now, ${pb.tracking_rms_ut.toFixed(3)} uT rms`;
  const c = $('playback-trace'), ctx = c.getContext('2d');
  ctx.clearRect(0, 0, c.width, c.height);
  const trace = model.playback_trace || [];
  if (!trace.length) return;
  let lo = Infinity, hi = -Infinity;
  for (const p of trace) for (const v of p.target_ut.concat(p.reference_ut)) { lo = Math.min(lo, v); hi = Math.max(hi, v); }
  if (hi - lo < 1e-6) { hi += 1; lo -= 1; }
  const pad = 8, w = c.width, h = c.height;
  const first = trace[0].update, last = trace[trace.length - 1].update;
  const x = (u) => pad + (w - 2 * pad) * (last > first ? (u - first) / (last - first) : 0.5);
  const y = (v) => h - pad - (h - 2 * pad) * (v - lo) / (hi - lo);
  for (let axis = 0; axis < 3; ++axis) {
    for (const [key, colour, width] of [['target_ut', kTargetColour, 4], ['reference_ut', axisColours[axis], 2]]) {
      ctx.strokeStyle = colour; ctx.lineWidth = width; ctx.beginPath();
      trace.forEach((p, i) => { const px = x(p.update), py = y(p[key][axis]); if (i) ctx.lineTo(px, py); else ctx.moveTo(px, py); });
      ctx.stroke();
    }
  }
}
// The sensor row: the primary's latest reading (points, playback updates) as for one sensor, and
// under it, when there are several, every sensor's last point, each with its name.
function drawSensors(m, rate) {
  const cell = $('sensor');
  const text = (r) => (r && r.field_ut ? `${vec(r.field_ut, 2)} uT${rate(r)}` : '-');
  const sensors = m.sensors || [];
  if (sensors.length < 2) { cell.textContent = m.sensor ? text(m.sensor) : '-'; return; }
  cell.textContent = '';
  sensors.forEach((r, i) => {
    const line = document.createElement('div');
    line.className = 'sensor-reading';
    line.textContent = `${sensorOf(r)}: ${text(i === 0 && m.sensor ? m.sensor : r)}`;
    cell.appendChild(line);
  });
}
function draw() {
  drawQueued = false;
  const m = model;
  const state = $('state');
  state.textContent = m.state;
  state.className = 'badge ' + m.state;
  $('run-dir').textContent = m.run_dir || '';
  $('step').textContent = m.steps ? `step ${m.step}/${m.steps}: ${m.step_name} (${m.step_location})` : 'waiting for the first step';
  $('reason').textContent = m.reason || '';
  const s = m.sweep;
  $('sweep-name').textContent = s ? s.name : '';
  $('sweep-bar').style.width = s && s.total ? (100 * s.done / s.total) + '%' : '0';
  $('sweep-text').textContent = s ? `${s.done}/${s.total} points, ETA ${clock(s.eta_s)}` : '';
  const pb = m.playback;
  if (pb && !m.points_total) {  // a playback has updates, not points
    $('campaign-bar').style.width = pb.updates_total ? (100 * pb.updates_done / pb.updates_total) + '%' : '0';
    $('campaign-text').textContent = `${pb.updates_done}/${pb.updates_total} updates`;
  } else {
    $('campaign-bar').style.width = m.points_total ? (100 * m.points_done / m.points_total) + '%' : '0';
    $('campaign-text').textContent = `${m.points_done}/${m.points_total} points, ETA ${clock(m.eta_s)}`;
  }
  const lp = m.last_point;
  $('last-point').textContent = lp ? `${lp.sweep} #${lp.point}` : '-';
  $('target').textContent = lp ? vec(lp.target_ut, 2) + ' uT' : '-';
  $('measured').textContent = lp ? vec(lp.measured_ut, 2) + ' uT' : '-';
  $('supply-set').textContent = m.supply ? vec(m.supply.set_a, 4) + ' A' : '-';
  $('supply-readback').textContent = m.supply ? vec(m.supply.readback_a, 4) + ' A' : '-';
  const rate = (r) => (r.rate_hz > 0 ? ` at ${r.rate_hz.toFixed(1)} Hz` : '');
  drawSensors(m, rate);
  $('reference').textContent = m.reference ? `${vec(m.reference.field_ut, 3)} uT${rate(m.reference)}` : '-';
  const e = m.earth_field;
  $('earth-field').textContent = !e ? '-'
    : `${vec(e.field_ut, 3)}${e.sigma_ut ? ' +- ' + vec(e.sigma_ut, 3) : ''} uT, |E| ${e.magnitude_ut.toFixed(3)} uT`;
  const p = m.preview;
  $('preview').textContent = !p ? 'after the first sweep'
    : p.note ? `after ${p.after_sweep}: ${p.points} points, ${p.note}`
    : `after ${p.after_sweep}: ${p.points} points, residual std ${p.residual_std_ut.toFixed(3)} uT ` +
      `(p-p ${p.residual_pp_ut.toFixed(3)}, noise floor ${p.noise_floor_ut.toFixed(3)}, before ${p.before_std_ut.toFixed(3)} uT)`;
  const prompt = m.prompt;
  $('prompt').hidden = !prompt;
  $('prompt-text').textContent = prompt ? prompt.text : '';
  $('confirm').hidden = !prompt || prompt.kind !== 'confirm';
  $('report').hidden = !m.report;
  if (m.report) $('report-link').href = m.report;
  const log = $('log');
  const atBottom = log.scrollTop + log.clientHeight >= log.scrollHeight - 4;
  log.textContent = (m.log || []).map((l) => `[${l.level}] ${l.line}`).join('\n');
  if (atBottom) log.scrollTop = log.scrollHeight;
  drawCoverage();
  drawResiduals();
  drawPlayback();
}
function queueDraw() {
  if (!drawQueued) { drawQueued = true; requestAnimationFrame(draw); }
}
// The same merge as the server's LiveState::apply.
function apply(e) {
  if (e.type === 'snapshot') { model = e; return; }
  if (!model) return;
  for (const [k, v] of Object.entries(e)) {
    if (k !== 'type' && k !== 'log' && k !== 'trace' && k !== 'sensors') model[k] = v;
  }
  if (Array.isArray(e.sensors)) {
    model.sensors = model.sensors || [];
    for (const r of e.sensors) {
      const i = model.sensors.findIndex((k) => sensorOf(k) === sensorOf(r));
      if (i < 0) model.sensors.push(r); else model.sensors[i] = r;
    }
  }
  if (e.type === 'playback' && e.trace) {
    model.playback_trace.push(e.trace);
    if (model.playback_trace.length > 600) model.playback_trace.shift();
  }
  if (e.type === 'point' && e.last_point) {
    const p = e.last_point;
    if (Array.isArray(e.sensors) && e.sensors.length) {
      for (const r of e.sensors) {
        model.coverage.push({ sweep: p.sweep, sensor: sensorOf(r), target_ut: p.target_ut, measured_ut: r.field_ut ?? null });
      }
    } else {
      model.coverage.push({ sweep: p.sweep, sensor: sensorOf(p), target_ut: p.target_ut, measured_ut: p.measured_ut ?? null });
    }
  }
  if (e.type === 'log' && e.log) {
    model.log.push(e.log);
    if (model.log.length > 200) model.log.shift();
  }
}
function connect() {
  const source = new EventSource('/events');
  source.onmessage = (m) => { apply(JSON.parse(m.data)); queueDraw(); };
  source.onerror = () => {
    if (model && ['done', 'failed', 'aborted'].includes(model.state)) source.close();
    if (model) { $('link').textContent = 'disconnected'; }
  };
  source.onopen = () => { $('link').textContent = ''; };
}
async function control(action) {
  const out = $('control-result');
  try {
    const r = await fetch('/control', {
      method: 'POST', headers: { 'Content-Type': 'application/json', 'X-Helmcal-Token': token },
      body: JSON.stringify({ action }),
    });
    const body = await r.json();
    out.textContent = (r.ok ? '' : r.status + ': ') + body.message;
  } catch (err) {
    out.textContent = 'no answer: ' + err;
  }
}
for (const a of ['pause', 'resume', 'abort', 'confirm']) $(a).addEventListener('click', () => control(a));
if (!token) $('control-result').textContent = 'no token in the address: the buttons will be refused (403)';
connect();
