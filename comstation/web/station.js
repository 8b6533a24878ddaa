// Saviour operator station: the browser side. Plain JS, no build step, no CDN.
// State arrives over the WebSocket as deltas (docs/STATION.md); the map is drawn on a canvas
// only when something changed, so an idle page costs nothing.
'use strict';

const S = {
  robots: {},        // id -> latest robot JSON plus .trajectory (all points so far)
  order: [],         // robot ids in the station's order
  colours: {},
  victims: {},       // id -> victim JSON
  segments: [],      // merged map: [x1, y1, x2, y2, robot index, mask]
  grid: null,        // {version, origin, resolution, width, height, image}
  network: {links: [], routes: []},
  goals: {},         // robot -> [x, y] last goal sent from this page
  selected: null,
  ordersAllowed: false,
  token: new URLSearchParams(location.search).get('token') || '',
  updates: 0,
  frames: [],        // draw durations (ms), last 600
  replies: [],
};
window.station = S;  // for tests and the curious

const canvas = document.getElementById('map');
const ctx = canvas.getContext('2d');
// Pixels per metre and the world point at the centre; `auto` refits as the map grows until
// the operator zooms or pans.
const view = {scale: 30, cx: 5, cy: 5, auto: true};
let dirty = true;
let path = [];       // path being drawn
let ws = null;
let nextId = 1;

// ---- coordinates ----
function toScreen(x, y) {
  return [canvas.width / 2 + (x - view.cx) * view.scale, canvas.height / 2 - (y - view.cy) * view.scale];
}
function toWorld(px, py) {
  return [view.cx + (px - canvas.width / 2) / view.scale, view.cy - (py - canvas.height / 2) / view.scale];
}
window.stationView = {toScreen, toWorld, view};

function resize() {
  const r = canvas.getBoundingClientRect();
  canvas.width = Math.max(100, Math.round(r.width));
  canvas.height = Math.max(100, Math.round(r.height));
  dirty = true;
}
window.addEventListener('resize', resize);

function fit() {
  let lo = [Infinity, Infinity], hi = [-Infinity, -Infinity];
  const add = (x, y) => { lo = [Math.min(lo[0], x), Math.min(lo[1], y)]; hi = [Math.max(hi[0], x), Math.max(hi[1], y)]; };
  for (const s of S.segments) { add(s[0], s[1]); add(s[2], s[3]); }
  for (const id of S.order) { const r = S.robots[id]; if (r && r.x !== undefined) add(r.x, r.y); }
  if (!isFinite(lo[0])) return false;
  const w = Math.max(4, hi[0] - lo[0] + 2), h = Math.max(4, hi[1] - lo[1] + 2);
  view.scale = Math.min(canvas.width / w, canvas.height / h);
  view.cx = (lo[0] + hi[0]) / 2;
  view.cy = (lo[1] + hi[1]) / 2;
  dirty = true;
  return true;
}
document.getElementById('fit').onclick = () => { view.auto = true; fit(); };

// ---- messages ----
function say(text) { document.getElementById('message').textContent = text; }

function send(order) {
  if (!ws || ws.readyState !== 1) { say('not connected'); return false; }
  order.id = nextId++;
  if (S.token) order.token = S.token;
  ws.send(JSON.stringify(order));
  return true;
}

function connect() {
  ws = new WebSocket((location.protocol === 'https:' ? 'wss://' : 'ws://') + location.host + '/ws');
  const link = document.getElementById('link');
  ws.onopen = () => { link.textContent = 'connected'; link.className = 'ok'; };
  ws.onclose = () => {
    link.textContent = 'disconnected — retrying'; link.className = 'bad';
    setTimeout(connect, 1000);
  };
  ws.onmessage = (e) => {
    let m;
    try { m = JSON.parse(e.data); } catch (err) { return; }
    if (m.type === 'hello') onHello(m);
    else if (m.type === 'update') onUpdate(m);
    else if (m.type === 'reply') onReply(m);
  };
}

function onHello(m) {
  S.order = m.robots.map(r => r.id);
  for (const r of m.robots) {
    S.colours[r.id] = r.colour;
    S.robots[r.id] = S.robots[r.id] || {trajectory: []};
    S.robots[r.id].trajectory = [];
  }
  S.ordersAllowed = m.orders_allowed;
  S.station = m.station || null;
  S.modes = m.modes;
  if (!S.selected) S.selected = S.order[0];
  if (!m.orders_allowed) say('read-only: this station was started on a public address without --token');
  buildRobotPanels();
}

function onReply(m) {
  S.replies.push(m);
  if (S.replies.length > 50) S.replies.shift();
  if (!m.ok) say('refused: ' + m.error);
}

function onUpdate(m) {
  S.updates++;
  document.getElementById('clock').textContent = clock(m.clock_s);
  document.getElementById('score').textContent = 'score ' + m.score;
  document.getElementById('explored').textContent = Math.round(m.explored_m2) + ' m² explored';
  for (const [id, r] of Object.entries(m.robots)) {
    const old = S.robots[id] || {trajectory: []};
    let trajectory = old.trajectory;
    if (r.trajectory_from === 0) trajectory = [];
    trajectory = trajectory.concat(r.trajectory);
    S.robots[id] = Object.assign({}, r, {trajectory});
  }
  if (m.map) {
    S.segments = m.map.segments;
    if (view.auto) fit();
  }
  if (m.grid) loadGrid(m.grid);
  if (m.victims) {
    for (const v of m.victims) S.victims[v.id] = v;
    buildVictims();
  }
  if (m.network) { S.network = m.network; buildNetwork(); }
  updateRobotPanels();
  dirty = true;
}

function loadGrid(g) {
  const image = new Image();
  image.onload = () => { S.grid = Object.assign({}, g, {image}); dirty = true; };
  image.src = 'grid.png?v=' + g.version;
}

function clock(s) {
  s = Math.max(0, Math.floor(s || 0));
  const mm = String(Math.floor(s / 60)).padStart(2, '0'), ss = String(s % 60).padStart(2, '0');
  return mm + ':' + ss;
}

// ---- side panels ----
function el(tag, attrs, ...children) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs || {})) {
    if (k.startsWith('on')) e[k] = v; else if (k === 'class') e.className = v; else e.setAttribute(k, v);
  }
  for (const c of children) e.append(c);
  return e;
}

function buildRobotPanels() {
  const box = document.getElementById('robots');
  box.textContent = '';
  for (const id of S.order) {
    const modes = el('select', {'data-robot': id, title: 'change mode'});
    for (const m of ['explore', 'idle']) modes.append(el('option', {value: m}, m));
    const card = el('div', {class: 'robot', id: 'robot-' + id, style: '--colour:' + S.colours[id]},
      el('img', {alt: id + ' camera', id: 'camera-' + id}),
      el('div', {},
        el('div', {class: 'name', onclick: () => select(id)}, id),
        el('div', {class: 'info', id: 'info-' + id}, '—'),
        el('div', {class: 'bar', title: 'battery'}, el('div', {id: 'battery-' + id})),
        el('div', {class: 'forces', id: 'forces-' + id}),
        el('div', {class: 'row'},
          el('button', {class: 'danger', onclick: () => send({op: 'stop', robot: id})}, 'stop'),
          el('button', {onclick: () => send({op: 'resume', robot: id})}, 'resume'),
          modes,
          el('button', {onclick: () => send({op: 'mode', robot: id, mode: modes.value})}, 'set'))));
    card.onclick = (e) => { if (e.target.tagName !== 'BUTTON' && e.target.tagName !== 'SELECT') select(id); };
    box.append(card);
  }
}

function select(id) {
  S.selected = id;
  for (const r of S.order) {
    const card = document.getElementById('robot-' + r);
    if (card) card.classList.toggle('selected', r === id);
  }
  dirty = true;
}

const cameraSeq = {};
function updateRobotPanels() {
  for (const id of S.order) {
    const r = S.robots[id];
    const info = document.getElementById('info-' + id);
    if (!r || !info) continue;
    const bits = [];
    bits.push(r.mode || 'no status');
    if (r.lost) bits.push('LOST');
    if (r.battery !== undefined && r.battery !== null) bits.push('battery ' + Math.round(r.battery * 100) + '%');
    if (r.station_link) bits.push('link ' + r.station_link.signal_dbm + ' dBm, q ' + r.station_link.quality);
    if (r.collisions) bits.push(r.collisions + ' collisions');
    if (r.alignment) bits.push('alignment: ' + r.alignment);
    if (r.x !== undefined) bits.push('(' + r.x.toFixed(1) + ', ' + r.y.toFixed(1) + ')');
    info.textContent = bits.join(' · ');
    const card = document.getElementById('robot-' + id);
    card.classList.toggle('lost', !!r.lost);
    const battery = document.getElementById('battery-' + id);
    battery.style.width = (r.battery === undefined || r.battery === null ? 0 : Math.round(r.battery * 100)) + '%';
    if (r.forces) {
      document.getElementById('forces-' + id).textContent = 'forces: ' + Object.entries(r.forces)
        .map(([k, f]) => k + ' ' + Math.hypot(f[0], f[1]).toFixed(2)).join(', ');
    }
    if (r.camera_seq && r.camera_seq !== cameraSeq[id]) {
      cameraSeq[id] = r.camera_seq;
      document.getElementById('camera-' + id).src = 'camera/' + id + '.jpg?seq=' + r.camera_seq;
    }
  }
}

function openPhoto(victim, name) {
  document.getElementById('photo-large').src = 'photos/' + name;
  document.getElementById('photo-caption').textContent =
    victim.id + ' · ' + name + ' · confidence ' + victim.confidence + ' · seen by ' + victim.robots.join(', ');
  document.getElementById('photo-viewer').hidden = false;
}
document.getElementById('photo-viewer').onclick = () => { document.getElementById('photo-viewer').hidden = true; };

function buildVictims() {
  const box = document.getElementById('victims');
  box.textContent = '';
  const list = Object.values(S.victims).sort((a, b) => a.id.localeCompare(b.id, undefined, {numeric: true}));
  document.getElementById('victim-count').textContent = '(' + list.filter(v => v.status === 'confirmed').length +
    ' confirmed of ' + list.length + ')';
  for (const v of list) {
    const thumb = v.photos.length ? el('img', {alt: v.id + ' photo', class: 'thumb', 'data-victim': v.id,
      src: 'photos/' + v.photos[v.photos.length - 1]}) : el('div', {}, 'no photo');
    if (v.photos.length) thumb.onclick = () => openPhoto(v, v.photos[v.photos.length - 1]);
    const photos = el('div', {class: 'photos'});
    v.photos.forEach((p, i) => { const a = el('a', {}, String(i + 1)); a.onclick = () => openPhoto(v, p); photos.append(a); });
    box.append(el('div', {class: 'victim ' + v.status, id: 'victim-' + v.id}, thumb,
      el('div', {},
        el('div', {class: 'name'}, v.id + ' — ' + v.status),
        el('div', {}, '(' + v.x.toFixed(2) + ', ' + v.y.toFixed(2) + ') · confidence ' + v.confidence),
        el('div', {}, 'seen by ' + v.robots.join(', ') + (v.detector ? ' · ' + v.detector : '')),
        photos,
        el('div', {class: 'row'},
          el('button', {class: 'ok', onclick: () => send({op: 'confirm', victim: v.id})}, 'confirm'),
          el('button', {onclick: () => send({op: 'reject', victim: v.id})}, 'reject')))));
  }
  dirty = true;
}

function buildNetwork() {
  const box = document.getElementById('network');
  box.textContent = '';
  const table = el('table');
  for (const l of S.network.links) {
    if (l.from > l.to && S.network.links.some((k) => k.from === l.to && k.to === l.from)) continue;
    table.append(el('tr', {}, el('td', {}, l.from + ' → ' + l.to), el('td', {}, l.signal_dbm + ' dBm'),
      el('td', {}, 'q ' + l.quality)));
  }
  for (const r of S.network.routes) {
    table.append(el('tr', {}, el('td', {}, 'route ' + r.owner + ' → ' + r.destination),
      el('td', {colspan: 2}, r.path.join(' › '))));
  }
  if (!S.network.links.length && !S.network.routes.length) box.textContent = 'no link reports yet';
  else box.append(table);
  dirty = true;
}

// ---- drawing ----
function qualityColour(q) {
  const g = Math.round(200 * Math.max(0, Math.min(1, q))), r = 220 - g;
  return 'rgb(' + r + ',' + g + ',60)';
}

function draw() {
  const t0 = performance.now();
  ctx.setTransform(1, 0, 0, 1, 0, 0);
  ctx.fillStyle = '#9aa0a6';  // uncleared area: grey
  ctx.fillRect(0, 0, canvas.width, canvas.height);
  if (S.grid && S.grid.image) {
    const [x0, y1] = toScreen(S.grid.origin[0], S.grid.origin[1] + S.grid.height * S.grid.resolution);
    ctx.imageSmoothingEnabled = false;
    ctx.drawImage(S.grid.image, x0, y1, S.grid.width * S.grid.resolution * view.scale,
      S.grid.height * S.grid.resolution * view.scale);
  }
  // Merged map, per robot colour.
  ctx.lineWidth = Math.max(1.5, view.scale * 0.05);
  ctx.lineCap = 'round';
  const byRobot = {};
  for (const s of S.segments) (byRobot[s[4]] = byRobot[s[4]] || []).push(s);
  for (const [index, list] of Object.entries(byRobot)) {
    ctx.strokeStyle = S.colours[S.order[index]] || '#000';
    ctx.beginPath();
    for (const s of list) {
      const a = toScreen(s[0], s[1]), b = toScreen(s[2], s[3]);
      ctx.moveTo(a[0], a[1]); ctx.lineTo(b[0], b[1]);
    }
    ctx.stroke();
  }
  // Communication graph between robots (and routes drawn thicker, dashed).
  const where = (id) => {
    if (id === 'station') return S.station;
    const r = S.robots[id];
    return r && r.x !== undefined ? [r.x, r.y] : null;
  };
  if (S.station) {
    const [sx, sy] = toScreen(S.station[0], S.station[1]);
    ctx.fillStyle = '#124'; ctx.fillRect(sx - 7, sy - 7, 14, 14);
    ctx.fillStyle = '#000'; ctx.font = 'bold 12px sans-serif'; ctx.fillText('station', sx + 9, sy + 4);
  }
  for (const l of S.network.links) {
    if (l.from > l.to && S.network.links.some((k) => k.from === l.to && k.to === l.from)) continue;  // once per pair
    const a = where(l.from), b = where(l.to);
    if (!a || !b) continue;
    const pa = toScreen(a[0], a[1]), pb = toScreen(b[0], b[1]);
    ctx.strokeStyle = qualityColour(l.quality);
    ctx.lineWidth = 1.5;
    ctx.setLineDash([]);
    ctx.beginPath(); ctx.moveTo(pa[0], pa[1]); ctx.lineTo(pb[0], pb[1]); ctx.stroke();
    ctx.fillStyle = '#113';
    ctx.font = '10px sans-serif';
    ctx.fillText(l.signal_dbm + ' dBm', (pa[0] + pb[0]) / 2 + 3, (pa[1] + pb[1]) / 2 - 3);
  }
  ctx.setLineDash([6, 4]);
  ctx.lineWidth = 3;
  ctx.strokeStyle = 'rgba(30,30,200,.6)';
  for (const r of S.network.routes) {
    const pts = r.path.map(where);
    if (pts.some(p => !p) || pts.length < 2) continue;
    ctx.beginPath();
    pts.forEach((p, i) => { const q = toScreen(p[0], p[1]); if (i) ctx.lineTo(q[0], q[1]); else ctx.moveTo(q[0], q[1]); });
    ctx.stroke();
  }
  ctx.setLineDash([]);
  // Trajectories, latest laser view, goals, robots.
  for (const id of S.order) {
    const r = S.robots[id];
    if (!r) continue;
    const colour = S.colours[id];
    ctx.strokeStyle = colour;
    ctx.globalAlpha = 0.55;
    ctx.lineWidth = 1.5;
    ctx.beginPath();
    r.trajectory.forEach((p, i) => { const q = toScreen(p[0], p[1]); if (i) ctx.lineTo(q[0], q[1]); else ctx.moveTo(q[0], q[1]); });
    ctx.stroke();
    ctx.globalAlpha = 1;
    if (r.latest_view && r.latest_view.length) {
      ctx.strokeStyle = '#ff0';
      ctx.lineWidth = 2;
      ctx.beginPath();
      for (const s of r.latest_view) {
        const a = toScreen(s[0], s[1]), b = toScreen(s[2], s[3]);
        ctx.moveTo(a[0], a[1]); ctx.lineTo(b[0], b[1]);
      }
      ctx.stroke();
    }
    const goal = S.goals[id];
    if (goal) {
      const g = toScreen(goal[0], goal[1]);
      ctx.strokeStyle = colour; ctx.lineWidth = 2;
      ctx.beginPath(); ctx.moveTo(g[0] - 7, g[1] - 7); ctx.lineTo(g[0] + 7, g[1] + 7);
      ctx.moveTo(g[0] + 7, g[1] - 7); ctx.lineTo(g[0] - 7, g[1] + 7); ctx.stroke();
    }
    if (r.x === undefined) continue;
    const [px, py] = toScreen(r.x, r.y);
    const size = Math.max(8, view.scale * 0.35);
    ctx.save();
    ctx.translate(px, py);
    ctx.rotate(-r.yaw);
    ctx.fillStyle = r.lost ? '#777' : colour;
    ctx.strokeStyle = id === S.selected ? '#fff' : '#000';
    ctx.lineWidth = id === S.selected ? 3 : 1;
    ctx.beginPath(); ctx.moveTo(size, 0); ctx.lineTo(-size * 0.7, size * 0.6); ctx.lineTo(-size * 0.7, -size * 0.6);
    ctx.closePath(); ctx.fill(); ctx.stroke();
    if (r.forces) {
      ctx.rotate(r.yaw);  // forces are in the map frame
      for (const [name, f] of Object.entries(r.forces)) {
        ctx.strokeStyle = name === 'total' ? '#fff' : 'rgba(0,0,0,.6)';
        ctx.lineWidth = name === 'total' ? 2.5 : 1;
        // Drawn 0.5 m per unit of force, at most 1.5 m, so a strong repeller does not cover the map.
        const n = Math.hypot(f[0], f[1]), k = n > 3 ? 3 / n : 1;
        ctx.beginPath(); ctx.moveTo(0, 0); ctx.lineTo(f[0] * k * 0.5 * view.scale, -f[1] * k * 0.5 * view.scale); ctx.stroke();
      }
    }
    ctx.restore();
    ctx.fillStyle = '#000';
    ctx.font = 'bold 12px sans-serif';
    ctx.fillText(id + (r.mode ? ' ' + r.mode : ''), px + size + 2, py - size);
  }
  // Victims.
  for (const v of Object.values(S.victims)) {
    const [x, y] = toScreen(v.x, v.y);
    ctx.fillStyle = v.status === 'confirmed' ? '#0a0' : v.status === 'rejected' ? '#888' : '#e00';
    ctx.beginPath(); ctx.arc(x, y, 7, 0, 2 * Math.PI); ctx.fill();
    ctx.strokeStyle = '#fff'; ctx.lineWidth = 2; ctx.stroke();
    ctx.fillStyle = '#000'; ctx.font = 'bold 12px sans-serif';
    ctx.fillText(v.id, x + 9, y + 4);
  }
  // Path being drawn.
  if (path.length) {
    ctx.strokeStyle = '#fff'; ctx.lineWidth = 2; ctx.setLineDash([4, 3]);
    ctx.beginPath();
    path.forEach((p, i) => { const q = toScreen(p[0], p[1]); if (i) ctx.lineTo(q[0], q[1]); else ctx.moveTo(q[0], q[1]); });
    ctx.stroke(); ctx.setLineDash([]);
  }
  const dt = performance.now() - t0;
  S.frames.push(dt);
  if (S.frames.length > 600) S.frames.shift();
}

function frame() {
  if (dirty) { dirty = false; draw(); }
  requestAnimationFrame(frame);
}

// ---- input: selection, goals, paths, pan and zoom ----
function tool() { return document.querySelector('input[name=tool]:checked').value; }

function robotAt(px, py) {
  for (const id of S.order) {
    const r = S.robots[id];
    if (!r || r.x === undefined) continue;
    const [x, y] = toScreen(r.x, r.y);
    if (Math.hypot(x - px, y - py) < Math.max(12, view.scale * 0.4)) return id;
  }
  return null;
}

let drag = null;
canvas.addEventListener('contextmenu', (e) => e.preventDefault());
canvas.addEventListener('mousedown', (e) => {
  canvas.focus();
  if (e.button === 2 || tool() === 'pan') {
    drag = {x: e.offsetX, y: e.offsetY, cx: view.cx, cy: view.cy};
    view.auto = false;
  }
});
window.addEventListener('mousemove', (e) => {
  if (!drag) return;
  const r = canvas.getBoundingClientRect();
  view.cx = drag.cx - (e.clientX - r.left - drag.x) / view.scale;
  view.cy = drag.cy + (e.clientY - r.top - drag.y) / view.scale;
  dirty = true;
});
window.addEventListener('mouseup', () => { drag = null; });
canvas.addEventListener('click', (e) => {
  if (tool() === 'pan') return;
  const hit = robotAt(e.offsetX, e.offsetY);
  if (hit) { select(hit); return; }
  const [x, y] = toWorld(e.offsetX, e.offsetY);
  if (!S.selected) { say('select a robot first'); return; }
  if (tool() === 'goal') {
    if (send({op: 'goal', robot: S.selected, x, y})) {
      S.goals[S.selected] = [x, y];
      say('goal (' + x.toFixed(2) + ', ' + y.toFixed(2) + ') sent to ' + S.selected);
    }
  } else if (tool() === 'path') {
    path.push([x, y]);
    say('path: ' + path.length + ' points — double-click or Enter sends, Esc cancels');
  }
  dirty = true;
});
function sendPath() {
  if (path.length && S.selected && send({op: 'path', robot: S.selected, points: path})) {
    S.goals[S.selected] = path[path.length - 1];
    say('path of ' + path.length + ' points sent to ' + S.selected);
  }
  path = [];
  dirty = true;
}
canvas.addEventListener('dblclick', () => { if (tool() === 'path') sendPath(); });
canvas.addEventListener('wheel', (e) => {
  e.preventDefault();
  view.auto = false;
  const [wx, wy] = toWorld(e.offsetX, e.offsetY);
  view.scale = Math.max(2, Math.min(400, view.scale * (e.deltaY < 0 ? 1.2 : 1 / 1.2)));
  const [nx, ny] = toWorld(e.offsetX, e.offsetY);
  view.cx += wx - nx; view.cy += wy - ny;
  dirty = true;
}, {passive: false});

// ---- keyboard teleop with a dead-man: only while keys are held ----
const held = new Set();
let teleopTimer = null;
const keys = {ArrowUp: 'f', KeyW: 'f', ArrowDown: 'b', KeyS: 'b', ArrowLeft: 'l', KeyA: 'l', ArrowRight: 'r', KeyD: 'r'};
function teleopTick() {
  if (!S.selected) return;
  const lin = (held.has('f') ? 0.5 : 0) - (held.has('b') ? 0.3 : 0);
  const ang = (held.has('l') ? 0.8 : 0) - (held.has('r') ? 0.8 : 0);
  send({op: 'teleop', robot: S.selected, linear: lin, angular: ang});
}
canvas.addEventListener('keydown', (e) => {
  if (e.key === 'Enter' && tool() === 'path') { sendPath(); return; }
  if (e.key === 'Escape') { path = []; dirty = true; say('path cancelled'); return; }
  const k = keys[e.code];
  if (!k) return;
  e.preventDefault();
  held.add(k);
  if (!teleopTimer) { teleopTick(); teleopTimer = setInterval(teleopTick, 100); }
});
function release() {
  held.clear();
  if (teleopTimer) {
    clearInterval(teleopTimer); teleopTimer = null;
    if (S.selected) send({op: 'teleop', robot: S.selected, linear: 0, angular: 0});
  }
}
canvas.addEventListener('keyup', (e) => {
  const k = keys[e.code];
  if (!k) return;
  held.delete(k);
  if (!held.size) release();
});
canvas.addEventListener('blur', release);
window.addEventListener('blur', release);

document.getElementById('stop-all').onclick = () => send({op: 'stop', robot: 'all'});
document.getElementById('resume-all').onclick = () => send({op: 'resume', robot: 'all'});

resize();
connect();
requestAnimationFrame(frame);
