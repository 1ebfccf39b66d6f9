"use strict";
// The picking tour of the design on the page (beyond the thesis): after every design update
// the page posts the same inputs to /api/tour and shows what the server planned for that one
// design: the order of the fruits, the total time and energy against the thesis's
// reach-and-return, the peak torques against the motor sizing, the velocity kinematics at each
// fruit, and the tour animated in the page's 3-D view (app.js draws `tourView`).
let tour = null, tourSeq = 0, tourFrame = 0, tourPlaying = false, tourClock0 = 0, tourT0 = 0;

function tourFixed(v, n) { return v === null || v === undefined ? "-" : v.toFixed(n); }
function tourClear(why) {                       // nothing of an earlier tour stays
  tourStop(); tour = null; tourView = null;
  for (const id of ["tour-order", "tour-totals", "tour-peaks", "tour-manip"]) $(id).innerHTML = "";
  $("tour-play").disabled = true; $("tour-time").disabled = true;
  $("tour-clock").textContent = ""; $("tour-status").textContent = why;
  $("tour").dataset.state = "none";
  delete $("view3d").dataset.tourFrame; delete $("view3d").dataset.tourTool;
  draw3d();
}
async function tourUpdate() {
  if (!last) return;
  const my = ++tourSeq;
  $("tour-status").textContent = "planning the tour...";
  let res;
  working(true);
  try { res = await (await post("/api/tour", {fruits: last.result.fruits, rule: last.rule}))
    .json(); }
  catch (e) { if (my === tourSeq) tourClear("server not answering: " + e); return; }
  finally { working(false); }
  if (my !== tourSeq) return;                   // a newer design's tour is on its way
  if (!res.ok) { tourClear("no picking tour: " + messages(res.errors)); return; }
  tourRender(res);
}
function tourRender(r) {
  tourStop(); tour = r;
  const ol = $("tour-order"); ol.innerHTML = "";
  for (const n of r.names) ol.appendChild(el("li", {}, n));
  const t = r.tour, rr = r.reach_and_return;
  table($("tour-totals"), ["", "time (s)", "energy (J)"], [
    ["picking tour", t.total_time_s.toFixed(2), t.energy_j.toFixed(1)],
    ["reach-and-return (thesis)", rr.total_time_s.toFixed(2), rr.energy_j.toFixed(1)],
    ["tour / reach-and-return", (t.total_time_s / rr.total_time_s).toFixed(3),
     (t.energy_j / rr.energy_j).toFixed(3)]]);
  const lim = r.sizing.peak_torque_nm;
  table($("tour-peaks"), ["joint", "tour N m", "reach-and-return N m", "motor sizing N m",
    "tour / sizing"], [0, 1, 2].map(j => [j + 1, t.peak_torque_nm[j].toFixed(1),
    rr.peak_torque_nm[j].toFixed(1), lim[j].toFixed(1),
    (t.peak_torque_nm[j] / lim[j]).toFixed(3)]),
    ["", "largest joint torque along the tour", "largest joint torque of the thesis's way",
     "the peak torque the motors are sized for (the tour's legs keep within it)", ""]);
  const m = r.manipulability;
  table($("tour-manip"), ["fruit", "w (m³/rad³)", "σmin (m/rad)", "s3 / s1", "near singular"],
    FRUITS.map((f, i) => [f, tourFixed(m.yoshikawa[i], 3), tourFixed(m.sigma_min[i], 3),
      tourFixed(m.inverse_condition[i], 3), m.inverse_condition[i] === null ? "not reached"
      : (m.near_singular[i] ? "yes" : "no")]),
    ["", "manipulability: volume of the tool's velocity ellipsoid for unit joint speeds",
     "tool speed per unit joint speed in the worst direction (0 at a singularity)",
     "inverse condition number (1: every direction alike, 0: singular)",
     `below ${m.threshold}: the arm reaches this fruit only near a singularity`]);
  $("tour-status").textContent = `tour of ${r.names.length} fruits: ${t.total_time_s.toFixed(2)}` +
    ` s against ${rr.total_time_s.toFixed(2)} s for reach-and-return` +
    (m.near_singular_count ? `; ${m.near_singular_count} fruit(s) near a singularity` : "");
  const fr = r.animation.frames, pts = fr.flat();
  const lo = [0, 1, 2].map(i => Math.min(...pts.map(p => p[i])));
  const hi = [0, 1, 2].map(i => Math.max(...pts.map(p => p[i])));
  tourView = {path: fr.map(f => f[f.length - 1]), frame: null, extent: [lo, hi],
    near: m.near_singular};
  const s = $("tour-time");
  s.max = String(fr.length - 1); s.value = "0"; s.disabled = false;
  $("tour-play").disabled = false;
  $("tour").dataset.state = "ok";
  $("tour").dataset.frames = String(fr.length);
  tourShow(0, false);
}
function tourShow(k, draw = true) {            // frame k of the animation in the 3-D view
  const a = tour.animation, n = a.t.length;
  tourFrame = Math.max(0, Math.min(n - 1, k));
  if (draw) tourView.frame = a.frames[tourFrame];
  $("tour-time").value = String(tourFrame);
  const kn = a.knots, tk = a.t[tourFrame];
  $("tour-clock").textContent = `t = ${tk.toFixed(1)} s of ${a.t[n - 1].toFixed(1)} s`;
  const cv = $("view3d");
  cv.dataset.tourFrame = String(tourFrame);
  cv.dataset.tourTool = JSON.stringify(a.frames[tourFrame][a.frames[tourFrame].length - 1]);
  cv.dataset.tourKnots = String(kn.length);
  draw3d();
}
function tourStep(now) {
  if (!tourPlaying) return;
  const a = tour.animation, n = a.t.length, at = tourT0 + (now - tourClock0) / 1000;
  let k = tourFrame;
  while (k + 1 < n && a.t[k + 1] <= at) k++;
  tourShow(k);
  if (k >= n - 1) { tourStop(); return; }
  requestAnimationFrame(tourStep);
}
function tourPlay() {
  if (!tour) return;
  if (tourPlaying) { tourStop(); return; }
  if (tourFrame >= tour.animation.t.length - 1) tourFrame = 0;
  tourPlaying = true; $("tour-play").textContent = "Pause";
  tourClock0 = performance.now(); tourT0 = tour.animation.t[tourFrame];
  tourShow(tourFrame);
  requestAnimationFrame(tourStep);
}
function tourStop() { tourPlaying = false; $("tour-play").textContent = "Play the tour"; }

$("tour-play").addEventListener("click", tourPlay);
$("tour-time").addEventListener("input", () => { tourStop(); tourShow(Number($("tour-time")
  .value)); });
document.addEventListener("designed", tourUpdate);
