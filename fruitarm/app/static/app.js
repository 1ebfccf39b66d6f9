"use strict";
// The designer page: sends the inputs as typed, draws what the server answers. The server's
// design is the only source of numbers: a, b, d, the warnings, the one pick cycle (its fruits,
// its IK), the tables and the 3-D scene; with no pick cycle every view says so.
const FRUITS = ["highest", "lowest", "left", "right", "front"];
const LABELS = {highest: "1. Highest", lowest: "2. Lowest", left: "3. Left most",
                right: "4. Right most", front: "5. Front most"};
const COLORS = ["#0072B2", "#D55E00", "#009E73"], DASH = ["", "6,3", "8,3,2,3"];
const $ = id => document.getElementById(id);
let trees = {}, last = null, seq = 0, shown = 0, timer = null, edited = null;
let yaw = -0.9, pitch = 0.35, zoom = 1, busy = 0;
let tourView = null;                            // tour.js: {path, extent, frame} to draw

function el(tag, attrs, text) {
  const e = document.createElementNS(tag === "svg" || attrs.svg ? "http://www.w3.org/2000/svg"
    : "http://www.w3.org/1999/xhtml", tag);
  for (const [k, v] of Object.entries(attrs)) if (k !== "svg") e.setAttribute(k, v);
  if (text !== undefined) e.textContent = text;
  return e;
}
function working(on) {                          // the progress bar while anything is pending
  busy = Math.max(0, busy + (on ? 1 : -1));
  $("busy").hidden = busy === 0;
  document.body.setAttribute("aria-busy", busy ? "true" : "false");
}
function buildInputs() {
  for (const f of FRUITS) {
    const row = el("div", {class: "fruit"});
    row.appendChild(el("span", {}, LABELS[f]));
    for (const ax of "xyz") {
      const inp = el("input", {type: "text", id: `in-${f}-${ax}`, inputmode: "decimal",
        autocomplete: "off", spellcheck: "false", "aria-label": `${f} fruit ${ax} (m)`});
      inp.addEventListener("input", () => { edited = `${f}.${ax}`; syncTree(); schedule(); });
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
  edited = null; syncTree(); schedule(0);
}
function syncTree() {                           // the selector names the tree shown, or custom
  const now = fruits();
  const same = fr => FRUITS.every(f => [0, 1, 2].every(i => Number(now[f][i]) === fr[f][i]));
  const name = Object.keys(trees).find(n => same(trees[n]));
  $("tree").value = name === undefined ? "" : name;
}
function schedule(delay) {
  clearTimeout(timer);
  timer = setTimeout(update, typeof delay === "number" ? delay : 150);
}
async function post(path, body) {
  return await fetch(path, {method: "POST", headers: {"Content-Type": "application/json"},
    body: JSON.stringify(body)});
}
function messages(errors) { return Object.values(errors || {input: "bad input"}).join("; "); }
function clearErrors() {
  for (const f of FRUITS) { $(`err-${f}`).textContent = "";
    for (const ax of "xyz") $(`in-${f}-${ax}`).classList.remove("bad"); }
}
function showErrors(errors) {
  clearErrors();
  for (const [field, msg] of Object.entries(errors)) {
    let [f, ax] = field.split(".");
    if (!FRUITS.includes(f)) { $("err-" + FRUITS[0]).textContent = msg; continue; }
    // a relation between two fruits (lowest above highest, ...): outline the field just
    // edited when the message is about it, else the whole row the library names
    if (!ax && edited) {
      const [ef, eax] = edited.split(".");
      if (ef !== f && new RegExp(`\\b${ef}\\b`).test(msg)) { f = ef; ax = eax; }
      else if (ef === f) ax = eax;
    }
    $(`err-${f}`).textContent = msg;
    for (const a of (ax ? [ax] : ["x", "y", "z"])) $(`in-${f}-${a}`).classList.add("bad");
  }
}
async function update() {
  const my = ++seq, t0 = performance.now();
  let res;
  working(true);
  try {
    res = await (await post("/api/design", {fruits: fruits(), rule: $("rule").value})).json();
  } catch (e) { $("status").textContent = "server not answering: " + e; return; }
  finally { working(false); }
  if (my < shown) return;                       // an older answer arriving late
  shown = my;
  if (!res.ok) {
    showErrors(res.errors || {input: "bad input"});
    $("status").textContent = "invalid input: the outputs below are of the last valid design" +
      (last ? ` (a = ${last.a.toFixed(3)} m); downloads wait for valid input` : "");
    document.body.dataset.state = "invalid";
    document.body.dataset.seq = String(my);
    return;
  }
  clearErrors();
  $("err-download").textContent = "";            // valid again: downloads are of these inputs
  last = res;
  render(res);
  $("status").textContent = res.cycle ? `design updated: pick cycle over ${res.cycle.names
    .join(", ")} (${res.cycle.ik === "closed" ? "closed-form" : "numerical"} IK)`
    : "design updated: " + res.no_cycle;
  $("status").dataset.ms = String(Math.round(performance.now() - t0));
  document.body.dataset.state = "ok";
  document.body.dataset.seq = String(my);
  document.dispatchEvent(new CustomEvent("designed"));  // tour.js: the tour of this design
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
  } else {                                      // nothing of the previous design stays
    for (const id of ["plot-angles", "plot-torques"]) empty($(id), r.no_cycle);
  }
  table($("peaks"), ["fruit", "joint 1", "joint 2", "joint 3"],
        FRUITS.map(f => [f, ...r.peaks[f].map(v => v === null ? "-" : v.toFixed(1))]));
  $("motors").innerHTML = ""; $("motors-none").textContent = "";
  if (r.motors) {
    const m = r.motors, cols = [
      ["peak_torque", "peak N m", 1, "largest joint torque over the cycle"],
      ["rms_torque", "RMS N m", 1, "root-mean-square joint torque over the cycle"],
      ["peak_speed", "rad/s", 2, "fastest joint speed"],
      ["peak_power", "peak W", 1, "largest mechanical power at the joint"],
      ["gear", "|G|", 2, "gear ratio: the motor turns |G| times faster than the joint"],
      ["motor_peak_torque", "motor peak N m", 3, "peak torque at the motor (joint / |G|)"],
      ["motor_rms_torque", "motor RMS N m", 3,
       "root-mean-square motor torque: the steady load that heats the motor"],
      ["motor_peak_rpm", "motor rpm", 0, "fastest motor speed"]];
    table($("motors"), ["joint", ...cols.map(c => c[1])],
          [0, 1, 2].map(j => [j + 1, ...cols.map(c => m[c[0]][j].toFixed(c[2]))]),
          ["", ...cols.map(c => c[3])]);
  } else { $("motors-none").textContent = "no motor sizing: " + r.no_cycle; }
  draw3d();
}
function table(t, head, rows, titles) {
  t.innerHTML = "";
  const h = el("tr", {});
  head.forEach((x, i) => h.appendChild(el("th", titles && titles[i] ? {title: titles[i]} : {},
    x)));
  t.appendChild(h);
  for (const row of rows) { const tr = el("tr", {});
    row.forEach((x, i) => tr.appendChild(el(i ? "td" : "th", {}, String(x)))); t.appendChild(tr); }
}
function empty(svg, text) {
  svg.innerHTML = "";
  svg.appendChild(el("rect", {svg: 1, x: 1, y: 1, width: 598, height: 298, fill: "none",
    stroke: "#bbb"}));
  const words = String(text).split(" "), lines = [""];
  for (const w of words) {
    if ((lines[lines.length - 1] + " " + w).length > 70) lines.push(w);
    else lines[lines.length - 1] += (lines[lines.length - 1] ? " " : "") + w;
  }
  lines.slice(0, 8).forEach((ln, i) => svg.appendChild(el("text", {svg: 1, x: 300,
    y: 120 + 18 * i, "text-anchor": "middle", class: "none"}, ln)));
}
function ticks(lo, hi, n) {
  const step0 = (hi - lo) / n, mag = Math.pow(10, Math.floor(Math.log10(step0)));
  const step = [1, 2, 5, 10].map(s => s * mag).find(s => s >= step0);
  const out = []; for (let v = Math.ceil(lo / step) * step; v <= hi + 1e-9; v += step) out.push(v);
  return out;
}
function plot(svg, c, y, ylabel, title) {
  svg.innerHTML = "";
  const W = 600, H = 300, L = 60, R = 10, T = 50, B = 40, t = c.t;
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
    // the legend sits in the title band, above the axes: never on a curve
    const lx = W - R - 3 * 78 + 78 * j;
    svg.appendChild(el("line", {svg: 1, x1: lx, x2: lx + 20, y1: 25, y2: 25, stroke: COLORS[j],
      "stroke-width": 2, "stroke-dasharray": DASH[j]}));
    svg.appendChild(el("text", {svg: 1, x: lx + 24, y: 29, fill: COLORS[j], class: "legend"},
      `Joint ${j + 1}`));
  }
  svg.appendChild(el("text", {svg: 1, x: L, y: 14, "font-weight": "bold"}, title));
  svg.appendChild(el("text", {svg: 1, x: (L + W - R) / 2, y: H - 8, "text-anchor": "middle"},
    "Time (s)"));
  svg.appendChild(el("text", {svg: 1, x: 14, y: (T + H - B) / 2, "text-anchor": "middle",
    transform: `rotate(-90 14 ${(T + H - B) / 2})`}, ylabel));
}
function fitCanvas() {                          // the canvas's pixels follow its CSS width
  const cv = $("view3d"), r = window.devicePixelRatio || 1;
  const w = Math.max(200, Math.round(cv.clientWidth || 400));
  const h = Math.round(w * 0.82);
  if (cv.width !== Math.round(w * r)) {
    cv.width = Math.round(w * r);
    cv.height = Math.round(h * r);
  }
  return r;
}
function draw3d() {
  const cv = $("view3d"), r = fitCanvas(), g = cv.getContext("2d"), s = last && last.scene;
  g.setTransform(1, 0, 0, 1, 0, 0);
  g.clearRect(0, 0, cv.width, cv.height);
  if (!s) return;
  g.scale(r, r);
  const W = cv.width / r, H = cv.height / r;
  const cy = Math.cos(yaw), sy = Math.sin(yaw), cp = Math.cos(pitch), sp = Math.sin(pitch);
  // the camera frames the arm (ready pose and every pose), the fruits, the base and the trunk
  const all = [...s.fruits, ...s.ready, ...s.poses.flat(), [0, 0, 0], [s.base[0], 0, 0],
    [0, 0, s.trunk], ...(tourView ? tourView.extent : [])];
  const lo = [0, 1, 2].map(i => Math.min(...all.map(p => p[i])));
  const hi = [0, 1, 2].map(i => Math.max(...all.map(p => p[i])));
  const ctr = [0, 1, 2].map(i => (lo[i] + hi[i]) / 2);
  const span = Math.hypot(...[0, 1, 2].map(i => hi[i] - lo[i])) * 1.08;
  const k = zoom * Math.min(W, H - 16) / span;
  const P = p => { const x = p[0] - ctr[0], y = p[1] - ctr[1], z = p[2] - ctr[2];
    const u = cy * x - sy * y, v = sy * x + cy * y;
    return [W / 2 + k * u, (H - 16) / 2 - k * (cp * z - sp * v)]; };
  const line = (pts, color, width) => { g.strokeStyle = color; g.lineWidth = width; g.beginPath();
    pts.forEach((p, i) => { const q = P(p); i ? g.lineTo(q[0], q[1]) : g.moveTo(q[0], q[1]); });
    g.stroke(); };
  const ext = Math.max(hi[0] - lo[0], hi[1] - lo[1]) / 2 + 0.5;
  for (let v = -ext; v <= ext + 1e-9; v += ext / 4) {
    line([[ctr[0] - ext, ctr[1] + v, 0], [ctr[0] + ext, ctr[1] + v, 0]], "#eee", 1);
    line([[ctr[0] + v, ctr[1] - ext, 0], [ctr[0] + v, ctr[1] + ext, 0]], "#eee", 1); }
  line([[0, 0, 0], [0, 0, s.trunk]], "#8B5A2B", 4);
  line([[s.base[0], 0, 0], s.base], "#777", 5);
  for (const p of s.poses) line(p, "rgba(110,110,110,0.6)", 1.5);
  line(s.ready, "#0072B2", 3);
  if (tourView) {                               // the tour: its tool path, the arm along it
    g.setLineDash([4, 3]); line(tourView.path, "rgba(204,121,167,0.9)", 1.5); g.setLineDash([]);
    if (tourView.frame) line(tourView.frame, "#CC79A7", 3.5);
  }
  g.font = "12px sans-serif";
  const near = (tourView && tourView.near) || [];   // reached only near a singularity: red ring
  const marks = s.fruits.map((p, i) => ({q: P(p), name: s.names[i], near: !!near[i]}));
  for (const m of marks) { g.fillStyle = "#E69F00"; g.beginPath();
    g.arc(m.q[0], m.q[1], 5, 0, 2 * Math.PI); g.fill(); g.strokeStyle = m.near ? "#D00" : "#000";
    g.lineWidth = m.near ? 3 : 1; g.stroke(); }
  cv.dataset.nearSingular = JSON.stringify(marks.filter(m => m.near).map(m => m.name));
  // labels that do not overlap: top to bottom, each moved below any label it would cover
  const boxes = [];
  for (const m of [...marks].sort((a, b) => a.q[1] - b.q[1])) {
    const w = g.measureText(m.name).width + 4;
    let x = m.q[0] + 7, y = m.q[1] + 4;
    if (x + w > W) x = m.q[0] - 7 - w;
    for (let moved = true, n = 0; moved && n < 20; n++) {
      moved = false;
      const hit = b => x < b[0] + b[2] && b[0] < x + w && y - 12 < b[1] && b[1] - 12 < y;
      for (const b of boxes) if (hit(b)) {
        y = b[1] + 13; moved = true; }
    }
    boxes.push([x, y, w]);
    g.fillStyle = "#000"; g.fillText(m.name, x, y);
  }
  g.fillStyle = "#555";
  g.fillText("drag: rotate; pinch / scroll: zoom; x towards the robot, z up", 6, H - 4);
  // for the tests: the label boxes, and whether every point of the scene is in the frame
  cv.dataset.labels = JSON.stringify(boxes.map(b => [b[0], b[1] - 12, b[2], 13]));
  cv.dataset.framed = String(all.map(P).every(q => q[0] >= 0 && q[0] <= W && q[1] >= 0 &&
    q[1] <= H - 16));
  cv.dataset.view = JSON.stringify({yaw, pitch, zoom});
}
function gestures() {                           // mouse, touch and pen: rotate and zoom
  const cv = $("view3d"), pts = new Map();
  let pinch = null;
  cv.addEventListener("pointerdown", e => { cv.setPointerCapture(e.pointerId);
    pts.set(e.pointerId, [e.clientX, e.clientY]); pinch = null; });
  const end = e => { pts.delete(e.pointerId); pinch = null; };
  cv.addEventListener("pointerup", end); cv.addEventListener("pointercancel", end);
  cv.addEventListener("pointermove", e => {
    if (!pts.has(e.pointerId)) return;
    const at = pts.get(e.pointerId);
    if (pts.size === 1) {
      yaw += (e.clientX - at[0]) / 100;
      pitch = Math.max(-1.5, Math.min(1.5, pitch + (e.clientY - at[1]) / 100));
    }
    pts.set(e.pointerId, [e.clientX, e.clientY]);
    if (pts.size === 2) {
      const [p, q] = [...pts.values()], dist = Math.hypot(p[0] - q[0], p[1] - q[1]);
      if (pinch) zoom = Math.max(0.3, Math.min(6, zoom * dist / pinch));
      pinch = dist;
    }
    draw3d();
  });
  cv.addEventListener("wheel", e => { e.preventDefault();
    zoom = Math.max(0.3, Math.min(6, zoom * Math.exp(-e.deltaY / 500))); draw3d(); },
    {passive: false});
  window.addEventListener("resize", draw3d);
}
function save(name, text, type) {
  const a = el("a", {href: URL.createObjectURL(new Blob([text], {type})), download: name});
  document.body.appendChild(a); a.click(); a.remove();
}
function downloadable() {                       // a download is of the inputs as shown
  $("err-download").textContent = "";
  if (document.body.dataset.state !== "ok" || !last) {
    $("err-download").textContent = "the inputs are invalid: fix them first (a download " +
      "is of the design the inputs give, not of the last valid one)";
    return false;
  }
  return true;
}
async function download(path, name, type) {
  if (!downloadable()) return;
  working(true);
  try {
    const r = await post(path, {fruits: last.result.fruits, rule: last.rule});
    const text = await r.text();
    if (!r.ok || text.startsWith('{"ok":false')) {
      let msg = text; try { msg = messages(JSON.parse(text).errors); } catch (e) {}
      $("err-download").textContent = msg; return;
    }
    save(name, text, type);
  } catch (e) { $("err-download").textContent = "server not answering: " + e; }
  finally { working(false); }
}
async function orchard() {
  const file = $("orchard").files[0], out = $("orchard-out");
  $("err-orchard").textContent = ""; out.innerHTML = ""; delete out.dataset.result;
  if (!file) { $("err-orchard").textContent = "choose an orchard file first"; return; }
  const text = await file.text(), fmt = /\.csv$/i.test(file.name) ? "csv" : "yaml";
  const body = {text, format: fmt, cover: $("cover").value};
  working(true);
  $("err-orchard").textContent = "designing the orchard...";
  let res;
  try { res = await (await post("/api/orchard", body)).json(); }
  catch (e) { $("err-orchard").textContent = "server not answering: " + e; return; }
  finally { working(false); }
  $("err-orchard").textContent = "";
  if (!res.ok) { $("err-orchard").textContent = messages(res.errors); return; }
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
  out.appendChild(el("p", {}, `${res.trees} ${res.trees === 1 ? "tree" : "trees"}; ` +
    `per-tree designs a = ${Math.min(...a).toFixed(3)} ... ${Math.max(...a).toFixed(3)} m`));
  out.dataset.result = JSON.stringify({average: res.average.a, cover: res.cover.a});
}
async function init() {
  buildInputs(); gestures();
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
    if (!res.ok) { $("err-upload").textContent = messages(res.errors); return; }
    setFruits(res.fruits);
  });
  $("dl-json").addEventListener("click", () => { if (downloadable()) save("result.json",
    JSON.stringify(last.result, null, 2), "application/json"); });
  for (const [id, path, name, type] of [["dl-report", "/api/report", "report.html", "text/html"],
      ["dl-urdf", "/api/urdf", "arm.urdf", "application/xml"],
      ["dl-anim", "/api/animation", "animation.html", "text/html"],
      ["dl-tour", "/api/tour-animation", "tour-animation.html", "text/html"]])
    $(id).addEventListener("click", () => download(path, name, type));
  $("orchard-run").addEventListener("click", orchard);
  const first = trees.peach ? "peach" : Object.keys(trees)[0];
  $("tree").value = first; setFruits(trees[first]);
}
init();
