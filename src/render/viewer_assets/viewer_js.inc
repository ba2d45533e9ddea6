R"CNV_JS(
(function () {
'use strict';
// chargenav replay viewer (docs/viewer.md). Everything it shows comes from the
// trace embedded in #trace-data (schema: docs/simulation.md, "Trace schema");
// every optional key may be absent and is then simply not drawn.
var errors = [];
window.addEventListener('error', function (e) { errors.push(String((e && e.message) || e)); });

var $ = function (id) { return document.getElementById(id); };
var isNum = function (v) { return typeof v === 'number' && isFinite(v); };
var isPt = function (p) { return Array.isArray(p) && p.length >= 2 && isNum(p[0]) && isNum(p[1]); };
var DASH = '\u2013';
function fmt(v, d) {
  if (!isNum(v)) return (v === undefined || v === null) ? DASH : String(v);
  return v.toFixed(d === undefined ? 2 : d);
}
function esc(s) {
  return String(s).replace(/[&<>"]/g, function (c) { return { '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;' }[c]; });
}
function clamp(v, lo, hi) { return v < lo ? lo : (v > hi ? hi : v); }

// ---- URL fragment parameters: #step=N&speed=S&play&zoom=Z&follow&selftest&probe=x,y;x,y
var params = {};
(location.hash || '').replace(/^#/, '').split('&').forEach(function (kv) {
  if (!kv) return;
  var i = kv.indexOf('=');
  var k = decodeURIComponent(i < 0 ? kv : kv.slice(0, i));
  params[k] = i < 0 ? '' : decodeURIComponent(kv.slice(i + 1));
});
var SELFTEST = Object.prototype.hasOwnProperty.call(params, 'selftest');

// ---- palette (legend and selftest use the same constants)
var COL = {
  outside: '#e3e7ed', frame: '#8a939f', grid: 'rgba(0,0,0,0.13)',
  free: [255, 255, 255], obstacle: [0, 0, 0], hidden: [150, 156, 164], marked: [239, 124, 0],
  justRevealed: '#e53935',
  global: '#7e2f8e', oldPlan: 'rgba(126,47,142,0.30)', raw: '#edb120', key: '#7e2f8e',
  driven: '#0072bd', chosen: '#e4007c', inadmissible: 'rgba(105,105,105,0.55)',
  target: '#d62728', start: '#2ca02c', goal: '#d62728',
  moving: '#ffe600', movingEdge: '#d95319', movingSeenEdge: '#7a2500', track: 'rgba(217,83,25,0.80)',
  tracked: '#8e24aa',
  sensor: 'rgba(30,136,229,0.55)', collision: '#c62828',
  robotRGB: [30, 136, 229], robotEdge: '#0d47a1', heading: '#ffffff', velocity: '#1d2430'
};
COL.robot = 'rgb(' + COL.robotRGB.join(',') + ')';
var VIRIDIS = [[68, 1, 84], [71, 44, 122], [59, 81, 139], [44, 113, 142], [33, 144, 141],
               [39, 173, 129], [92, 200, 99], [170, 220, 50], [253, 231, 37]];
function ramp(t) {
  t = isNum(t) ? clamp(t, 0, 1) : 0;
  var f = t * (VIRIDIS.length - 1), i = Math.min(VIRIDIS.length - 2, Math.floor(f)), u = f - i;
  var a = VIRIDIS[i], b = VIRIDIS[i + 1];
  return 'rgb(' + [0, 1, 2].map(function (c) { return Math.round(a[c] + (b[c] - a[c]) * u); }).join(',') + ')';
}

var canvas = $('view'), ctx = canvas.getContext('2d', { willReadFrequently: SELFTEST });
var strip = $('strip'), sctx = strip.getContext('2d');
var stats = {};

function main() {
  var T = JSON.parse($('trace-data').textContent);
  var OPT = JSON.parse($('viewer-options').textContent);

  // ---- the trace
  var M = T.map, MW = M.width, MH = M.height, RES = M.resolution, OX = M.origin[0], OY = M.origin[1];
  var WW = MW * RES, WH = MH * RES;
  var SC = (T.scenario && typeof T.scenario === 'object') ? T.scenario : {};
  var EP = (SC.episode && typeof SC.episode === 'object') ? SC.episode : {};
  var ROBOT = (SC.robot && typeof SC.robot === 'object') ? SC.robot : {};
  // episode.sensor.range_m (the declared name); episode.sensor_range_m in traces written before issue 11.
  var SENSOR = (EP.sensor && isNum(EP.sensor.range_m)) ? EP.sensor.range_m : (isNum(EP.sensor_range_m) ? EP.sensor_range_m : null);
  var GOALTOL = isNum(EP.goal_tolerance_m) ? EP.goal_tolerance_m : null;
  var PLANS = Array.isArray(T.global_paths) ? T.global_paths : [];
  var EVENTS = Array.isArray(T.events) ? T.events : [];
  var MOVERS = Array.isArray(T.moving_obstacles) ? T.moving_obstacles : [];
  var RESULT = (T.result && typeof T.result === 'object') ? T.result : null;
  var STEPS = T.steps;
  var PERIOD = isNum(T.control_period_s) ? T.control_period_s : (isNum(EP.control_period_s) ? EP.control_period_s : 0.1);
  var FP = (function () {
    var f = ROBOT.footprint;
    if (f && f.shape === 'rectangle' && isNum(f.length_m) && isNum(f.width_m)) return { rect: true, l: f.length_m, w: f.width_m, back: f.length_m / 2 };
    if (f && isNum(f.radius_m)) return { rect: false, r: f.radius_m, back: f.radius_m };
    var r = Math.max(0.3, 0.4 * RES);
    return { rect: false, r: r, back: r, guessed: true };
  })();

  // Frames: one per control step, plus the state after the last cycle (trace.final).
  var frames = STEPS.map(function (s, i) { return { s: s, step: i, fin: false }; });
  if (T.final && isPt(T.final.pose)) frames.push({ s: T.final, step: STEPS.length - 1, fin: true });
  var NF = frames.length;
  var START = isPt(SC.start) ? SC.start : (STEPS.length ? STEPS[0].pose : null);
  var GOAL = isPt(SC.goal) ? SC.goal : null;
  function tOf(k) { var t = frames[k] && frames[k].s.t; return isNum(t) ? t : k * PERIOD; }
  function stepOf(k) { return frames[k] ? STEPS[frames[k].step] : null; }  // final frame -> last step
  function movingOf(k) { var s = stepOf(k); return s && Array.isArray(s.moving) ? s.moving : []; }
  function planIndexOf(k) {
    var s = stepOf(k);
    if (s && isNum(s.plan_index) && s.plan_index >= 0 && s.plan_index < PLANS.length) return s.plan_index;
    var t = tOf(k), best = PLANS.length ? 0 : -1;
    for (var j = 0; j < PLANS.length; j++) if (isNum(PLANS[j].t) && PLANS[j].t <= t + 1e-9 && PLANS[j].found !== false) best = j;
    return best;
  }

  // ---- unknown obstacles: the step at which each is revealed (Infinity = never)
  var revealAt = new Map();
  (Array.isArray(T.unknown_cells) ? T.unknown_cells : []).forEach(function (c) {
    if (isPt(c)) revealAt.set(c[1] * MW + c[0], Infinity);
  });
  function markRevealed(c, k) {
    if (!isPt(c) || c[0] < 0 || c[1] < 0 || c[0] >= MW || c[1] >= MH) return;
    var key = c[1] * MW + c[0], cur = revealAt.get(key);
    if (cur === undefined || cur > k) revealAt.set(key, k);
  }
  if (Array.isArray(T.initial_revealed)) {
    T.initial_revealed.forEach(function (c) { markRevealed(c, 0); });
  } else if (START && SENSOR !== null) {
    // NB: the simulator senses once before the first step without tracing it; the
    // same rule (sim/sensing: the cell's square within range) reconstructs it.
    revealAt.forEach(function (v, key) {
      var x = key % MW, y = Math.floor(key / MW);
      var lx = OX + x * RES, ly = OY + y * RES;
      var dx = Math.max(lx - START[0], 0, START[0] - (lx + RES)), dy = Math.max(ly - START[1], 0, START[1] - (ly + RES));
      if (Math.hypot(dx, dy) <= SENSOR) revealAt.set(key, 0);
    });
  }
  STEPS.forEach(function (s, k) { if (Array.isArray(s.revealed)) s.revealed.forEach(function (c) { markRevealed(c, k); }); });

  // ---- a lidar's marks: per cell, the steps at which its mark changed and to what
  var markHist = new Map();
  STEPS.forEach(function (s, k) {
    if (!Array.isArray(s.marks)) return;
    s.marks.forEach(function (m) {
      if (!Array.isArray(m) || m.length !== 3 || m[0] < 0 || m[1] < 0 || m[0] >= MW || m[1] >= MH) return;
      var key = m[1] * MW + m[0], h = markHist.get(key);
      if (!h) { h = []; markHist.set(key, h); }
      h.push([k, m[2] === 1]);
    });
  });
  function markedAt(h, step) {  // NB: h is in step order; the last change at or before `step`
    var on = false;
    for (var i = 0; i < h.length && h[i][0] <= step; i++) on = h[i][1];
    return on;
  }

  // ---- the map raster: one pixel per cell, drawn scaled without smoothing
  var mapCanvas = document.createElement('canvas');
  mapCanvas.width = MW; mapCanvas.height = MH;
  var mctx = mapCanvas.getContext('2d'), img = mctx.createImageData(MW, MH);
  function setCell(x, y, rgb) {
    var i = ((MH - 1 - y) * MW + x) * 4;
    img.data[i] = rgb[0]; img.data[i + 1] = rgb[1]; img.data[i + 2] = rgb[2]; img.data[i + 3] = 255;
  }
  for (var r = 0; r < MH; r++) {
    var row = M.rows[r];
    for (var x = 0; x < MW; x++) setCell(x, MH - 1 - r, row.charCodeAt(x) === 35 ? COL.obstacle : COL.free);
  }
  var mapStep = null, mapCounts = { hidden: 0, shown: 0, marks: 0 };
  function updateMap(step) {
    stats.hidden_cells = mapCounts.hidden; stats.revealed_cells = mapCounts.shown; stats.marks = mapCounts.marks;
    var key = step + (layers.marks ? ':m' : '');
    if (key === mapStep) return;
    mapStep = key;
    var hidden = 0, shown = 0, marks = 0;
    revealAt.forEach(function (at, key) {
      var on = at <= step;
      if (on) shown++; else hidden++;
      setCell(key % MW, Math.floor(key / MW), on ? COL.obstacle : COL.hidden);
    });
    markHist.forEach(function (h, key) {
      var x = key % MW, y = Math.floor(key / MW), on = markedAt(h, step);
      if (on) marks++;
      var base = revealAt.has(key) ? (revealAt.get(key) <= step ? COL.obstacle : COL.hidden)
                                   : (M.rows[MH - 1 - y].charCodeAt(x) === 35 ? COL.obstacle : COL.free);
      setCell(x, y, on && layers.marks ? COL.marked : base);
    });
    mapCounts = { hidden: hidden, shown: shown, marks: marks };
    stats.hidden_cells = hidden; stats.revealed_cells = shown; stats.marks = marks;
    mctx.putImageData(img, 0, 0);
  }

  // ---- view transform: world (x right, y up) -> canvas CSS pixels (y down)
  var cw = 1, ch = 1, dpr = 1, userView = false, follow = false;
  var view = { s: 1, cx: OX + WW / 2, cy: OY + WH / 2 };
  function fit() {
    var mx = 28, my = 42;  // NB: my leaves room for the step label and the scale bar
    view.s = Math.max(1e-6, Math.min((cw - 2 * mx) / WW, (ch - 2 * my) / WH));
    view.cx = OX + WW / 2; view.cy = OY + WH / 2;
  }
  function X(x) { return cw / 2 + (x - view.cx) * view.s; }
  function Y(y) { return ch / 2 - (y - view.cy) * view.s; }
  function WX(px) { return view.cx + (px - cw / 2) / view.s; }
  function WY(py) { return view.cy - (py - ch / 2) / view.s; }

  // ---- layers the legend toggles
  var layers = { candidates: !!OPT.show_candidates, raw: !!OPT.show_raw_path, old: !!OPT.show_old_paths,
                 sensor: !!OPT.show_sensor_range, tracks: !!OPT.show_tracks, global: true, driven: true, moving: true,
                 tracked: true, marks: true };
  var TRACK_WINDOW = isNum(OPT.track_window_s) ? OPT.track_window_s : 0;
  var HORIZON = (function () {
    var o = T.options && T.options.dwa && T.options.dwa.rollout;
    return o && isNum(o.horizon_s) && o.horizon_s > 0 ? o.horizon_s : 2;
  })();

  // ---- drawing primitives
  function polyline(pts, color, width, dash, alpha) {
    if (!Array.isArray(pts)) return 0;
    var n = 0;
    ctx.beginPath();
    for (var i = 0; i < pts.length; i++) {
      var p = pts[i];
      if (!isPt(p)) continue;
      if (n === 0) ctx.moveTo(X(p[0]), Y(p[1])); else ctx.lineTo(X(p[0]), Y(p[1]));
      n++;
    }
    if (n === 0) return 0;
    ctx.save();
    if (alpha !== undefined) ctx.globalAlpha = alpha;
    ctx.strokeStyle = color; ctx.lineWidth = width; ctx.lineJoin = 'round'; ctx.lineCap = 'round';
    ctx.setLineDash(dash || []);
    if (n === 1) { ctx.fillStyle = color; ctx.beginPath(); ctx.arc(X(pts[0][0]), Y(pts[0][1]), width, 0, 7); ctx.fill(); }
    else ctx.stroke();
    ctx.restore();
    return n;
  }
  function dot(p, rpx, fill, edge) {
    ctx.beginPath(); ctx.arc(X(p[0]), Y(p[1]), rpx, 0, 2 * Math.PI);
    ctx.fillStyle = fill; ctx.fill();
    if (edge) { ctx.strokeStyle = edge; ctx.lineWidth = 1; ctx.stroke(); }
  }
  function arrowPx(x0, y0, x1, y1, color, width, head) {
    var dx = x1 - x0, dy = y1 - y0, L = Math.hypot(dx, dy);
    if (L < 1e-6) return;
    var ux = dx / L, uy = dy / L, h = Math.min(head, 0.45 * L);
    ctx.strokeStyle = color; ctx.fillStyle = color; ctx.lineWidth = width; ctx.lineCap = 'butt'; ctx.setLineDash([]);
    ctx.beginPath(); ctx.moveTo(x0, y0); ctx.lineTo(x1 - ux * h * 0.8, y1 - uy * h * 0.8); ctx.stroke();
    ctx.beginPath(); ctx.moveTo(x1, y1);
    ctx.lineTo(x1 - ux * h - uy * h * 0.5, y1 - uy * h + ux * h * 0.5);
    ctx.lineTo(x1 - ux * h + uy * h * 0.5, y1 - uy * h - ux * h * 0.5);
    ctx.closePath(); ctx.fill();
  }
  function cross(x, y, r, color, width) {
    ctx.strokeStyle = color; ctx.lineWidth = width; ctx.setLineDash([]); ctx.lineCap = 'round';
    ctx.beginPath(); ctx.moveTo(x - r, y - r); ctx.lineTo(x + r, y + r); ctx.moveTo(x + r, y - r); ctx.lineTo(x - r, y + r); ctx.stroke();
  }

  function drawRobot(p, twist) {
    var x = X(p[0]), y = Y(p[1]), th = isNum(p[2]) ? p[2] : 0, s = view.s;
    // Velocity (world frame) under the body: v_world = R(theta) [vx, vy], 1 s long.
    if (Array.isArray(twist) && isNum(twist[0]) && isNum(twist[1])) {
      var c = Math.cos(th), sn = Math.sin(th);
      var vx = c * twist[0] - sn * twist[1], vy = sn * twist[0] + c * twist[1];
      if (Math.hypot(vx, vy) * s > 3) arrowPx(x, y, X(p[0] + vx), Y(p[1] + vy), COL.velocity, 1.6, 8);
    }
    ctx.save();
    ctx.translate(x, y); ctx.rotate(-th);  // NB: canvas y points down, so a world CCW angle is -th here
    ctx.beginPath();
    if (FP.rect) ctx.rect(-FP.l / 2 * s, -FP.w / 2 * s, FP.l * s, FP.w * s);
    else ctx.arc(0, 0, FP.r * s, 0, 2 * Math.PI);
    ctx.fillStyle = COL.robot; ctx.fill();
    ctx.strokeStyle = COL.robotEdge; ctx.lineWidth = 1.5; ctx.setLineDash([]); ctx.stroke();
    var front = (FP.rect ? FP.l / 2 : FP.r) * s;
    arrowPx(0.08 * front, 0, 0.92 * front, 0, COL.heading, Math.max(1.5, Math.min(3, front * 0.12)), Math.max(4, front * 0.35));
    ctx.restore();
    var size = (FP.rect ? Math.max(FP.l, FP.w) / 2 : FP.r) * s;
    if (size < 7) {  // keep a tiny robot findable on a large map
      ctx.beginPath(); ctx.arc(x, y, 9, 0, 2 * Math.PI);
      ctx.strokeStyle = COL.robotEdge; ctx.lineWidth = 1.5; ctx.stroke();
    }
  }

  function drawMover(j, m, seen) {
    var spec = MOVERS[j] || {};
    var size = isNum(spec.size) ? spec.size : 0.5 * RES;
    var x = X(m[0]), y = Y(m[1]), h = size * view.s;
    ctx.beginPath();
    if (spec.shape === 'circle') ctx.arc(x, y, h, 0, 2 * Math.PI); else ctx.rect(x - h, y - h, 2 * h, 2 * h);
    ctx.fillStyle = COL.moving; ctx.fill();
    ctx.strokeStyle = seen ? COL.movingSeenEdge : COL.movingEdge; ctx.lineWidth = seen ? 2.2 : 1.2; ctx.setLineDash([]);
    ctx.stroke();
    if (isNum(m[2]) && isNum(m[3]) && Math.hypot(m[2], m[3]) * view.s > 3)
      arrowPx(x, y, X(m[0] + m[2]), Y(m[1] + m[3]), COL.movingSeenEdge, 1.3, 6);
  }

  function niceLength(target) {
    var p = Math.pow(10, Math.floor(Math.log10(target))), best = p;
    [1, 2, 5, 10].forEach(function (f) { if (f * p <= target) best = f * p; });
    return best;
  }

  // ---- the frame
  var cur = 0;
  function draw() {
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    ctx.setLineDash([]);
    ctx.fillStyle = COL.outside; ctx.fillRect(0, 0, cw, ch);
    stats = { candidates: 0, moving: 0, tracked: 0, chosen: 0, collisions: 0 };
    var fr = frames[cur] || null, s = fr ? fr.s : null, st = stepOf(cur);
    var pose = s && isPt(s.pose) ? s.pose : START;
    if (follow && pose) { view.cx = pose[0]; view.cy = pose[1]; }

    // 1. Map: free white, known obstacles black, unknown ones grey until revealed.
    updateMap(fr ? fr.step : -1);
    ctx.imageSmoothingEnabled = false;
    var mx0 = X(OX), my0 = Y(OY + WH), mw = WW * view.s, mh = WH * view.s;
    ctx.drawImage(mapCanvas, mx0, my0, mw, mh);
    var cpx = RES * view.s;
    if (cpx >= 8) {
      ctx.strokeStyle = COL.grid; ctx.lineWidth = 1; ctx.beginPath();
      var i0 = Math.max(0, Math.floor((WX(0) - OX) / RES)), i1 = Math.min(MW, Math.ceil((WX(cw) - OX) / RES));
      var j0 = Math.max(0, Math.floor((WY(ch) - OY) / RES)), j1 = Math.min(MH, Math.ceil((WY(0) - OY) / RES));
      for (var i = i0; i <= i1; i++) { var gx = Math.round(X(OX + i * RES)) + 0.5; ctx.moveTo(gx, Math.max(0, my0)); ctx.lineTo(gx, Math.min(ch, my0 + mh)); }
      for (var j = j0; j <= j1; j++) { var gy = Math.round(Y(OY + j * RES)) + 0.5; ctx.moveTo(Math.max(0, mx0), gy); ctx.lineTo(Math.min(cw, mx0 + mw), gy); }
      ctx.stroke();
    }
    ctx.strokeStyle = COL.frame; ctx.lineWidth = 1; ctx.strokeRect(Math.round(mx0) - 0.5, Math.round(my0) - 0.5, Math.round(mw) + 1, Math.round(mh) + 1);
    if (st && !fr.fin && Array.isArray(st.revealed)) {  // revealed in this very step
      ctx.strokeStyle = COL.justRevealed; ctx.lineWidth = 2;
      st.revealed.forEach(function (c) { if (isPt(c)) ctx.strokeRect(X(OX + c[0] * RES) + 1, Y(OY + (c[1] + 1) * RES) + 1, cpx - 2, cpx - 2); });
    }

    // 2. Global plans: earlier ones faint, the raw A* path, the current one dashed with its key points.
    var pi = planIndexOf(cur), plan = pi >= 0 ? PLANS[pi] : null;
    stats.plan_index = pi;
    if (layers.old) for (var q = 0; q < pi; q++) polyline(PLANS[q].path, COL.oldPlan, 1.6, [7, 5]);
    if (plan && layers.raw) polyline(plan.raw, COL.raw, 1.6, [3, 3]);
    if (plan && layers.global) {
      polyline(plan.path, COL.global, 2.2, [9, 6]);
      var kidx = st && isNum(st.key_index) ? st.key_index : -1;
      if (Array.isArray(plan.key_points)) plan.key_points.forEach(function (kp, n) {
        if (isPt(kp)) dot(kp, 3.6, n < kidx ? 'rgba(126,47,142,0.35)' : COL.key, n < kidx ? null : '#ffffff');
      });
    }

    // 3. Moving-obstacle tracks (over the track window), then the driven path.
    var tNow = tOf(cur);
    if (layers.tracks && MOVERS.length + movingOf(cur).length > 0) {
      var nm = movingOf(cur).length;
      for (var m = 0; m < nm; m++) {
        ctx.beginPath(); var n = 0;
        for (var k = 0; k <= cur && k < NF; k++) {
          if (frames[k].fin) break;
          if (TRACK_WINDOW > 0 && tOf(k) < tNow - TRACK_WINDOW) continue;
          var mv = frames[k].s.moving;
          if (!Array.isArray(mv) || !isPt(mv[m])) continue;
          if (n++ === 0) ctx.moveTo(X(mv[m][0]), Y(mv[m][1])); else ctx.lineTo(X(mv[m][0]), Y(mv[m][1]));
        }
        ctx.strokeStyle = COL.track; ctx.lineWidth = 1.3; ctx.setLineDash([]); ctx.stroke();
      }
    }
    if (layers.driven && NF > 0) {
      ctx.beginPath();
      for (var d = 0; d <= cur; d++) { var pp = frames[d].s.pose; if (d === 0) ctx.moveTo(X(pp[0]), Y(pp[1])); else ctx.lineTo(X(pp[0]), Y(pp[1])); }
      ctx.strokeStyle = COL.driven; ctx.lineWidth = 2.4; ctx.lineJoin = 'round'; ctx.setLineDash([]); ctx.stroke();
    }

    // 4. Sensor range, DWA candidates coloured by score, the chosen trajectory.
    if (layers.sensor && SENSOR !== null && pose) {
      ctx.beginPath(); ctx.arc(X(pose[0]), Y(pose[1]), SENSOR * view.s, 0, 2 * Math.PI);
      ctx.strokeStyle = COL.sensor; ctx.lineWidth = 1.2; ctx.setLineDash([4, 4]); ctx.stroke(); ctx.setLineDash([]);
    }
    if (st && !fr.fin && layers.candidates && Array.isArray(st.candidates)) {
      var lo = Infinity, hi = -Infinity;
      st.candidates.forEach(function (c) { if (c && c.admissible !== false && isNum(c.total)) { lo = Math.min(lo, c.total); hi = Math.max(hi, c.total); } });
      st.candidates.forEach(function (c) {
        if (!c || c.admissible !== false) return;
        stats.candidates += polyline(c.poses, COL.inadmissible, 1.1, [2, 3]) > 0 ? 1 : 0;
      });
      st.candidates.forEach(function (c) {
        if (!c || c.admissible === false) return;
        var t = (isNum(c.total) && hi > lo) ? (c.total - lo) / (hi - lo) : 1;
        stats.candidates += polyline(c.poses, ramp(t), 1.8) > 0 ? 1 : 0;
      });
    }
    if (st && !fr.fin && Array.isArray(st.chosen) && st.chosen.length) {
      polyline(st.chosen, '#ffffff', 5.5);
      stats.chosen = polyline(st.chosen, COL.chosen, 2.8) > 0 ? 1 : 0;
    }

    // 5. Moving obstacles (bold outline: seen by the robot), collisions, start, goal, local target.
    if (layers.moving) {
      var seen = {};
      if (st && Array.isArray(st.seen)) st.seen.forEach(function (i) { seen[i] = true; });
      movingOf(cur).forEach(function (mv, j) { if (isPt(mv)) { drawMover(j, mv, !!seen[j]); stats.moving++; } });
    }
    // 5b. What the lidar's tracker gave the DWA (dashed: the disc now; dotted: grown over
    //     the DWA's horizon, the trace's options.dwa.rollout.horizon_s, else 2 s).
    if (layers.tracked && st && Array.isArray(st.tracked)) {
      st.tracked.forEach(function (o) {
        if (!Array.isArray(o) || o.length < 6 || !isPt(o)) return;
        var x = X(o[0]), y = Y(o[1]);
        ctx.beginPath(); ctx.arc(x, y, Math.max(2, o[4] * view.s), 0, 2 * Math.PI);
        ctx.strokeStyle = COL.tracked; ctx.lineWidth = 1.8; ctx.setLineDash([5, 3]); ctx.stroke();
        if (isNum(o[5]) && o[5] > 0) {
          ctx.beginPath(); ctx.arc(x, y, (o[4] + HORIZON * o[5]) * view.s, 0, 2 * Math.PI);
          ctx.lineWidth = 1; ctx.setLineDash([1, 3]); ctx.stroke();
        }
        ctx.setLineDash([]);
        if (isNum(o[2]) && isNum(o[3]) && Math.hypot(o[2], o[3]) * view.s > 3)
          arrowPx(x, y, X(o[0] + o[2]), Y(o[1] + o[3]), COL.tracked, 1.3, 6);
        stats.tracked++;
      });
    }
    EVENTS.forEach(function (e) {
      if (e && e.type === 'collision' && isPt(e.pose) && isNum(e.t) && e.t <= tNow + 1e-9) {
        cross(X(e.pose[0]), Y(e.pose[1]), 7, '#ffffff', 5); cross(X(e.pose[0]), Y(e.pose[1]), 7, COL.collision, 2.6); stats.collisions++;
      }
    });
    if (START) {
      var sx = X(START[0]), sy = Y(START[1]);
      ctx.beginPath(); ctx.moveTo(sx, sy - 9); ctx.lineTo(sx + 8, sy + 6); ctx.lineTo(sx - 8, sy + 6); ctx.closePath();
      ctx.fillStyle = COL.start; ctx.fill(); ctx.strokeStyle = '#10361a'; ctx.lineWidth = 1.2; ctx.stroke();
    }
    if (GOAL) {
      if (GOALTOL !== null && GOALTOL * view.s > 8) {
        ctx.beginPath(); ctx.arc(X(GOAL[0]), Y(GOAL[1]), GOALTOL * view.s, 0, 2 * Math.PI);
        ctx.strokeStyle = 'rgba(214,39,40,0.6)'; ctx.lineWidth = 1; ctx.setLineDash([3, 3]); ctx.stroke(); ctx.setLineDash([]);
      }
      dot(GOAL, 7, COL.goal, '#4a0b0b');
    }
    if (st && !fr.fin && isPt(st.target)) {
      var tx = X(st.target[0]), ty = Y(st.target[1]);
      ctx.beginPath(); ctx.arc(tx, ty, 7, 0, 2 * Math.PI); ctx.strokeStyle = '#ffffff'; ctx.lineWidth = 4; ctx.stroke();
      ctx.strokeStyle = COL.target; ctx.lineWidth = 2; ctx.stroke();
      ctx.beginPath(); ctx.moveTo(tx - 11, ty); ctx.lineTo(tx - 3, ty); ctx.moveTo(tx + 3, ty); ctx.lineTo(tx + 11, ty);
      ctx.moveTo(tx, ty - 11); ctx.lineTo(tx, ty - 3); ctx.moveTo(tx, ty + 3); ctx.lineTo(tx, ty + 11); ctx.lineWidth = 1.5; ctx.stroke();
    }

    // 6. The robot: footprint, heading arrow, velocity.
    if (pose) drawRobot(pose, s ? s.twist : null);

    // 7. Scale bar.
    var L = niceLength(110 / view.s), Lpx = L * view.s, bx = 14, by = ch - 18;
    ctx.fillStyle = 'rgba(255,255,255,0.85)'; ctx.fillRect(bx - 6, by - 18, Lpx + 12 + 40, 28);
    ctx.strokeStyle = '#1d2430'; ctx.lineWidth = 2; ctx.beginPath();
    ctx.moveTo(bx, by - 4); ctx.lineTo(bx, by); ctx.lineTo(bx + Lpx, by); ctx.lineTo(bx + Lpx, by - 4); ctx.stroke();
    ctx.fillStyle = '#1d2430'; ctx.font = '12px ui-monospace, "DejaVu Sans Mono", monospace';
    ctx.fillText((L >= 1 ? L : L.toPrecision(1)) + ' m', bx + Lpx + 6, by + 1);
  }

  // ---- side panels
  function kv(rows) {
    return rows.map(function (r) {
      if (r === null) return '<tr class="sep"><td colspan="2"></td></tr>';
      return '<tr><td class="k">' + esc(r[0]) + '</td><td class="v">' + esc(r[1]) + '</td></tr>';
    }).join('').replace(/<tr class="sep"><td colspan="2"><\/td><\/tr><tr>/g, '<tr class="sep">');
  }
  function vec(a, d, unit) {
    if (!Array.isArray(a)) return DASH;
    return a.map(function (v) { return fmt(v, d); }).join(', ') + (unit ? ' ' + unit : '');
  }
  var DEG = 180 / Math.PI;
  function updateStepPanel() {
    var fr = frames[cur], rows = [];
    if (!fr) { $('step-table').innerHTML = kv([['Step', 'no steps in the trace']]); return; }
    var s = fr.s, st = stepOf(cur), p = s.pose, tw = s.twist;
    rows.push(['Step', fr.fin ? 'final state' : (cur + ' / ' + (STEPS.length - 1))]);
    rows.push(['Time', fmt(tOf(cur), 2) + ' s']);
    rows.push(null);
    rows.push(['Position x, y', fmt(p[0], 3) + ', ' + fmt(p[1], 3) + ' m']);
    rows.push(['Heading \u03b8', fmt(isNum(p[2]) ? p[2] * DEG : null, 1) + '\u00b0']);
    if (GOAL) rows.push(['Goal distance', fmt(Math.hypot(GOAL[0] - p[0], GOAL[1] - p[1]), 3) + ' m']);
    rows.push(null);
    if (Array.isArray(tw)) {
      rows.push(['Twist vx, vy', fmt(tw[0], 3) + ', ' + fmt(tw[1], 3) + ' m/s']);
      rows.push(['Twist \u03c9z', fmt(tw[2], 3) + ' rad/s']);
      rows.push(['Speed |v|', fmt(Math.hypot(tw[0], tw[1]), 3) + ' m/s']);
    }
    if (!fr.fin) {
      if (Array.isArray(s.command)) rows.push(['Command', vec(s.command, 2)]);
      if (Array.isArray(s.wheels)) {
        if (s.wheels.length === 4) {
          rows.push(['Wheels FL, FR', fmt(s.wheels[0], 2) + ', ' + fmt(s.wheels[1], 2) + ' rad/s']);
          rows.push(['Wheels RL, RR', fmt(s.wheels[2], 2) + ', ' + fmt(s.wheels[3], 2) + ' rad/s']);
        } else rows.push(['Wheels L, R', vec(s.wheels, 2, 'rad/s')]);
      }
      rows.push(null);
      if (s.dwa_status !== undefined) rows.push(['DWA status', s.dwa_status]);
      if (s.mode !== undefined) rows.push(['Mode', s.mode + (s.recovery ? ': ' + s.recovery : '')]);
      if (s.heading_weight !== undefined) rows.push(['Heading weight', fmt(s.heading_weight, 3)]);
      if (Array.isArray(s.candidates)) rows.push(['Candidates', s.candidates.length + (isNum(s.candidate_count) ? ' of ' + s.candidate_count : '')]);
      // NB: the simulator keeps the chosen candidate first (docs/simulation.md).
      var ch0 = Array.isArray(s.chosen) && Array.isArray(s.candidates) ? s.candidates[0] : null;
      var sig = function (v) { return isNum(v) ? Number(v.toPrecision(3)).toString() : DASH; };
      if (ch0 && isNum(ch0.total)) rows.push(['Chosen score', sig(ch0.total)]);
      // One row per critic (its normalised score): a single "head / dist / ..." row was
      // wider than the panel and pushed every value past its edge (issue 23).
      if (ch0 && Array.isArray(ch0.normalised) && Array.isArray(T.critics))
        T.critics.forEach(function (name, k) { rows.push(['critic ' + name, sig(ch0.normalised[k])]); });
      var plan = PLANS[planIndexOf(cur)];
      if (isNum(s.key_index)) rows.push(['Key point', (s.key_index + 1) + (plan && Array.isArray(plan.key_points) ? ' of ' + plan.key_points.length : '')]);
      if (isNum(s.path_s)) rows.push(['Path progress s', fmt(s.path_s, 2) + ' m']);
      if (isNum(planIndexOf(cur)) && plan) rows.push(['Global plan', '#' + planIndexOf(cur) + (plan.reason ? ' (' + plan.reason + ')' : '')]);
      if (Array.isArray(s.moving)) rows.push(['Moving seen', (Array.isArray(s.seen) ? s.seen.length : 0) + ' of ' + s.moving.length]);
      if (Array.isArray(s.tracked)) rows.push(['Tracked (lidar)', String(s.tracked.length)]);
      if (markHist.size) rows.push(['Lidar marks', String(mapCounts.marks)]);
      if (Array.isArray(s.revealed)) rows.push(['Cells revealed', String(s.revealed.length)]);
      if (isNum(s.cycle_time_s)) rows.push(['Cycle time', fmt(s.cycle_time_s * 1000, 2) + ' ms']);
    }
    $('step-table').innerHTML = kv(rows);
    var status = (!fr.fin && s.dwa_status && s.dwa_status !== 'ok') ? ' \u00b7 DWA: ' + s.dwa_status : '';
    if (!fr.fin && s.recovery) status += ' \u00b7 recovery: ' + s.recovery;
    $('ov-step').textContent = (fr.fin ? 'final' : 'step ' + cur + ' / ' + (STEPS.length - 1)) + ' \u00b7 t = ' + fmt(tOf(cur), 2) + ' s' + status;
    $('ov-step').style.color = status ? '#c62828' : '';
    $('time').textContent = 't = ' + fmt(tOf(cur), 2) + ' / ' + fmt(NF ? tOf(NF - 1) : 0, 2) + ' s';
    Array.prototype.forEach.call(document.querySelectorAll('#plans .row'), function (el) {
      el.classList.toggle('cur', Number(el.getAttribute('data-plan')) === planIndexOf(cur));
    });
  }
  function resultValue(key, v) {
    if (typeof v === 'boolean') return v ? 'yes' : 'no';
    if (v === null || v === undefined) return DASH;
    if (!isNum(v)) return String(v);
    if (Number.isInteger(v) && !/_(m|s|mps|rad)$/.test(key)) return String(v);
    if (/_s$/.test(key)) return v < 1 ? fmt(v * 1000, 3) + ' ms' : fmt(v, 3) + ' s';
    if (/_mps$/.test(key)) return fmt(v, 3) + ' m/s';
    if (/_m$/.test(key)) return fmt(v, 3) + ' m';
    if (/_rad$/.test(key)) return fmt(v, 4) + ' rad';
    return fmt(v, 3);
  }
  function resultLabel(key) {
    var k = key.replace(/_(m|s|mps|rad)$/, '').replace(/_/g, ' ').replace(/\bdwa\b/g, 'DWA');
    return k.charAt(0).toUpperCase() + k.slice(1);
  }
  // The result's keys in reading order (the JSON object itself is sorted by key).
  var RESULT_ORDER = ['outcome', 'success', 'message', 'collisions', 'travel_time_s', 'travel_length_m', 'mean_speed_mps',
    'min_clearance_m', 'min_static_clearance_m', 'min_moving_clearance_m', 'final_goal_distance_m', 'final_heading_error_rad',
    'global_path_length_m', 'key_points', 'replans', 'replans_blocked', 'replans_no_admissible', 'replans_no_progress',
    'replans_recovery', 'replan_failures', 'recoveries', 'recovery_clear', 'recovery_back_up', 'recovery_rotate',
    'recovery_replan', 'recovery_gave_up', 'no_admissible_cycles', 'revealed_cells', 'cycles', 'cycle_time_mean_s', 'cycle_time_max_s',
    'dwa_time_mean_s', 'initial_plan_time_s', 'wall_time_s', 'realtime_factor', 'preset', 'seed'];
  function buildStatic() {
    var name = (typeof SC.name === 'string' && SC.name) ? SC.name : '';
    $('title').textContent = OPT.title;
    var meta = [];
    if (T.preset) meta.push('preset ' + T.preset);
    if (T.seed !== undefined) meta.push('seed ' + T.seed);
    meta.push('map ' + MW + '\u00d7' + MH + ' @ ' + RES + ' m');
    meta.push(STEPS.length + ' steps');
    if (NF) meta.push(fmt(tOf(NF - 1), 1) + ' s');
    if (name && OPT.title.indexOf(name) < 0) meta.unshift(name);
    $('meta').textContent = meta.join(' \u00b7 ');
    var b = $('outcome');
    if (RESULT && RESULT.outcome !== undefined) {
      b.textContent = String(RESULT.outcome) + (RESULT.success === true ? ' \u2713' : '');
      b.className = 'badge ' + (RESULT.success === true ? 'good' : (RESULT.outcome === 'collision' ? 'bad' : 'warn'));
      if (RESULT.message) b.title = String(RESULT.message);
    }
    if (RESULT) {
      var rows = [];
      var keys = RESULT_ORDER.filter(function (k) { return k in RESULT; });
      Object.keys(RESULT).forEach(function (k) { if (keys.indexOf(k) < 0) keys.push(k); });
      keys.forEach(function (k) { rows.push([resultLabel(k), resultValue(k, RESULT[k])]); });
      $('result-table').innerHTML = kv(rows);
    } else $('result-table').innerHTML = kv([['Result', 'not in the trace']]);

    var ph = '';
    PLANS.forEach(function (p, j) {
      ph += '<div class="row" data-plan="' + j + '" data-t="' + (isNum(p.t) ? p.t : 0) + '"><span class="t">' + fmt(p.t, 2) + ' s</span><span>#' + j + ' ' +
        esc(p.reason || '') + ' \u00b7 ' + (p.found === false ? '<b style="color:#c62828">not found</b>' : fmt(p.length_m, 2) + ' m' +
        (Array.isArray(p.key_points) ? ', ' + p.key_points.length + ' key pts' : '') + (p.smoothed ? ', smoothed' : '')) + '</span></div>';
    });
    $('plans').innerHTML = ph || '<div style="color:#5f6b7a">no global plan in the trace</div>';
    var eh = '';
    EVENTS.forEach(function (e) {
      if (!e) return;
      var what = e.type === 'collision' ? '<b style="color:#c62828">collision</b> (' + esc(e.with || '?') + ')'
               : e.type === 'recovery' ? '<b style="color:#7b3fa0">recovery</b> ' + esc(e.action || '?') + ' (' + esc(e.reason || '?') + ', attempt ' +
                 esc(String(e.attempt)) + ')' + (e.ran === false ? ', skipped' : '') + (e.found === false ? ', not found' : '')
               : esc(e.type || 'event') + (e.reason ? ' (' + esc(e.reason) + ')' : '') + (e.found === false ? ', not found' : '');
      eh += '<div class="row" data-t="' + (isNum(e.t) ? e.t : 0) + '"><span class="t">' + fmt(e.t, 2) + ' s</span><span>' + what + '</span></div>';
    });
    $('events').innerHTML = eh || '<div style="color:#5f6b7a">no events</div>';
    Array.prototype.forEach.call(document.querySelectorAll('#plans .row, #events .row'), function (el) {
      el.addEventListener('click', function () { pause(); setFrame(frameAt(Number(el.getAttribute('data-t')))); });
    });

    var msgs = [];
    if (!NF) msgs.push('the trace has no steps');
    var p0 = PLANS[0];
    if (p0 && p0.found === false) msgs.push('no global path: ' + (p0.message || ''));
    if (FP.guessed) msgs.push('robot footprint not in the trace (drawn as a ' + fmt(FP.r, 2) + ' m disc)');
    if (msgs.length) { $('ov-msg').textContent = msgs.join(' \u00b7 '); $('ov-msg').style.display = 'block'; }
    buildLegend();
  }

  function sw(inner) { return '<svg width="30" height="16" viewBox="0 0 30 16">' + inner + '</svg>'; }
  function swLine(color, width, dash) { return sw('<line x1="2" y1="8" x2="28" y2="8" stroke="' + color + '" stroke-width="' + width + '"' + (dash ? ' stroke-dasharray="' + dash + '"' : '') + ' stroke-linecap="round"/>'); }
  function swRect(fill, edge) { return sw('<rect x="8" y="1.5" width="13" height="13" fill="' + fill + '" stroke="' + edge + '" stroke-width="1.2"/>'); }
  function rgbs(a) { return 'rgb(' + a.join(',') + ')'; }
  function buildLegend() {
    var grad = '<defs><linearGradient id="g-ramp">' + VIRIDIS.map(function (c, i) {
      return '<stop offset="' + (i / (VIRIDIS.length - 1)) + '" stop-color="' + rgbs(c) + '"/>'; }).join('') + '</linearGradient></defs>';
    var items = [
      [swRect('#000', '#000'), 'Known obstacle', null, 'static obstacle of the known map'],
      [swRect(rgbs(COL.hidden), '#7d838b'), 'Unknown (hidden)', null, 'static obstacle missing from the known map, not yet sensed'],
      [swRect('#000', COL.justRevealed), 'Sensed this step', null, 'unknown obstacle cells the sensor revealed in this step'],
      [swRect(rgbs(COL.marked), '#8a4700'), 'Lidar marks', 'marks', 'lidar: cells the controller marked from its scans, what it believes stands there (cleared when a beam passes through them)'],
      [swLine(COL.global, 2.2, '6 4'), 'Global path', 'global', 'the current global plan (dashed)'],
      [sw('<circle cx="15" cy="8" r="3.6" fill="' + COL.key + '" stroke="#fff"/>'), 'Key points', null, 'key points of the plan (faint: passed)'],
      [swLine(COL.oldPlan, 2, '6 4'), 'Earlier plans', 'old', 'global plans replaced by a re-plan'],
      [swLine(COL.raw, 2, '3 3'), 'Raw A* path', 'raw', 'the current plan before smoothing'],
      [swLine(COL.driven, 2.6), 'Driven path', 'driven', 'where the robot centre went (solid)'],
      [sw(grad + '<rect x="2" y="5" width="26" height="6" fill="url(#g-ramp)"/>'), 'Candidates', 'candidates', 'DWA candidate trajectories coloured by score, low (purple) to high (yellow)'],
      [swLine('rgb(105,105,105)', 1.4, '2 3'), 'Inadmissible', null, 'candidate trajectories rejected by the DWA'],
      [sw('<line x1="2" y1="8" x2="28" y2="8" stroke="#fff" stroke-width="5.5"/><line x1="2" y1="8" x2="28" y2="8" stroke="' + COL.chosen + '" stroke-width="2.8"/>'), 'Chosen', null, 'the trajectory the DWA chose in this step'],
      [sw('<circle cx="15" cy="8" r="5.5" fill="none" stroke="' + COL.target + '" stroke-width="2"/><path d="M6 8h4M20 8h4" stroke="' + COL.target + '"/>'), 'Local target', null, 'the key point the DWA steers to'],
      [sw('<rect x="6" y="3" width="17" height="10" fill="' + COL.robot + '" stroke="' + COL.robotEdge + '" stroke-width="1.2"/><path d="M10 8h9" stroke="#fff" stroke-width="1.6"/><path d="M21 8l-3-2.5v5z" fill="#fff"/>'), 'Robot, heading', null, 'the robot footprint and its heading'],
      [swLine(COL.velocity, 1.6), 'Velocity', null, 'the robot velocity in the world frame, as the distance in 1 s'],
      [sw('<circle cx="15" cy="8" r="6" fill="none" stroke="' + COL.sensor + '" stroke-dasharray="3 3"/>'), 'Sensor range', 'sensor', 'the range within which obstacles are sensed'],
      [swRect(COL.moving, COL.movingEdge), 'Moving obstacle', 'moving', 'moving obstacles (bold outline: seen by the robot; arrow: velocity, 1 s)'],
      [swLine(COL.track, 1.6), 'Obstacle track', 'tracks', 'where the moving obstacles went'],
      [sw('<circle cx="15" cy="8" r="5.5" fill="none" stroke="' + COL.tracked + '" stroke-width="1.8" stroke-dasharray="4 2"/>'), 'Tracked', 'tracked', 'lidar: the obstacles the tracker gave the DWA (dashed: now; dotted: grown over the DWA horizon; arrow: velocity, 1 s)'],
      [sw('<path d="M15 1.5l6.5 11.5h-13z" fill="' + COL.start + '" stroke="#10361a"/>'), 'Start', null, 'the start pose'],
      [sw('<circle cx="15" cy="8" r="5.5" fill="' + COL.goal + '" stroke="#4a0b0b"/>'), 'Goal', null, 'the goal (dashed circle: the goal tolerance)'],
      [sw('<path d="M10 3l10 10M20 3l-10 10" stroke="' + COL.collision + '" stroke-width="2.4"/>'), 'Collision', null, 'where a contact began']
    ];
    $('legend').innerHTML = items.map(function (it) {
      return '<div class="item' + (it[2] ? ' toggle' : '') + (it[2] && !layers[it[2]] ? ' off' : '') + '"' +
        (it[2] ? ' data-layer="' + it[2] + '"' : '') + ' title="' + esc(it[3] + (it[2] ? ' (click to show / hide)' : '')) + '">' +
        it[0] + '<span>' + esc(it[1]) + '</span></div>';
    }).join('');
    Array.prototype.forEach.call(document.querySelectorAll('#legend .toggle'), function (el) {
      el.addEventListener('click', function () { toggleLayer(el.getAttribute('data-layer')); });
    });
  }
  function toggleLayer(name) {
    layers[name] = !layers[name];
    var el = document.querySelector('#legend [data-layer="' + name + '"]');
    if (el) el.classList.toggle('off', !layers[name]);
    draw();
  }

  // ---- timeline strip: speed |v| (blue), |wz| (orange), plans and events
  var stripW = 1, stripH = 1;
  var T0 = NF ? tOf(0) : 0, T1 = NF ? Math.max(tOf(NF - 1), T0 + 1e-9) : 1;
  function stripX(t) { return 8 + (t - T0) / (T1 - T0) * (stripW - 16); }
  function drawStrip() {
    var sd = window.devicePixelRatio || 1, top = 15, bot = stripH - 4;
    sctx.setTransform(sd, 0, 0, sd, 0, 0);
    sctx.clearRect(0, 0, stripW, stripH);
    sctx.fillStyle = '#f6f8fa'; sctx.fillRect(0, top - 2, stripW, stripH - top + 2);
    var vmax = 1e-9, wmax = 1e-9;
    frames.forEach(function (f) { var tw = f.s.twist; if (Array.isArray(tw)) { vmax = Math.max(vmax, Math.hypot(tw[0] || 0, tw[1] || 0)); wmax = Math.max(wmax, Math.abs(tw[2] || 0)); } });
    function series(fn, max, color) {
      sctx.beginPath(); var n = 0;
      frames.forEach(function (f, k) {
        var tw = f.s.twist; if (!Array.isArray(tw)) return;
        var y = bot - fn(tw) / max * (bot - top - 2);
        if (n++ === 0) sctx.moveTo(stripX(tOf(k)), y); else sctx.lineTo(stripX(tOf(k)), y);
      });
      sctx.strokeStyle = color; sctx.lineWidth = 1.4; sctx.stroke();
    }
    series(function (tw) { return Math.abs(tw[2] || 0); }, wmax, 'rgba(217,83,25,0.65)');
    series(function (tw) { return Math.hypot(tw[0] || 0, tw[1] || 0); }, vmax, '#0072bd');
    PLANS.forEach(function (p, j) { if (j > 0 && isNum(p.t)) { sctx.fillStyle = p.found === false ? '#c62828' : COL.global; sctx.fillRect(stripX(p.t) - 1, top - 2, 2, stripH); } });
    EVENTS.forEach(function (e) { if (e && e.type === 'collision' && isNum(e.t)) { sctx.fillStyle = COL.collision; sctx.fillRect(stripX(e.t) - 1.5, top - 2, 3, stripH); } });
    EVENTS.forEach(function (e) { if (e && e.type === 'recovery' && e.ran !== false && isNum(e.t)) { sctx.fillStyle = '#7b3fa0'; sctx.fillRect(stripX(e.t) - 1, top - 2, 2, stripH); } });
    sctx.font = '11px system-ui, "DejaVu Sans", sans-serif'; sctx.textBaseline = 'alphabetic';
    var lx = 8;
    function label(text, color) { sctx.fillStyle = color; sctx.fillText(text, lx, 11); lx += sctx.measureText(text).width + 14; }
    label('|v| (max ' + fmt(vmax, 2) + ' m/s)', '#0072bd');
    label('|\u03c9z| (max ' + fmt(wmax, 2) + ' rad/s)', '#d95319');
    label('\u258d re-plan', COL.global);
    label('\u258d collision', COL.collision);
    if (EVENTS.some(function (e) { return e && e.type === 'recovery'; })) label('\u258d recovery', '#7b3fa0');
    if (NF) { var cx = stripX(tOf(cur)); sctx.fillStyle = '#1d2430'; sctx.fillRect(cx - 1, top - 2, 2, stripH); }
  }

  // ---- navigation and playback
  var slider = $('slider'), playing = false, speed = 1, simT = 0, lastTs = null, hashTimer = null;
  slider.max = String(Math.max(0, NF - 1));
  function frameAt(t) { var k = 0; while (k + 1 < NF && tOf(k + 1) <= t + 1e-9) k++; return k; }
  function setFrame(k, fromPlayback) {
    cur = NF ? clamp(Math.round(k), 0, NF - 1) : 0;
    slider.value = String(cur);
    if (!fromPlayback) simT = NF ? tOf(cur) : 0;
    draw(); updateStepPanel(); drawStrip();
    if (!SELFTEST && !fromPlayback) {
      clearTimeout(hashTimer);
      hashTimer = setTimeout(function () { try { history.replaceState(null, '', '#step=' + cur); } catch (e) { /* file:// may refuse */ } }, 250);
    }
  }
  function tick(ts) {
    if (!playing) return;
    if (lastTs === null) lastTs = ts;
    simT += Math.min(0.25, (ts - lastTs) / 1000) * speed;
    lastTs = ts;
    var k = cur;
    while (k + 1 < NF && tOf(k + 1) <= simT + 1e-9) k++;
    if (k !== cur) setFrame(k, true);
    if (cur >= NF - 1) { pause(); return; }
    requestAnimationFrame(tick);
  }
  function play() {
    if (NF < 2 || playing) return;
    if (cur >= NF - 1) setFrame(0);
    playing = true; simT = tOf(cur); lastTs = null;
    setPlayButton();
    requestAnimationFrame(tick);
  }
  function pause() {
    if (!playing) return;
    playing = false; setPlayButton();
    setFrame(cur);
  }
  function setPlayButton() {
    var icon = playing ? 'M4 3h3v10H4zM9 3h3v10H9z' : 'M4 2.5v11l9-5.5z';
    $('b-play').innerHTML = '<svg viewBox="0 0 16 16" width="14" height="14" aria-hidden="true"><path d="' + icon +
      '" fill="currentColor"/></svg> ' + (playing ? 'Pause' : 'Play');
  }
  var SPEEDS = [0.25, 0.5, 1, 2, 4, 8];
  function setSpeed(v) {
    speed = clamp(v, 0.25, 8);
    if (SPEEDS.indexOf(speed) < 0) { SPEEDS.push(speed); SPEEDS.sort(function (a, b) { return a - b; }); }
    $('speed').innerHTML = SPEEDS.map(function (x) { return '<option value="' + x + '"' + (x === speed ? ' selected' : '') + '>' + x + '\u00d7</option>'; }).join('');
  }
  function bumpSpeed(dir) { var i = SPEEDS.indexOf(speed); setSpeed(SPEEDS[clamp(i + dir, 0, SPEEDS.length - 1)]); }
  function setFollow(on) { follow = on; $('b-follow').classList.toggle('on', on); if (!on) draw(); else { userView = true; draw(); } }
  function resetView() { userView = false; setFollow(false); fit(); draw(); }

  function resize() {
    var r = canvas.getBoundingClientRect();
    dpr = window.devicePixelRatio || 1;
    cw = Math.max(1, r.width); ch = Math.max(1, r.height);
    canvas.width = Math.max(1, Math.round(cw * dpr)); canvas.height = Math.max(1, Math.round(ch * dpr));
    if (!userView) fit();
    var sr = strip.getBoundingClientRect();
    stripW = Math.max(1, sr.width); stripH = Math.max(1, sr.height);
    strip.width = Math.round(stripW * dpr); strip.height = Math.round(stripH * dpr);
    draw(); drawStrip();
  }

  // ---- wiring
  if (params.canvas && /^\d+x\d+$/.test(params.canvas)) {  // a fixed stage for tests (#canvas=WxH)
    var wh = params.canvas.split('x');
    document.body.classList.add('fixed');
    document.body.style.setProperty('--stage-w', clamp(Number(wh[0]), 100, 8000) + 'px');
    document.body.style.setProperty('--stage-h', clamp(Number(wh[1]), 100, 8000) + 'px');
  }
  setPlayButton();
  buildStatic();
  var init = OPT.initial_step;
  if (params.step !== undefined && /^-?\d+$/.test(params.step)) init = parseInt(params.step, 10);
  setSpeed(params.speed !== undefined && isNum(parseFloat(params.speed)) ? parseFloat(params.speed) : OPT.speed);
  resize();
  // #zoom=Z: Z times the fitted scale; #follow: centred on the robot (both keep to the view).
  if (params.zoom !== undefined && isNum(parseFloat(params.zoom))) {
    view.s *= clamp(parseFloat(params.zoom), 0.1, 1000);
    userView = true;
  }
  if (Object.prototype.hasOwnProperty.call(params, 'follow')) setFollow(true);
  setFrame(init < 0 ? NF + init : init);  // NB: #step=-1 is the last frame
  $('b-play').addEventListener('click', function () { if (playing) pause(); else play(); });
  $('b-back').addEventListener('click', function () { pause(); setFrame(cur - 1); });
  $('b-fwd').addEventListener('click', function () { pause(); setFrame(cur + 1); });
  $('b-first').addEventListener('click', function () { pause(); setFrame(0); });
  $('b-last').addEventListener('click', function () { pause(); setFrame(NF - 1); });
  $('b-follow').addEventListener('click', function () { setFollow(!follow); });
  $('b-fit').addEventListener('click', resetView);
  $('b-help').addEventListener('click', function () { var h = $('help'); h.style.display = h.style.display === 'block' ? 'none' : 'block'; });
  $('speed').addEventListener('change', function (e) { setSpeed(parseFloat(e.target.value)); });
  slider.addEventListener('input', function () { pause(); setFrame(Number(slider.value)); });
  strip.addEventListener('click', function (e) {
    var r = strip.getBoundingClientRect();
    pause(); setFrame(frameAt(T0 + (e.clientX - r.left - 8) / (stripW - 16) * (T1 - T0)));
  });
  window.addEventListener('resize', resize);
  window.addEventListener('hashchange', function () {  // e.g. a pasted #step=N
    var m = /(?:^#|&)step=(-?\d+)/.exec(location.hash);
    if (m && Number(m[1]) !== cur) { pause(); setFrame(Number(m[1])); }
  });
  document.addEventListener('keydown', function (e) {
    if (e.target && e.target.tagName === 'SELECT') return;
    var k = e.key, handled = true, big = e.shiftKey ? 10 : 1;
    if (k === ' ' || k === 'k' || k === 'K') { if (playing) pause(); else play(); }
    else if (k === 'ArrowRight' || k === '.') { pause(); setFrame(cur + big); }
    else if (k === 'ArrowLeft' || k === ',') { pause(); setFrame(cur - big); }
    else if (k === 'Home') { pause(); setFrame(0); }
    else if (k === 'End') { pause(); setFrame(NF - 1); }
    else if (k === '+' || k === '=' || k === ']') bumpSpeed(1);
    else if (k === '-' || k === '_' || k === '[') bumpSpeed(-1);
    else if (k === 'c' || k === 'C') toggleLayer('candidates');
    else if (k === 'f' || k === 'F') setFollow(!follow);
    else if (k === '0') resetView();
    else if (k === '?' || k === 'h' || k === 'H') $('b-help').click();
    else if (k === 'Escape') $('help').style.display = 'none';
    else handled = false;
    if (handled) e.preventDefault();
  });
  var drag = null;
  canvas.addEventListener('mousedown', function (e) { drag = { x: e.clientX, y: e.clientY }; canvas.classList.add('dragging'); });
  window.addEventListener('mouseup', function () { drag = null; canvas.classList.remove('dragging'); });
  canvas.addEventListener('mousemove', function (e) {
    var r = canvas.getBoundingClientRect(), mx = e.clientX - r.left, my = e.clientY - r.top;
    if (drag) {
      view.cx -= (e.clientX - drag.x) / view.s; view.cy += (e.clientY - drag.y) / view.s;
      drag.x = e.clientX; drag.y = e.clientY; userView = true; if (follow) setFollow(false); draw();
    }
    var wx = WX(mx), wy = WY(my), cx = Math.floor((wx - OX) / RES), cy = Math.floor((wy - OY) / RES);
    var inside = cx >= 0 && cy >= 0 && cx < MW && cy < MH;
    $('ov-mouse').textContent = 'x ' + fmt(wx, 2) + '  y ' + fmt(wy, 2) + ' m' + (inside ? '  \u00b7 cell (' + (cx + 1) + ', ' + (cy + 1) + ')' : '');
  });
  canvas.addEventListener('wheel', function (e) {
    e.preventDefault();
    var r = canvas.getBoundingClientRect(), mx = e.clientX - r.left, my = e.clientY - r.top;
    var wx = WX(mx), wy = WY(my);
    view.s = clamp(view.s * Math.exp(-e.deltaY * 0.0015), 1e-3, 1e5);
    if (!follow) { view.cx = wx - (mx - cw / 2) / view.s; view.cy = wy + (my - ch / 2) / view.s; }
    userView = true; draw();
  }, { passive: false });
  canvas.addEventListener('dblclick', resetView);

  if (!SELFTEST && (OPT.autoplay || Object.prototype.hasOwnProperty.call(params, 'play'))) play();

  // ---- #selftest: report probed pixels (world points -> canvas pixels) for automated tests
  return function report() {
    var rect = canvas.getBoundingClientRect(), probes = [];
    var list = params.probe ? params.probe.split(';') : [];
    var fr = frames[cur];
    if (!list.length && fr) list = [fr.s.pose[0] + ',' + fr.s.pose[1]];
    list.forEach(function (str) {
      var a = str.split(',').map(Number);
      if (a.length < 2 || !isNum(a[0]) || !isNum(a[1])) { errors.push('bad probe "' + str + '"'); return; }
      var cx = X(a[0]), cy = Y(a[1]), px = Math.floor(cx * dpr), py = Math.floor(cy * dpr), rgba = null;
      if (px >= 0 && py >= 0 && px < canvas.width && py < canvas.height) rgba = Array.prototype.slice.call(ctx.getImageData(px, py, 1, 1).data);
      probes.push({ world: [a[0], a[1]], canvas: [px, py], page: [rect.left + cx, rect.top + cy], rgba: rgba });
    });
    // The Step panel's rendered boxes (CSS pixels in the page): the panel (its card), and
    // per row the value cell and the value's text, so a test can check that every value
    // is shown inside the panel at a given window size.
    function box(r) { return { left: r.left, right: r.right, top: r.top, bottom: r.bottom, width: r.width, height: r.height }; }
    var table = $('step-table'), card = table.closest('.card'), panelRows = [];
    Array.prototype.forEach.call(table.querySelectorAll('tr'), function (tr) {
      var k = tr.querySelector('td.k'), v = tr.querySelector('td.v');
      if (!k || !v) return;
      var range = document.createRange();
      range.selectNodeContents(v);
      panelRows.push({ key: k.textContent, value: v.textContent, key_box: box(k.getBoundingClientRect()),
        value_box: box(v.getBoundingClientRect()), value_text: box(range.getBoundingClientRect()) });
    });
    var stepPanel = { window: [window.innerWidth, window.innerHeight], panel: box(card.getBoundingClientRect()), rows: panelRows };
    return {
      step_panel: stepPanel,
      frame: cur, frames: NF, steps: STEPS.length, final: !!(fr && fr.fin), t: NF ? tOf(cur) : null,
      pose: fr ? fr.s.pose : null, dpr: dpr,
      canvas: { width: canvas.width, height: canvas.height, css_width: cw, css_height: ch, left: rect.left, top: rect.top },
      view: { scale: view.s, cx: view.cx, cy: view.cy }, robot_rgb: COL.robotRGB, drawn: stats, probes: probes
    };
  };
}

var report = null;
try { report = main(); } catch (e) { errors.push('viewer: ' + (e && e.stack ? e.stack : String(e))); }
if (SELFTEST) {
  var out = { ok: false, errors: errors };
  try { if (report) { var r = report(); for (var k in r) out[k] = r[k]; } } catch (e) { errors.push('selftest: ' + String(e)); }
  out.ok = errors.length === 0 && !!report;
  $('selftest-result').textContent = JSON.stringify(out);
  document.body.setAttribute('data-selftest', out.ok ? 'ok' : 'failed');
}
})();
)CNV_JS"
