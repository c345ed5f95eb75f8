// reachlab study viewer: draws precomputed body points (no kinematics here) on a 2-D canvas with an
// orthographic camera, and the curves of the same clips with a time cursor. Data: #rl-meta (JSON) and
// #rl-data (base64 gzip int16 deltas, see reachlab/viewer/pack.py).
"use strict";
(function () {
  const META = JSON.parse(document.getElementById("rl-meta").textContent);
  const P = META.points.length, NPT = P * 3;
  const IDX = Object.fromEntries(META.points.map((n, i) => [n, i]));
  const $ = (id) => document.getElementById(id);
  const view = { yaw: 0, pitch: 0, c: [0, 0, 1], s: 200, W: 0, H: 0 };
  const st = { t: 0, playing: false, speed: 1, bytes: null, cache: new Map(), last: null, frames: 0,
               vis: [], T: 1, pending: Promise.resolve() };
  const api = { ready: false, firstFrameMs: null, frames: 0, drawMs: [] };
  window.rlViewer = api;

  function decode() {  // base64 → bytes once; each clip's gzip member is inflated when first drawn (load)
    const b64 = document.getElementById("rl-data").textContent.trim();
    if (typeof Uint8Array.fromBase64 === "function") { st.bytes = Uint8Array.fromBase64(b64); return; }
    const text = atob(b64), bin = new Uint8Array(text.length);
    for (let i = 0; i < text.length; i++) bin[i] = text.charCodeAt(i);
    st.bytes = bin;
  }

  function build(i, v) {  // running sum of one clip's channels → Float32Arrays
    const m = META.clips[i], n = m.n, k = NPT + m.curves.length, M3 = 3 * (m.markers || []).length;
    const pts = new Float32Array(n * NPT), curves = {};
    const mk = M3 ? { measured: new Float32Array(n * M3), model: new Float32Array(n * M3), M3 } : null;
    for (let ch = 0; ch < k + 2 * M3; ch++) {
      const base = ch * n, step = ch < NPT || ch >= k ? META.point_step_m : m.steps[ch - NPT];
      const out = ch < NPT || ch >= k ? null : new Float32Array(n);
      const dst = ch < k ? null : (ch < k + M3 ? mk.measured : mk.model), j = (ch - k) % M3;
      let acc = 0;
      for (let f = 0; f < n; f++) {
        acc = ((acc + v[base + f]) << 16) >> 16;  // differences are modulo 2^16 (pack.py)
        if (dst) dst[f * M3 + j] = acc === META.marker_missing ? NaN : acc * step;
        else if (out) out[f] = acc * step; else pts[f * NPT + ch] = acc * step;
      }
      if (out) curves[m.curves[ch - NPT]] = out;
    }
    return { pts, curves, m, mk };
  }
  async function load(i) {
    if (st.cache.has(i)) return st.cache.get(i);
    const m = META.clips[i], part = st.bytes.subarray(m.byte_offset, m.byte_offset + m.byte_length);
    const stream = new Blob([part]).stream().pipeThrough(new DecompressionStream("gzip"));
    const d = build(i, new Int16Array(await new Response(stream).arrayBuffer()));
    st.cache.set(i, d);
    return d;
  }
  function clipData(i) { return st.cache.get(i); }  // loaded by select() before it is drawn

  // ---- selection -------------------------------------------------------------------------------
  const sel = () => ({ subject: $("subject").value, target: $("target").value, trial: $("trial").value,
                       strategy: $("strategy").value });
  function options(el, values, labels) {
    const keep = el.value;
    el.innerHTML = "";
    values.forEach((v, j) => { const o = document.createElement("option"); o.value = v; o.textContent = labels ? labels[j] : v; el.appendChild(o); });
    if (values.includes(keep)) el.value = keep;
  }
  function primaryIndex() {
    const s = sel();
    return META.clips.findIndex((m) => (m.kind === "trial" || m.kind === "mean") && m.subject === s.subject &&
      m.target === s.target && String(m.trial) === s.trial);
  }
  function simIndices() {
    const s = sel(), p = primaryIndex(), h = p >= 0 ? META.clips[p].height_m : null;
    const best = {};
    META.clips.forEach((m, i) => {
      if (m.kind !== "sim" || m.target !== s.target) return;
      if (s.strategy !== "all" && m.cost !== s.strategy) return;
      const d = h == null ? 0 : Math.abs(m.height_m - h);  // the body closest to the trial's (same body if there)
      if (!(m.cost in best) || d < best[m.cost][1]) best[m.cost] = [i, d];
    });
    return META.costs.filter((c) => c in best).map((c) => best[c][0]);
  }
  function refreshPickers(changed) {
    const clips = META.clips.filter((m) => m.kind !== "sim");
    if (changed === "init") {
      const subjects = [...new Set(clips.map((m) => m.subject))];
      options($("subject"), subjects, subjects.map((s) => (s === "all" ? "all subjects (mean)" : s)));
      const targets = [...new Set(META.clips.map((m) => m.target))].sort((a, b) => META.targets.indexOf(a) - META.targets.indexOf(b));
      options($("target"), targets);
    }
    const s = sel();
    const trials = clips.filter((m) => m.subject === s.subject && m.target === s.target).map((m) => String(m.trial));
    options($("trial"), trials, trials.map((t) => (t === "0" ? "mean reach" : "trial " + t)));
    const costs = META.costs.filter((c) => META.clips.some((m) => m.kind === "sim" && m.target === s.target && m.cost === c));
    options($("strategy"), ["all", "none", ...costs], ["all strategies", "none", ...costs.map((c) => META.styles[c].label)]);
    select();
  }
  function visible() {
    const p = primaryIndex(), out = [];
    simIndices().forEach((i) => out.push({ i, t0: 0 }));
    if (p >= 0) out.push({ i: p, t0: 0 });
    if (p >= 0 && META.clips[p].kind === "trial") {  // simulations start at the trial's movement onset
      const m = META.clips[p], onset = Math.max(0, m.onset_idx) * m.dt_s;
      out.forEach((v) => { if (META.clips[v.i].kind === "sim") v.t0 = onset; });
    }
    return out;
  }
  function duration(vis) { return Math.max(1e-3, ...vis.map((v) => v.t0 + (META.clips[v.i].n - 1) * META.clips[v.i].dt_s)); }

  function select() {  // the clips of the pickers' selection, inflated, then drawn; rlViewer.settled() waits for it
    const vis = visible();
    st.pending = Promise.all(vis.map((v) => load(v.i))).then(() => {
      st.vis = vis;
      st.selection = (st.selection || 0) + 1;  // the curve plots are drawn anew for a new selection
      curveCache.clear();
      st.T = duration(st.vis);
      st.t = Math.min(st.t, st.T);
      $("scrub").max = String(Math.round(st.T * 1000));
      fitCamera();
      info();
      draw();
    });
    return st.pending;
  }

  // ---- camera ----------------------------------------------------------------------------------
  const PRESETS = { sagittal: [0, 0], frontal: [90, 0], top: [0, 90], oblique: [-35, 20] };
  function basis() {
    const a = view.yaw * Math.PI / 180, b = view.pitch * Math.PI / 180;
    const r = [Math.cos(a), Math.sin(a), 0], f = [-Math.sin(a), Math.cos(a), 0];
    const u = [Math.sin(b) * f[0], Math.sin(b) * f[1], Math.cos(b)];
    const d = [Math.cos(b) * f[0], Math.cos(b) * f[1], -Math.sin(b)];
    return { r, u, d };
  }
  function project(p, B) {
    B = B || basis();
    const q = [p[0] - view.c[0], p[1] - view.c[1], p[2] - view.c[2]];
    return [view.W / 2 + view.s * (q[0] * B.r[0] + q[1] * B.r[1] + q[2] * B.r[2]),
            view.H / 2 - view.s * (q[0] * B.u[0] + q[1] * B.u[1] + q[2] * B.u[2]),
            q[0] * B.d[0] + q[1] * B.d[1] + q[2] * B.d[2]];
  }
  function fitCamera() {
    const lo = [Infinity, Infinity, 0], hi = [-Infinity, -Infinity, -Infinity];
    (st.vis || []).forEach((v) => {
      const d = clipData(v.i);
      for (let j = 0; j < d.pts.length; j++) { const a = j % 3; lo[a] = Math.min(lo[a], d.pts[j]); hi[a] = Math.max(hi[a], d.pts[j]); }
      const tg = d.m.target_m;
      if (tg) for (let a = 0; a < 3; a++) { lo[a] = Math.min(lo[a], tg[a]); hi[a] = Math.max(hi[a], tg[a]); }
    });
    if (!isFinite(lo[0])) return;
    view.c = [0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), 0.5 * (lo[2] + hi[2])];
    const ext = Math.max(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2], 0.5) * 1.25;
    view.s = Math.min(view.W, view.H) / ext;
  }

  // ---- drawing ---------------------------------------------------------------------------------
  const WIDTH = { pelvis: 2.8, abdomen: 2.8, thorax: 2.8, thigh: 2.4, shank: 2.0, upper_arm: 1.7, forearm: 1.35, hand: 0.9, head: 0.9 };
  function frameOf(v, t) {
    const m = META.clips[v.i];
    return Math.max(0, Math.min(m.n - 1, Math.round((t - v.t0) / m.dt_s)));
  }
  function point(d, f, name) { const o = f * NPT + IDX[name] * 3; return [d.pts[o], d.pts[o + 1], d.pts[o + 2]]; }
  function drawFloor(g, B, bos) {
    g.strokeStyle = "#dddddd"; g.lineWidth = 1;
    for (let k = -4; k <= 8; k++) {
      const a = project([k * 0.25, -1, 0], B), b = project([k * 0.25, 1, 0], B);
      const c = project([-1, k * 0.25 - 1, 0], B), e = project([2, k * 0.25 - 1, 0], B);
      g.beginPath(); g.moveTo(a[0], a[1]); g.lineTo(b[0], b[1]); g.moveTo(c[0], c[1]); g.lineTo(e[0], e[1]); g.stroke();
    }
    if (bos) {
      g.fillStyle = "rgba(120,120,120,0.25)"; g.strokeStyle = "#888888"; g.beginPath();
      bos.forEach((xy, j) => { const s = project([xy[0], xy[1], 0], B); j ? g.lineTo(s[0], s[1]) : g.moveTo(s[0], s[1]); });
      g.closePath(); g.fill(); g.stroke();
    }
  }
  function drawHandOnly(g, B, d, f, style) {  // a hand path without a body (min jerk): the path and the hand
    g.strokeStyle = style.color; g.lineWidth = 1; g.setLineDash([2, 3]); g.beginPath();
    for (let k = 0; k < d.m.n; k++) { const s = project(point(d, k, META.end_effector), B); k ? g.lineTo(s[0], s[1]) : g.moveTo(s[0], s[1]); }
    g.stroke(); g.setLineDash([]);
    const hand = project(point(d, f, META.end_effector), B);
    g.fillStyle = style.color; g.beginPath(); g.arc(hand[0], hand[1], META.hand_marker_px, 0, 2 * Math.PI); g.fill();
  }
  function drawBody(g, B, d, f, style) {
    if (d.m.hand_only) return drawHandOnly(g, B, d, f, style);
    const segs = Object.entries(META.segments).map(([seg, [a, b]]) => {
      const pa = project(point(d, f, META.points[a]), B), pb = project(point(d, f, META.points[b]), B);
      return { seg, pa, pb, depth: (pa[2] + pb[2]) / 2 };
    }).sort((x, y) => y.depth - x.depth);
    g.lineCap = "round"; g.setLineDash([]);
    segs.forEach(({ seg, pa, pb }) => {
      const kind = seg.replace(/^[lr]_/, ""), left = seg.startsWith("l_");
      g.strokeStyle = style.color; g.globalAlpha = left ? 0.4 : 1;
      g.lineWidth = 1.6 * (WIDTH[kind] || 1) * (left ? 0.6 : 1) * style.width;
      g.beginPath(); g.moveTo(pa[0], pa[1]); g.lineTo(pb[0], pb[1]); g.stroke();
    });
    g.globalAlpha = 1;
    const v = project(point(d, f, "vertex"), B), c7 = project(point(d, f, "c7"), B);
    const r = 0.36 * Math.hypot(v[0] - c7[0], v[1] - c7[1]);
    g.fillStyle = style.color; g.globalAlpha = 0.18; g.beginPath();
    g.arc(v[0] + (c7[0] - v[0]) * 0.36, v[1] + (c7[1] - v[1]) * 0.36, r, 0, 2 * Math.PI); g.fill(); g.globalAlpha = 1;
    [["c7", "r_shoulder_jc"], ["c7", "l_shoulder_jc"]].forEach(([a, b], j) => {
      const pa = project(point(d, f, a), B), pb = project(point(d, f, b), B);
      g.globalAlpha = j ? 0.4 : 1; g.lineWidth = 2 * style.width;
      g.beginPath(); g.moveTo(pa[0], pa[1]); g.lineTo(pb[0], pb[1]); g.stroke();
    });
    g.globalAlpha = 1;
    const com = point(d, f, "com"), pc = project(com, B), pg = project([com[0], com[1], 0], B);
    g.fillStyle = style.color; g.beginPath(); g.arc(pc[0], pc[1], 3, 0, 2 * Math.PI); g.fill();
    g.setLineDash([3, 3]); g.lineWidth = 1; g.beginPath(); g.moveTo(pc[0], pc[1]); g.lineTo(pg[0], pg[1]); g.stroke();
    g.setLineDash([]); g.lineWidth = 2; g.beginPath();
    g.moveTo(pg[0] - 5, pg[1]); g.lineTo(pg[0] + 5, pg[1]); g.moveTo(pg[0], pg[1] - 5); g.lineTo(pg[0], pg[1] + 5); g.stroke();
    if (d.curves.grf_z_N) {  // the net ground reaction at the net COP (force plates), META.grf_m_per_N
      const c = d.curves, k = META.grf_m_per_N, cop = [c.cop_x_m[f], c.cop_y_m[f], 0];
      const p0 = project(cop, B), p1 = project([cop[0] + k * c.grf_x_N[f], cop[1] + k * c.grf_y_N[f], k * c.grf_z_N[f]], B);
      g.strokeStyle = META.grf_color; g.fillStyle = META.grf_color; g.lineWidth = 2; g.globalAlpha = 1;
      g.beginPath(); g.moveTo(p0[0], p0[1]); g.lineTo(p1[0], p1[1]); g.stroke();
      const a = Math.atan2(p1[1] - p0[1], p1[0] - p0[0]);
      g.beginPath(); g.moveTo(p1[0], p1[1]); g.lineTo(p1[0] - 8 * Math.cos(a - 0.4), p1[1] - 8 * Math.sin(a - 0.4));
      g.lineTo(p1[0] - 8 * Math.cos(a + 0.4), p1[1] - 8 * Math.sin(a + 0.4)); g.closePath(); g.fill();
      g.beginPath(); g.arc(p0[0], p0[1], 3, 0, 2 * Math.PI); g.fill();
    }
    g.fillStyle = style.color;
    const hand = project(point(d, f, META.end_effector), B);  // the end effector, in the clip's colour, on top
    g.beginPath(); g.arc(hand[0], hand[1], META.hand_marker_px, 0, 2 * Math.PI); g.fill();
  }
  function drawMarkers(g, B, d, f, style) {  // a marker trial: measured hollow, the model's filled (META.marker_px)
    if (!d.mk) return;
    const { M3 } = d.mk, r = META.marker_px;
    g.setLineDash([]); g.lineWidth = 1.5; g.globalAlpha = 1;
    for (let j = 0; j < M3; j += 3) {
      const o = f * M3 + j, a = d.mk.model, b = d.mk.measured;
      if (!isNaN(a[o])) {
        const s = project([a[o], a[o + 1], a[o + 2]], B);
        g.fillStyle = META.model_marker_color; g.beginPath(); g.arc(s[0], s[1], r - 1, 0, 2 * Math.PI); g.fill();
      }
      if (!isNaN(b[o])) {
        const s = project([b[o], b[o + 1], b[o + 2]], B);
        g.strokeStyle = META.measured_marker_color; g.beginPath(); g.arc(s[0], s[1], r + 1, 0, 2 * Math.PI); g.stroke();
      }
    }
  }
  function drawTarget(g, B, tg, color) {
    const p = project(tg, B);
    g.strokeStyle = color; g.lineWidth = 1.5; g.setLineDash([]);
    g.beginPath(); g.arc(p[0], p[1], 9, 0, 2 * Math.PI); g.stroke();
  }
  function styleOf(m) { return m.kind === "sim" ? META.styles[m.cost] : META.styles.experiment; }

  function draw() {
    const t0 = performance.now(), cv = $("scene"), g = cv.getContext("2d"), B = basis();
    g.setTransform(1, 0, 0, 1, 0, 0); g.fillStyle = "#ffffff"; g.fillRect(0, 0, cv.width, cv.height);
    const vis = st.vis || [], p = vis.length ? META.clips[vis[vis.length - 1].i] : null;
    drawFloor(g, B, p ? p.bos : null);
    vis.forEach((v) => { const m = META.clips[v.i]; if (m.target_m) drawTarget(g, B, m.target_m, styleOf(m).color); });
    vis.forEach((v) => drawBody(g, B, clipData(v.i), frameOf(v, st.t), styleOf(META.clips[v.i])));
    vis.forEach((v) => drawMarkers(g, B, clipData(v.i), frameOf(v, st.t), styleOf(META.clips[v.i])));
    $("scrub").value = String(Math.round(st.t * 1000));
    $("clock").textContent = st.t.toFixed(3) + " s / " + st.T.toFixed(3) + " s";
    drawCurves();
    api.frames += 1;
    api.drawMs.push(performance.now() - t0);
    if (api.drawMs.length > 2000) api.drawMs.shift();
    if (api.firstFrameMs === null) api.firstFrameMs = performance.now();
  }

  // each curve plot is drawn once per selection into an off-screen canvas; a frame only copies it and draws the cursor
  const curveCache = new Map();
  function curveScale(box) {
    const cv = box.querySelector("canvas");
    return { L: 44, R: cv.width - 6, T: 6, B: cv.height - 16 };
  }
  function renderCurve(box, key) {
    const cv = box.querySelector("canvas"), off = document.createElement("canvas");
    off.width = cv.width; off.height = cv.height;
    const g = off.getContext("2d"), { L, R, T, B } = curveScale(box);
    g.fillStyle = "#ffffff"; g.fillRect(0, 0, off.width, off.height);
    const series = (st.vis || []).map((v) => ({ v, y: clipData(v.i).curves[key] })).filter((s) => s.y);
    let lo = Infinity, hi = -Infinity;
    series.forEach((s) => s.y.forEach((y) => { if (y < lo) lo = y; if (y > hi) hi = y; }));
    if (!isFinite(lo)) return off;
    if (hi - lo < 1e-9) { hi += 1; lo -= 1; }
    const X = (t) => L + (R - L) * t / st.T, Y = (y) => B - (B - T) * (y - lo) / (hi - lo);
    g.strokeStyle = "#999"; g.lineWidth = 1; g.strokeRect(L, T, R - L, B - T);
    g.fillStyle = "#444"; g.font = "10px sans-serif";
    g.fillText(hi.toPrecision(3), 2, T + 8); g.fillText(lo.toPrecision(3), 2, B);
    series.forEach(({ v, y }) => {
      const m = META.clips[v.i], s = styleOf(m);
      g.strokeStyle = s.color; g.lineWidth = 1.2 * s.width; g.setLineDash(s.dash);
      g.beginPath();
      for (let f = 0; f < y.length; f++) { const x = X(v.t0 + f * m.dt_s); f ? g.lineTo(x, Y(y[f])) : g.moveTo(x, Y(y[f])); }
      g.stroke();
    });
    return off;
  }
  function drawCurves() {
    document.querySelectorAll(".curve").forEach((box) => {
      const key = box.querySelector("select").value, cv = box.querySelector("canvas"), g = cv.getContext("2d");
      const id = st.selection + "|" + key + "|" + box.querySelector("select").getAttribute("data-group");
      if (!curveCache.has(id)) curveCache.set(id, renderCurve(box, key));
      g.drawImage(curveCache.get(id), 0, 0);
      const { L, R, T, B } = curveScale(box), x = L + (R - L) * st.t / st.T;
      g.strokeStyle = "#c00"; g.lineWidth = 1; g.setLineDash([]);
      g.beginPath(); g.moveTo(x, T); g.lineTo(x, B); g.stroke();
    });
  }

  function info() {
    const vis = st.vis || [], lines = [];
    vis.slice().reverse().forEach((v) => {
      const m = META.clips[v.i], s = styleOf(m);
      let text = `<span style="color:${s.color}">■</span> ${s.label}`;
      if (m.kind === "trial") text += ` — ${m.id}; onset ${(m.onset_idx * m.dt_s).toFixed(3)} s, contact ${(m.contact_idx * m.dt_s).toFixed(3)} s; final error ${m.final_error_mm == null ? "–" : m.final_error_mm.toFixed(1)} mm`;
      if (m.kind === "mean") text += ` — mean reach of ${m.n_trials} trials (${m.subject === "all" ? "all subjects" : m.subject}), onset → contact`;
      if (m.kind === "sim") text += (m.converged ? "" : " — NOT CONVERGED") + (m.hand_only ? "; a hand path (no body motion)" : `; body ${m.body}`);
      else text += `; body ${m.body}`;
      if (m.kind === "trial" && clipData(v.i).curves.grf_z_N) text += `; <span style="color:${META.grf_color}">↑</span> ground reaction at the COP (${META.grf_m_per_N * 1000} m per kN)`;
      if (m.kind === "trial" && clipData(v.i).mk) text += `; markers: <span style="color:${META.measured_marker_color}">○</span> measured, <span style="color:${META.model_marker_color}">●</span> the model's (${m.markers.length})`;
      if (m.kind === "trial" && m.marker_rmse_mm != null) text += `; marker RMSE ${m.marker_rmse_mm.toFixed(1)} mm`;
      if (m.markers_note) text += `<br><span class="warn">${m.markers_note}</span>`;
      if (m.plates_note) text += `<br><span class="warn">${m.plates_note}</span>`;
      if (m.warnings) text += `<br><span class="warn">warnings: ${m.warnings}</span>`;
      lines.push(text);
    });
    $("info").innerHTML = lines.join("<br>") || "nothing selected";
    $("synthetic").style.display = vis.some((v) => META.clips[v.i].synthetic) || META.synthetic ? "block" : "none";
  }

  // ---- controls --------------------------------------------------------------------------------
  function tick(now) {
    if (!st.playing) { st.last = null; return; }
    if (st.last !== null) { st.t += st.speed * (now - st.last) / 1000; if (st.t > st.T) st.t = 0; }
    st.last = now;
    draw();
    requestAnimationFrame(tick);
  }
  function setPlaying(on) {
    st.playing = on; $("play").textContent = on ? "pause" : "play";
    if (on) requestAnimationFrame(tick);
  }
  function setCamera(name) { [view.yaw, view.pitch] = PRESETS[name]; draw(); }
  function wire() {
    ["subject", "target"].forEach((id) => $(id).addEventListener("change", () => refreshPickers(id)));
    ["trial", "strategy"].forEach((id) => $(id).addEventListener("change", select));
    $("play").addEventListener("click", () => setPlaying(!st.playing));
    $("speed").addEventListener("change", () => { st.speed = parseFloat($("speed").value); });
    $("scrub").addEventListener("input", () => { st.t = parseInt($("scrub").value, 10) / 1000; draw(); });
    Object.keys(PRESETS).forEach((k) => $("cam-" + k).addEventListener("click", () => setCamera(k)));
    let drag = null;
    const cv = $("scene");
    cv.addEventListener("mousedown", (e) => { drag = [e.clientX, e.clientY, view.yaw, view.pitch]; });
    window.addEventListener("mouseup", () => { drag = null; });
    window.addEventListener("mousemove", (e) => {
      if (!drag) return;
      view.yaw = drag[2] - (e.clientX - drag[0]) * 0.5;
      view.pitch = Math.max(-89, Math.min(90, drag[3] + (e.clientY - drag[1]) * 0.5));
      draw();
    });
    cv.addEventListener("wheel", (e) => { e.preventDefault(); view.s *= Math.exp(-e.deltaY * 0.001); draw(); }, { passive: false });
    const holder = $("curves");
    Object.entries(META.groups).forEach(([group, g]) => {
      const box = document.createElement("div"); box.className = "curve";
      const s = document.createElement("select"); s.setAttribute("data-group", group);
      g.keys.forEach((k) => { const o = document.createElement("option"); o.value = k; o.textContent = META.curve_labels[k]; s.appendChild(o); });
      s.addEventListener("change", drawCurves);
      const title = document.createElement("span"); title.textContent = g.label + " ";
      const c = document.createElement("canvas"); c.width = 420; c.height = 110;
      box.append(title, s, c); holder.appendChild(box);
    });
  }

  api.setTime = (t) => { st.t = Math.max(0, Math.min(st.T, t)); draw(); };
  api.time = () => st.t;
  api.duration = () => st.T;
  api.camera = () => { const B = basis(); return { center: view.c.slice(), scale: view.s, width: view.W, height: view.H, right: B.r, up: B.u, yaw: view.yaw, pitch: view.pitch }; };
  api.visible = () => (st.vis || []).map((v) => ({ id: META.clips[v.i].id, kind: META.clips[v.i].kind, cost: META.clips[v.i].cost || null, t0: v.t0, frame: frameOf(v, st.t) }));
  api.handScreen = () => (st.vis || []).map((v) => project(point(clipData(v.i), frameOf(v, st.t), META.end_effector)).slice(0, 2));
  api.settled = () => st.pending;
  api.clipData = async (id) => {  // a clip's decoded points and curves (for checks against the source tables)
    const d = await load(META.clips.findIndex((m) => m.id === id));
    return { points: Array.from(d.pts), markers: d.mk ? { measured: Array.from(d.mk.measured), model: Array.from(d.mk.model) } : null, curves: Object.fromEntries(Object.entries(d.curves).map(([k, v]) => [k, Array.from(v)])) };
  };
  api.setCamera = setCamera;
  api.play = setPlaying;

  async function start() {
    const cv = $("scene");
    view.W = cv.width; view.H = cv.height;
    $("title").textContent = META.title;
    api.scriptMs = performance.now();
    decode();
    api.decodedMs = performance.now();
    wire();
    [view.yaw, view.pitch] = PRESETS.sagittal;
    refreshPickers("init");
    await st.pending;
    api.ready = true;
  }
  start().catch((e) => { document.body.insertAdjacentText("afterbegin", "viewer error: " + e); throw e; });
})();
