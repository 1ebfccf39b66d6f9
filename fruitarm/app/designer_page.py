"""The page of the designer app (:mod:`.designer_app`): one HTML document, its style and script
inline, nothing loaded from elsewhere. Layout after thesis Figure 5-4: the five fruits (x, y, z)
and the rule at the top left, the outputs a, b, d and the warnings beside them, the 3-D view at
the top right, the Inverse Kinematics and Inverse Dynamics plots below, then the peak-torque and
motor tables, the downloads and the orchard mode.

Element ids the browser test reads: ``in-<fruit>-<x|y|z>``, ``err-<fruit>``, ``out-a``,
``out-b``, ``out-d`` (text: 3 decimals, ``data-value``: full precision), ``warnings``,
``status``, ``plot-angles``, ``plot-torques`` (SVG), ``view3d`` (canvas), ``motors``, ``peaks``.
"""

__all__ = ["PAGE"]

PAGE = r"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>Fruit Picking Arm Designer</title>
<link rel="icon" href="data:,">
<style>
body{font-family:sans-serif;margin:12px;color:#222;font-size:14px}
h1{font-size:20px;margin:0 0 8px} h2{font-size:15px;margin:14px 0 6px}
.row{display:flex;gap:18px;flex-wrap:wrap;align-items:flex-start}
.panel{border:1px solid #bbb;border-radius:4px;padding:8px;background:#fafafa}
input[type=text]{width:64px} input.bad{border:2px solid #b00020;background:#fde}
.err{color:#b00020;font-size:12px;min-height:14px;max-width:330px}
.fruit{display:grid;grid-template-columns:90px repeat(3,72px);gap:4px;align-items:center}
.out{font-size:16px;margin:4px 0} .out b{display:inline-block;width:30px}
#warnings{padding-left:18px} #warnings li{color:#a04000} #status{font-size:12px;color:#555}
table{border-collapse:collapse;font-size:12px} td,th{border:1px solid #bbb;padding:2px 6px;
text-align:right} svg text{font-size:11px} canvas{border:1px solid #ccc;background:#fff}
button{margin:2px}
</style></head><body>
<h1>Fruit Picking Arm Designer <small>(Zhang 2014, Ch. 5, Figure 5-4)</small></h1>
<div class="row">
 <div class="panel" id="inputs">
  <div>Tree: <select id="tree"></select></div>
  <div>or a fruits YAML file: <input type="file" id="upload" accept=".yaml,.yml"></div>
  <div class="err" id="err-upload"></div>
  <div>Sizing rule: <select id="rule"></select></div>
  <p style="margin:6px 0">Fruit positions (m), tree frame: x towards the robot, z up</p>
  <div id="fruits"></div>
 </div>
 <div class="panel" style="width:300px">
  <div class="out"><b>a</b> = <span id="out-a">-</span> m <small>link length</small></div>
  <div class="out"><b>b</b> = <span id="out-b">-</span> m <small>base height</small></div>
  <div class="out"><b>d</b> = <span id="out-d">-</span> m <small>base distance</small></div>
  <ul id="warnings"></ul><div id="status">starting...</div>
  <h2>Downloads</h2>
  <button id="dl-json">result.json</button><button id="dl-report">report.html</button>
  <button id="dl-urdf">arm.urdf</button><button id="dl-anim">animation.html</button>
  <div class="err" id="err-download"></div>
 </div>
 <canvas id="view3d" width="400" height="330" title="drag to rotate"></canvas>
</div>
<div class="row">
 <svg id="plot-angles" width="600" height="300"></svg>
 <svg id="plot-torques" width="600" height="300"></svg>
</div>
<div class="row">
 <div><h2>Peak joint torques of each pick (N m)</h2><table id="peaks"></table></div>
 <div><h2>Motor sizing over the pick cycle</h2><table id="motors"></table></div>
</div>
<h2>Orchard mode</h2>
<div class="panel">Orchard file (CSV tree,fruit,x,y,z or YAML): <input type="file" id="orchard"
 accept=".csv,.yaml,.yml"> cover share <input type="text" id="cover" value="0.9">
 <button id="orchard-run">Design for the orchard</button>
 <div class="err" id="err-orchard"></div><div id="orchard-out"></div></div>
<script>
"use strict";
const FRUITS = ["highest", "lowest", "left", "right", "front"];
const LABELS = {highest: "1. Highest", lowest: "2. Lowest", left: "3. Left most",
                right: "4. Right most", front: "5. Front most"};
const COLORS = ["#0072B2", "#D55E00", "#009E73"], DASH = ["", "6,3", "8,3,2,3"];
const $ = id => document.getElementById(id);
let trees = {}, last = null, seq = 0, shown = 0, timer = null, yaw = -0.9, pitch = 0.35;

function el(tag, attrs, text) {
  const e = document.createElementNS(tag === "svg" || attrs.svg ? "http://www.w3.org/2000/svg"
    : "http://www.w3.org/1999/xhtml", tag);
  for (const [k, v] of Object.entries(attrs)) if (k !== "svg") e.setAttribute(k, v);
  if (text !== undefined) e.textContent = text;
  return e;
}
function buildInputs() {
  for (const f of FRUITS) {
    const row = el("div", {class: "fruit"});
    row.appendChild(el("span", {}, LABELS[f]));
    for (const ax of "xyz") {
      const inp = el("input", {type: "text", id: `in-${f}-${ax}`, "aria-label": `${f} ${ax}`});
      inp.addEventListener("input", schedule);
      row.appendChild(inp);
    }
    $("fruits").appendChild(row);
    $("fruits").appendChild(el("div", {class: "err", id: `err-${f}`}));
  }
}
function fruits() {
  const out = {};
  for (const f of FRUITS) out[f] = [..."xyz"].map(ax => $(`in-${f}-${ax}`).value);
  return out;
}
function setFruits(fr) {
  for (const f of FRUITS) [..."xyz"].forEach((ax, i) => { $(`in-${f}-${ax}`).value = fr[f][i]; });
  schedule(0);
}
function schedule(delay) {
  clearTimeout(timer);
  timer = setTimeout(update, typeof delay === "number" ? delay : 150);
}
async function post(path, body) {
  return await fetch(path, {method: "POST", headers: {"Content-Type": "application/json"},
    body: JSON.stringify(body)});
}
function clearErrors() {
  for (const f of FRUITS) { $(`err-${f}`).textContent = "";
    for (const ax of "xyz") $(`in-${f}-${ax}`).classList.remove("bad"); }
}
function showErrors(errors) {
  clearErrors();
  for (const [field, msg] of Object.entries(errors)) {
    const [f, ax] = field.split(".");
    if (FRUITS.includes(f)) {
      $(`err-${f}`).textContent = msg;
      for (const a of (ax ? [ax] : ["x", "y", "z"])) $(`in-${f}-${a}`).classList.add("bad");
    } else { $("err-" + (FRUITS[0])).textContent = msg; }
  }
}
async function update() {
  const my = ++seq, t0 = performance.now();
  let res;
  try {
    res = await (await post("/api/design", {fruits: fruits(), rule: $("rule").value})).json();
  } catch (e) { $("status").textContent = "server not answering: " + e; return; }
  if (my < shown) return;                       // an older answer arriving late
  shown = my;
  if (!res.ok) {
    showErrors(res.errors || {input: "bad input"});
    $("status").textContent = "invalid input: showing the last valid design" + (last ?
      ` (a = ${last.a.toFixed(3)} m)` : "");
    document.body.dataset.state = "invalid";
    return;
  }
  clearErrors();
  last = res;
  render(res);
  $("status").textContent = "design updated";
  $("status").dataset.ms = String(Math.round(performance.now() - t0));
  document.body.dataset.state = "ok";
  document.body.dataset.seq = String(my);
}
function render(r) {
  for (const k of ["a", "b", "d"]) { $(`out-${k}`).textContent = r[k].toFixed(3);
    $(`out-${k}`).dataset.value = String(r[k]); }
  const w = $("warnings"); w.innerHTML = "";
  for (const m of r.warnings) w.appendChild(el("li", {}, m));
  if (r.cycle) {
    const c = r.cycle;
    plot($("plot-angles"), c, c.q, "Joint angle (deg)", "Inverse Kinematics");
    plot($("plot-torques"), c, c.tau, "Joint torque (N m)", "Inverse Dynamics");
  }
  table($("peaks"), ["fruit", "joint 1", "joint 2", "joint 3"],
        FRUITS.map(f => [f, ...r.peaks[f].map(v => v === null ? "-" : v.toFixed(1))]));
  if (r.motors) {
    const m = r.motors, cols = [["peak_torque", "peak N m", 1], ["rms_torque", "RMS N m", 1],
      ["peak_speed", "rad/s", 2], ["peak_power", "peak W", 1], ["gear", "|G|", 2],
      ["motor_peak_torque", "motor peak N m", 3], ["motor_rms_torque", "motor RMS N m", 3],
      ["motor_peak_rpm", "motor rpm", 0]];
    table($("motors"), ["joint", ...cols.map(c => c[1])],
          [0, 1, 2].map(j => [j + 1, ...cols.map(c => m[c[0]][j].toFixed(c[2]))]));
  }
  draw3d();
}
function table(t, head, rows) {
  t.innerHTML = "";
  const h = el("tr", {}); head.forEach(x => h.appendChild(el("th", {}, x))); t.appendChild(h);
  for (const row of rows) { const tr = el("tr", {});
    row.forEach((x, i) => tr.appendChild(el(i ? "td" : "th", {}, String(x)))); t.appendChild(tr); }
}
function ticks(lo, hi, n) {
  const step0 = (hi - lo) / n, mag = Math.pow(10, Math.floor(Math.log10(step0)));
  const step = [1, 2, 5, 10].map(s => s * mag).find(s => s >= step0);
  const out = []; for (let v = Math.ceil(lo / step) * step; v <= hi + 1e-9; v += step) out.push(v);
  return out;
}
function plot(svg, c, y, ylabel, title) {
  svg.innerHTML = "";
  const W = +svg.getAttribute("width"), H = +svg.getAttribute("height");
  const L = 60, R = 10, T = 34, B = 40, t = c.t;
  let lo = Infinity, hi = -Infinity;
  for (const row of y) for (const v of row) { lo = Math.min(lo, v); hi = Math.max(hi, v); }
  if (hi - lo < 1e-9) { lo -= 1; hi += 1; }
  const pad = 0.05 * (hi - lo); lo -= pad; hi += pad;
  const X = v => L + (v - t[0]) / (t[t.length - 1] - t[0]) * (W - L - R);
  const Y = v => T + (hi - v) / (hi - lo) * (H - T - B);
  let start = 0;
  for (let i = 1; i <= t.length; i++) if (i === t.length || c.fruit[i] !== c.fruit[start]) {
    const k = c.fruit[start];
    if (k % 2) svg.appendChild(el("rect", {svg: 1, x: X(t[start]), y: T, width: X(t[i - 1]) -
      X(t[start]), height: H - T - B, fill: "#eee"}));
    svg.appendChild(el("text", {svg: 1, x: (X(t[start]) + X(t[i - 1])) / 2, y: T - 4,
      "text-anchor": "middle"}, c.names[k]));
    start = i;
  }
  for (const v of ticks(lo, hi, 5)) {
    svg.appendChild(el("line", {svg: 1, x1: L, x2: W - R, y1: Y(v), y2: Y(v), stroke: "#ddd"}));
    svg.appendChild(el("text", {svg: 1, x: L - 4, y: Y(v) + 4, "text-anchor": "end"},
      +v.toFixed(6)));
  }
  for (const v of ticks(t[0], t[t.length - 1], 8))
    svg.appendChild(el("text", {svg: 1, x: X(v), y: H - B + 14, "text-anchor": "middle"}, v));
  svg.appendChild(el("rect", {svg: 1, x: L, y: T, width: W - L - R, height: H - T - B,
    fill: "none", stroke: "#444"}));
  for (let j = 0; j < 3; j++) {
    const d = t.map((tv, i) => (i ? "L" : "M") + X(tv).toFixed(1) + "," + Y(y[i][j]).toFixed(1));
    svg.appendChild(el("path", {svg: 1, d: d.join(""), fill: "none", stroke: COLORS[j],
      "stroke-width": 1.6, "stroke-dasharray": DASH[j], class: `joint${j + 1}`}));
    svg.appendChild(el("text", {svg: 1, x: W - R - 60, y: T + 16 + 14 * j, fill: COLORS[j]},
      `Joint ${j + 1}`));
  }
  svg.appendChild(el("text", {svg: 1, x: (L + W - R) / 2, y: 14, "text-anchor": "middle",
    "font-weight": "bold"}, title));
  svg.appendChild(el("text", {svg: 1, x: (L + W - R) / 2, y: H - 8, "text-anchor": "middle"},
    "Time (s)"));
  svg.appendChild(el("text", {svg: 1, x: 14, y: (T + H - B) / 2, "text-anchor": "middle",
    transform: `rotate(-90 14 ${(T + H - B) / 2})`}, ylabel));
}
function draw3d() {
  const cv = $("view3d"), g = cv.getContext("2d"), s = last && last.scene;
  g.clearRect(0, 0, cv.width, cv.height);
  if (!s) return;
  const cy = Math.cos(yaw), sy = Math.sin(yaw), cp = Math.cos(pitch), sp = Math.sin(pitch);
  const all = [...s.fruits, ...s.ready, [0, 0, 0], [s.base[0], 0, 0], [0, 0, s.trunk]];
  const lo = [0, 1, 2].map(i => Math.min(...all.map(p => p[i])));
  const hi = [0, 1, 2].map(i => Math.max(...all.map(p => p[i])));
  const ctr = [0, 1, 2].map(i => (lo[i] + hi[i]) / 2);
  const span = Math.max(...[0, 1, 2].map(i => hi[i] - lo[i])) + 0.4;
  const k = Math.min(cv.width, cv.height) / span;
  const P = p => { const x = p[0] - ctr[0], y = p[1] - ctr[1], z = p[2] - ctr[2];
    const u = cy * x - sy * y, v = sy * x + cy * y;
    return [cv.width / 2 + k * u, cv.height / 2 - k * (cp * z - sp * v)]; };
  const line = (pts, color, width) => { g.strokeStyle = color; g.lineWidth = width; g.beginPath();
    pts.forEach((p, i) => { const q = P(p); i ? g.lineTo(q[0], q[1]) : g.moveTo(q[0], q[1]); });
    g.stroke(); };
  g.globalAlpha = 1;
  for (let v = -2; v <= 2; v += 0.5) {
    line([[ctr[0] - 2, ctr[1] + v, 0], [ctr[0] + 2, ctr[1] + v, 0]], "#eee", 1);
    line([[ctr[0] + v, ctr[1] - 2, 0], [ctr[0] + v, ctr[1] + 2, 0]], "#eee", 1); }
  line([[0, 0, 0], [0, 0, s.trunk]], "#8B5A2B", 4);
  line([[s.base[0], 0, 0], s.base], "#777", 5);
  for (const p of s.poses) line(p, "rgba(110,110,110,0.6)", 1.5);
  line(s.ready, "#0072B2", 3);
  g.font = "11px sans-serif";
  s.fruits.forEach((p, i) => { const q = P(p); g.fillStyle = "#E69F00"; g.beginPath();
    g.arc(q[0], q[1], 5, 0, 2 * Math.PI); g.fill(); g.strokeStyle = "#000"; g.lineWidth = 1;
    g.stroke(); g.fillStyle = "#000"; g.fillText(" " + s.names[i], q[0] + 5, q[1]); });
  g.fillText("drag to rotate; x towards the robot, z up", 6, cv.height - 6);
}
function drag() {
  let at = null; const cv = $("view3d");
  cv.addEventListener("mousedown", e => { at = [e.clientX, e.clientY]; });
  window.addEventListener("mouseup", () => { at = null; });
  cv.addEventListener("mousemove", e => { if (!at) return;
    yaw += (e.clientX - at[0]) / 100;
    pitch = Math.max(-1.5, Math.min(1.5, pitch + (e.clientY - at[1]) / 100));
    at = [e.clientX, e.clientY]; draw3d(); });
}
function save(name, text, type) {
  const a = el("a", {href: URL.createObjectURL(new Blob([text], {type})), download: name});
  document.body.appendChild(a); a.click(); a.remove();
}
async function download(path, name, type) {
  $("err-download").textContent = "";
  if (!last) { $("err-download").textContent = "no valid design yet"; return; }
  const r = await post(path, {fruits: last.result.fruits, rule: last.rule});
  const text = await r.text();
  if (!r.ok) {
    let msg = text; try { msg = Object.values(JSON.parse(text).errors).join("; "); } catch (e) {}
    $("err-download").textContent = msg; return;
  }
  if (text.startsWith('{"ok": false')) { $("err-download").textContent =
    Object.values(JSON.parse(text).errors).join("; "); return; }
  save(name, text, type);
}
async function orchard() {
  const file = $("orchard").files[0]; $("err-orchard").textContent = "";
  if (!file) { $("err-orchard").textContent = "choose an orchard file first"; return; }
  const text = await file.text(), fmt = /\.csv$/i.test(file.name) ? "csv" : "yaml";
  const body = {text, format: fmt, cover: $("cover").value};
  const res = await (await post("/api/orchard", body)).json();
  if (!res.ok) { $("err-orchard").textContent = Object.values(res.errors).join("; "); return; }
  const out = $("orchard-out"); out.innerHTML = "";
  const t = el("table", {}), rows = [];
  const designs = [["average (thesis)", "average"], [`cover ${res.cover.cover}`, "cover"]];
  for (const [label, k] of designs) {
    const e = res[k];
    rows.push([label, e.a.toFixed(3), e.b.toFixed(3), e.d.toFixed(3),
      `${e.trees_reached}/${res.trees}`,
      e.peak_torque.map(v => v === null ? "-" : v.toFixed(1)).join(" / "),
      e.misses.slice(0, 8).map(m => `${m.tree}: ${m.fruits.join(", ")}`).join("; ") +
      (e.misses.length > 8 ? ` ... (+${e.misses.length - 8})` : "")]);
  }
  table(t, ["design", "a (m)", "b (m)", "d (m)", "trees fully reached", "peak torques (N m)",
            "misses"], rows);
  out.appendChild(t);
  const a = res.per_tree.map(p => p.a);
  out.appendChild(el("p", {}, `${res.trees} trees; per-tree designs a = ` +
    `${Math.min(...a).toFixed(3)}` +
    ` ... ${Math.max(...a).toFixed(3)} m`));
  $("orchard-out").dataset.result = JSON.stringify({average: res.average.a, cover: res.cover.a});
}
async function init() {
  buildInputs(); drag();
  const info = await (await fetch("/api/trees")).json();
  trees = info.trees;
  for (const r of info.rules) $("rule").appendChild(el("option", {value: r}, r));
  for (const n of Object.keys(trees)) $("tree").appendChild(el("option", {value: n}, n));
  $("tree").appendChild(el("option", {value: ""}, "(custom)"));
  $("tree").addEventListener("change", () => { if (trees[$("tree").value]) {
    $("upload").value = ""; setFruits(trees[$("tree").value]); } });
  $("rule").addEventListener("change", () => schedule(0));
  $("upload").addEventListener("change", async () => {
    const file = $("upload").files[0]; $("err-upload").textContent = "";
    if (!file) return;
    const res = await (await post("/api/fruits", {text: await file.text()})).json();
    if (!res.ok) { $("err-upload").textContent = Object.values(res.errors).join("; "); return; }
    $("tree").value = ""; setFruits(res.fruits);
  });
  $("dl-json").addEventListener("click", () => { if (last) save("result.json",
    JSON.stringify(last.result, null, 2), "application/json"); });
  for (const [id, path, name, type] of [["dl-report", "/api/report", "report.html", "text/html"],
      ["dl-urdf", "/api/urdf", "arm.urdf", "application/xml"],
      ["dl-anim", "/api/animation", "animation.html", "text/html"]])
    $(id).addEventListener("click", () => download(path, name, type));
  $("orchard-run").addEventListener("click", orchard);
  const first = trees.peach ? "peach" : Object.keys(trees)[0];
  $("tree").value = first; setFruits(trees[first]);
}
init();
</script></body></html>
"""
