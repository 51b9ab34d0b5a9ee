// nbv-station's operator page: the live state by Server-Sent Events (/events), the 3D view as
// MJPEG (/stream.mjpg), the attributed grid drawn on a canvas from /api/grid.png and
// /api/ratings.png with the robot, its path, the doors and the pending proposal over it, and the
// operator's commands (POST /api/..., with the operator token as a Bearer header).
'use strict';

const $ = (id) => document.getElementById(id);
let state = null;
let token = sessionStorage.getItem('nbv_token') || '';
const camera = { yaw: 0, pitch: 0, zoom: 1, panx: 0, pany: 0 };
const grid = { image: null, heat: null, version: -1, loading: false, geometry: null, scale: 1, drag: null };

// ---- the operator token: from the address (#token=...) or the field, kept for this tab ----
const fromHash = new URLSearchParams(location.hash.slice(1)).get('token');
if (fromHash) {
  token = fromHash;
  sessionStorage.setItem('nbv_token', token);
  history.replaceState(null, '', location.pathname);
}
$('token').value = token;
$('token-form').addEventListener('submit', (e) => {
  e.preventDefault();
  token = $('token').value.trim();
  sessionStorage.setItem('nbv_token', token);
  refreshState();
});

// ---- commands ----
async function command(path, body) {
  const headers = { Authorization: 'Bearer ' + token };
  if (body !== undefined) headers['Content-Type'] = 'application/json';
  let answer;
  try {
    const res = await fetch(path, { method: 'POST', headers, body: body === undefined ? undefined : JSON.stringify(body) });
    answer = await res.json().catch(() => ({ ok: false, error: 'HTTP ' + res.status }));
  } catch (err) {
    answer = { ok: false, error: 'the station cannot be reached (' + err.message + ')' };
  }
  const el = $('answer');
  el.textContent = answer.ok ? answer.outcome : answer.error;
  el.className = 'answer ' + (answer.ok ? 'good' : 'bad');
  return answer;
}
$('approve').onclick = () => command('/api/approve');
$('pause').onclick = () => command('/api/pause');
$('resume').onclick = () => command('/api/resume');
$('stop').onclick = () => { if (confirm('Stop the exploration? The session is written as it is.')) command('/api/stop'); };
$('door-approve').onclick = () => state && state.pending && command('/api/door', { id: state.pending.door, approve: true });
$('door-refuse').onclick = () => state && state.pending && command('/api/door', { id: state.pending.door, approve: false });

// ---- the live state ----
function fmt(x, digits = 2) { return typeof x === 'number' ? x.toFixed(digits) : '–'; }

function render(s) {
  state = s;
  const phase = $('phase');
  phase.textContent = s.phase;
  phase.className = 'badge' + (s.phase === 'waiting' ? ' waiting' : '');
  $('mode').textContent = s.mode;
  $('figures').textContent = `${s.scans} images · ${fmt(s.path_length_m, 1)} m · ${fmt(s.mission_time_s / 60, 1)} min` +
    (s.end_reason ? ' · ' + s.end_reason : '');
  $('role').textContent = s.station === 'review' ? 'review (nothing to command)' : s.operator ? 'operator' : 'watching (no valid token)';
  const p = s.pending;
  const commanding = s.commandable && s.operator;
  const waiting = s.phase === 'waiting' && !!p;
  $('approve').disabled = !(commanding && waiting);
  $('door-approve').disabled = !(commanding && waiting && p.kind === 'door');
  $('door-refuse').disabled = !(commanding && waiting && p.kind === 'door');
  $('pause').disabled = !(commanding && !s.paused && s.phase !== 'ended');
  $('resume').disabled = !(commanding && s.paused && s.phase !== 'ended');
  $('stop').disabled = !(commanding && s.phase !== 'ended' && !s.stop_requested);
  $('proposal').innerHTML = p ? proposalHtml(p, s.rating_weights) : `<p>${s.phase === 'ended' || s.phase === 'review' ? 'the mission has ended' : 'no decision pending (' + s.phase + ')'}</p>`;
  $('doors').innerHTML = s.doors.map((d) =>
    `<li>door ${d.id} at (${fmt(d.position[0])}, ${fmt(d.position[1])}), ${fmt(d.width_m)} m wide: ${d.refused ? 'refused' : d.used ? 'used' : 'unused'}</li>`).join('') || '<li>none found yet</li>';
  $('log').innerHTML = s.log.map((e) =>
    `<li value="${e.index}" class="${e.event}">${fmt(e.t_s, 0)} s ${e.mode} ${e.event}: ${escapeHtml(e.text)}</li>`).join('');
  $('log').scrollTop = $('log').scrollHeight;
  $('legend').innerHTML = s.legend.map((l) => `<li><i style="background:${l.color}"></i>${l.name}</li>`).join('') +
    '<li><i style="background:#2bc4c4"></i>robot</li><li><i style="background:#f2e21a"></i>proposal</li>';
  grid.geometry = s.grid;
  if (s.model_version !== grid.version) loadGridPictures(s.model_version);
  drawGrid();
}

function proposalHtml(p, w) {
  const kind = { view: 'a view', door: 'a door transition', finish: 'to finish' }[p.kind];
  const r = p.rating;
  return `<dl>
    <dt>asks</dt><dd>${kind}${p.kind === 'door' ? ' (door ' + p.door + ')' : ''}</dd>
    <dt>mode</dt><dd>${p.mode}</dd>
    <dt>pose</dt><dd>(${fmt(p.goal.x)}, ${fmt(p.goal.y)}) m, ${fmt(p.goal.yaw_deg, 0)}°</dd>
    ${r ? `<dt>rating G</dt><dd>${fmt(r.G, 1)} = walls ${fmt(r.wall_part, 1)} + unknown ${fmt(r.gain, 1)} (quality with the path ${fmt(r.quality, 1)})</dd>
    <dt>hits</dt><dd>t_h ${r.t_h} walls, t_u ${r.t_u} unknown of ${r.window_beams} beams in the window</dd>
    ${w ? `<dt>weights</dt><dd>w_h ${w.w_h}, w_u ${w.w_u} (${w.of}); g(d) rises to 1 at ${w.d_min_m} m, 1 to ${w.d_max_m} m, 0 at d_r ${w.d_r_m} m</dd>` : ''}` : ''}
    <dt>path</dt><dd>${fmt(p.path_length_m)} m</dd>
    <dt>reason</dt><dd>${escapeHtml(p.reason)}</dd></dl>`;
}

function escapeHtml(t) { return String(t).replace(/[&<>"]/g, (c) => ({ '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;' }[c])); }

async function refreshState() {
  try {
    const res = await fetch('/api/state', { headers: token ? { Authorization: 'Bearer ' + token } : {} });
    if (res.ok) render(await res.json());
  } catch (err) {
    // The station is gone (stopped or restarting): the event stream says so and reconnects.
  }
}

// Server-Sent Events; EventSource reconnects by itself after a station restart.
let connections = 0;  // how often the event stream (re)connected
function connect() {
  const events = new EventSource('/events');
  events.addEventListener('open', () => {
    ++connections;
    $('connection').textContent = 'connected';
    $('connection').className = 'badge on';
    refreshState();  // with the token: the events carry no "operator" field
    startStream(true);  // after a reconnection the old stream is gone too
  });
  events.addEventListener('state', (e) => {
    const s = JSON.parse(e.data);
    s.operator = state ? state.operator : false;
    render(s);
  });
  events.addEventListener('error', () => {
    $('connection').textContent = 'disconnected, reconnecting…';
    $('connection').className = 'badge off';
    // EventSource retries by itself, but gives up (CLOSED) on some failures, such as a refused
    // connection while the station restarts: then a new one, until the station is back.
    if (events.readyState === EventSource.CLOSED) setTimeout(connect, 2000);
  });
}

// ---- the 3D view ----
function viewQuery() {
  return `yaw=${Math.round(camera.yaw)}&pitch=${Math.round(camera.pitch)}&zoom=${camera.zoom.toFixed(2)}` +
    `&panx=${camera.panx.toFixed(2)}&pany=${camera.pany.toFixed(2)}&w=960&h=540`;
}
// One stream at a time: a new camera replaces it (the browser closes the old connection).
let streaming = '';
function startStream(force = false) {
  const query = viewQuery();
  if (!force && streaming === query) return;
  streaming = query;
  $('view').src = '/stream.mjpg?' + query + '&t=' + Date.now();
}
$('view').addEventListener('error', () => {
  $('view-note').textContent = 'no 3D view (see the station\'s log); retrying…';
  streaming = '';
  setTimeout(startStream, 3000);
});
$('view').addEventListener('load', () => { $('view-note').textContent = ''; });
// Drag to orbit; shift-drag or right-drag to pan (the scene follows the mouse: 2 cm a pixel at
// zoom 1, more when zoomed out).
let orbit = null, frameTimer = null;
$('view').addEventListener('contextmenu', (e) => e.preventDefault());
$('view').addEventListener('mousedown', (e) => {
  orbit = { x: e.clientX, y: e.clientY, yaw: camera.yaw, pitch: camera.pitch, panx: camera.panx, pany: camera.pany,
            pan: e.shiftKey || e.button === 2 };
  e.preventDefault();
});
window.addEventListener('mousemove', (e) => {
  if (!orbit) return;
  if (orbit.pan) {
    const k = 0.02 * camera.zoom, clamp = (v) => Math.max(-200, Math.min(200, v));
    camera.panx = clamp(orbit.panx - (e.clientX - orbit.x) * k);
    camera.pany = clamp(orbit.pany + (e.clientY - orbit.y) * k);
  } else {
    camera.yaw = orbit.yaw - (e.clientX - orbit.x) * 0.4;
    camera.pitch = Math.max(-60, Math.min(60, orbit.pitch + (e.clientY - orbit.y) * 0.3));
  }
  if (!frameTimer) frameTimer = setTimeout(() => { frameTimer = null; streaming = ''; $('view').src = '/api/view.jpg?' + viewQuery(); }, 150);
});
window.addEventListener('mouseup', () => { if (orbit) { orbit = null; setTimeout(startStream, 200); } });
$('view').addEventListener('wheel', (e) => {
  e.preventDefault();
  camera.zoom = Math.max(0.1, Math.min(10, camera.zoom * (e.deltaY > 0 ? 1.15 : 1 / 1.15)));
  clearTimeout(frameTimer);
  frameTimer = setTimeout(() => { frameTimer = null; startStream(); }, 250);
}, { passive: false });

// ---- the grid ----
function loadImage(src) {
  return new Promise((resolve) => { const i = new Image(); i.onload = () => resolve(i); i.onerror = () => resolve(null); i.src = src; });
}
async function loadGridPictures(version) {
  if (grid.loading) return;
  grid.loading = true;
  const [image, heat] = await Promise.all([loadImage('/api/grid.png?v=' + version),
    $('show-ratings').checked ? loadImage('/api/ratings.png?v=' + version) : Promise.resolve(null)]);
  grid.loading = false;
  if (image) { grid.image = image; grid.heat = heat; grid.version = version; grid.crop = exploredBox(image); }
  drawGrid();
  if (state && state.model_version !== grid.version) setTimeout(() => loadGridPictures(state.model_version), 500);
}
$('show-ratings').addEventListener('change', () => { grid.version = -1; if (state) loadGridPictures(state.model_version); });

// The part of the grid picture that is not unknown (grey 128), with a margin: what is drawn.
function exploredBox(image) {
  const c = document.createElement('canvas');
  c.width = image.width; c.height = image.height;
  const ctx = c.getContext('2d');
  ctx.drawImage(image, 0, 0);
  const px = ctx.getImageData(0, 0, c.width, c.height).data;
  let x0 = c.width, y0 = c.height, x1 = -1, y1 = -1;
  for (let y = 0; y < c.height; ++y) {
    for (let x = 0; x < c.width; ++x) {
      const i = 4 * (y * c.width + x);
      if (px[i] === 128 && px[i + 1] === 128 && px[i + 2] === 128) continue;
      if (x < x0) x0 = x; if (x > x1) x1 = x; if (y < y0) y0 = y; if (y > y1) y1 = y;
    }
  }
  if (x1 < 0) return { x: 0, y: 0, w: c.width, h: c.height };
  const m = 12;
  x0 = Math.max(0, x0 - m); y0 = Math.max(0, y0 - m);
  x1 = Math.min(c.width - 1, x1 + m); y1 = Math.min(c.height - 1, y1 + m);
  return { x: x0, y: y0, w: x1 - x0 + 1, h: y1 - y0 + 1 };
}

// map (x, y) <-> canvas pixels; north up, the drawn part of the picture from its crop's corner,
// placed at grid.offset (centred where the canvas could not take the crop's shape)
function toCanvas(x, y) {
  const g = grid.geometry, c = grid.crop || { x: 0, y: 0 }, o = grid.offset || [0, 0];
  return [o[0] + ((x - g.origin[0]) / g.cell_m - c.x) * grid.scale, o[1] + (g.rows - (y - g.origin[1]) / g.cell_m - c.y) * grid.scale];
}
function toMap(px, py) {
  const g = grid.geometry, c = grid.crop || { x: 0, y: 0 }, o = grid.offset || [0, 0];
  return [g.origin[0] + ((px - o[0]) / grid.scale + c.x) * g.cell_m, g.origin[1] + (g.rows - ((py - o[1]) / grid.scale + c.y)) * g.cell_m];
}

// The canvas takes the map's shape (640 pixels wide, as tall as the map's part needs, within
// 240 to 900), so no empty band lies beside the map.
function fitCanvas(c) {
  const canvas = $('grid'), height = Math.round(Math.max(240, Math.min(900, canvas.width * c.h / c.w)));
  if (canvas.height !== height) canvas.height = height;
}

function arrow(ctx, x, y, yawDeg, length, color, width) {
  const a = -yawDeg * Math.PI / 180;
  const tx = x + length * Math.cos(a), ty = y + length * Math.sin(a);
  ctx.strokeStyle = color; ctx.fillStyle = color; ctx.lineWidth = width;
  ctx.beginPath(); ctx.moveTo(x, y); ctx.lineTo(tx, ty); ctx.stroke();
  ctx.beginPath(); ctx.moveTo(tx, ty);
  ctx.lineTo(tx - 9 * Math.cos(a - 0.45), ty - 9 * Math.sin(a - 0.45));
  ctx.lineTo(tx - 9 * Math.cos(a + 0.45), ty - 9 * Math.sin(a + 0.45)); ctx.fill();
}

function drawGrid() {
  const canvas = $('grid'), ctx = canvas.getContext('2d');
  const g = grid.geometry;
  const c = grid.crop || (g && { x: 0, y: 0, w: g.cols, h: g.rows });
  if (c && c.w > 0 && c.h > 0) fitCanvas(c);
  ctx.fillStyle = '#0c0d10'; ctx.fillRect(0, 0, canvas.width, canvas.height);
  if (!g || !grid.image || g.cols === 0) return;
  grid.scale = Math.min(canvas.width / c.w, canvas.height / c.h);
  grid.offset = [(canvas.width - c.w * grid.scale) / 2, (canvas.height - c.h * grid.scale) / 2];
  const [ox, oy] = grid.offset;
  ctx.imageSmoothingEnabled = false;
  ctx.drawImage(grid.image, c.x, c.y, c.w, c.h, ox, oy, c.w * grid.scale, c.h * grid.scale);
  if (grid.heat && $('show-ratings').checked && grid.heat.width === grid.image.width) {
    ctx.drawImage(grid.heat, c.x, c.y, c.w, c.h, ox, oy, c.w * grid.scale, c.h * grid.scale);
  }
  const s = state;
  ctx.lineWidth = 2;
  for (const path of s.paths || []) {
    ctx.strokeStyle = path.completed ? '#f0c419' : '#e0524a';
    ctx.beginPath();
    path.waypoints.forEach(([x, y], k) => { const [px, py] = toCanvas(x, y); k ? ctx.lineTo(px, py) : ctx.moveTo(px, py); });
    ctx.stroke();
  }
  for (const d of s.doors) {
    const [cx, cy] = toCanvas(d.position[0], d.position[1]);
    const a = d.orientation_deg * Math.PI / 180, half = d.width_m / 2 / g.cell_m * grid.scale;
    ctx.strokeStyle = d.refused ? '#e0524a' : d.used ? '#43c463' : '#ff8c00'; ctx.lineWidth = 4;
    ctx.beginPath(); ctx.moveTo(cx + half * Math.sin(a), cy + half * Math.cos(a)); ctx.lineTo(cx - half * Math.sin(a), cy - half * Math.cos(a)); ctx.stroke();
    ctx.fillStyle = '#fff'; ctx.font = '12px sans-serif'; ctx.fillText('door ' + d.id, cx + 6, cy - 6);
  }
  const p = s.pending;
  if (p) {
    ctx.strokeStyle = '#f2e21a'; ctx.setLineDash([6, 4]); ctx.lineWidth = 2; ctx.beginPath();
    p.waypoints.forEach(([x, y], k) => { const [px, py] = toCanvas(x, y); k ? ctx.lineTo(px, py) : ctx.moveTo(px, py); });
    ctx.stroke(); ctx.setLineDash([]);
    const [gx, gy] = toCanvas(p.goal.x, p.goal.y);
    arrow(ctx, gx, gy, p.goal.yaw_deg, 30, '#f2e21a', 3);
  }
  const [rx, ry] = toCanvas(s.robot.x, s.robot.y);
  ctx.strokeStyle = '#2bc4c4'; ctx.lineWidth = 2; ctx.beginPath(); ctx.arc(rx, ry, s.robot.radius_m / g.cell_m * grid.scale, 0, 2 * Math.PI); ctx.stroke();
  arrow(ctx, rx, ry, s.robot.yaw_deg, 22, '#2bc4c4', 2);
  if (grid.drag) arrow(ctx, grid.drag.x, grid.drag.y, grid.drag.yaw, 34, '#ff4fd8', 3);
}

// Override: press on a cell, drag towards the orientation, release.
function canvasPoint(e) {
  const r = $('grid').getBoundingClientRect();
  return [(e.clientX - r.left) * $('grid').width / r.width, (e.clientY - r.top) * $('grid').height / r.height];
}
$('grid').addEventListener('mousedown', (e) => {
  if (!state || !grid.geometry) return;
  const [x, y] = canvasPoint(e);
  grid.drag = { x, y, yaw: state.pending ? state.pending.goal.yaw_deg : 0 };
  drawGrid();
});
$('grid').addEventListener('mousemove', (e) => {
  if (!grid.drag) return;
  const [x, y] = canvasPoint(e);
  if (Math.hypot(x - grid.drag.x, y - grid.drag.y) > 4) grid.drag.yaw = -Math.atan2(y - grid.drag.y, x - grid.drag.x) * 180 / Math.PI;
  drawGrid();
});
$('grid').addEventListener('mouseup', async () => {
  if (!grid.drag) return;
  const [x, y] = toMap(grid.drag.x, grid.drag.y);
  const yaw = grid.drag.yaw;
  const answer = await command('/api/override', { x: +x.toFixed(3), y: +y.toFixed(3), yaw: +yaw.toFixed(1) });
  if (!answer.ok) setTimeout(() => { grid.drag = null; drawGrid(); }, 1500); else { grid.drag = null; drawGrid(); }
});

connect();
