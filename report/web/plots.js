// stepsynth report: the plots (uPlot), with the contact phases shaded, the
// events marked, hover values in the legend, and the animation's time shown as
// a cursor line that every plot shares (a click on a plot seeks the animation).
(function (SS) {
"use strict";

const DEG = 180 / Math.PI;

SS.TIME_PLOTS = [
  { id: "theta", title: "pitch \u03b8 (positive nose-up)", unit: "deg",
    series: [{ col: "theta", label: "\u03b8", scale: DEG }] },
  { id: "delta", title: "slider deflection \u03b4 (positive backwards, spring compressed)", unit: "mm",
    series: [{ col: "delta", label: "\u03b4", scale: 1000 }] },
  { id: "drive", title: "drive acceleration a(t) and rear axle speed", unit: "m/s\u00b2", unit2: "m/s",
    series: [{ col: "accel", label: "a(t)" }, { col: "speed", label: "speed", axis2: true }] },
  { id: "loads", title: "wheel loads", unit: "N",
    series: [{ col: "rear_load", label: "rear load" }, { col: "front_load", label: "front load" }] },
  { id: "friction", title: "friction coefficient the traction requires", unit: "1",
    series: [{ col: "friction_required", label: "\u03bc required" }], limit: "tire_friction" },
  { id: "clearance", title: "clearance of the wheels to the step corner / riser", unit: "mm",
    series: [{ col: "front_clearance", label: "front", scale: 1000 }, { col: "rear_clearance", label: "rear", scale: 1000 }],
    clamp: true },
  { id: "energy", title: "energy: mechanical, drive work, dissipated", unit: "J",
    series: [{ col: "energy", label: "energy" }, { col: "drive_work", label: "drive work" }, { col: "dissipated", label: "dissipated" }] },
  // What the motors must do (docs/model.md section 10); the phases' +MOTOR_MAX / +MOTOR_MIN shade saturation.
  { id: "motors", title: "drive torque at the wheels and wheel speed (relative to the body)", unit: "N m", unit2: "rpm",
    series: [{ col: "rear_torque", label: "rear torque" }, { col: "front_torque", label: "front torque" },
             { col: "rear_wheel_speed", label: "rear speed", scale: 60 / (2 * Math.PI), axis2: true },
             { col: "front_wheel_speed", label: "front speed", scale: 60 / (2 * Math.PI), axis2: true }] },
];

const DASHES = [[], [6, 3], [2, 3], [8, 3, 2, 3]];

function val(v, scale) {
  return typeof v === "number" && isFinite(v) ? v * (scale || 1) : null;
}

// Rows of all results merged by time: x, then for each result the sample index or -1.
function mergeTimes(results) {
  const rows = [];
  results.forEach((r, k) => r.trajectory.t.forEach((t, i) => rows.push([t, k, i])));
  rows.sort((a, b) => a[0] - b[0] || a[1] - b[1] || a[2] - b[2]);
  return rows;
}

function phaseSpans(result) {
  const t = result.trajectory.t, ph = result.trajectory.phase || [];
  const spans = [];
  let start = 0;
  for (let i = 1; i <= t.length; i++) {
    if (i === t.length || ph[i] !== ph[start]) {
      spans.push([t[start], t[Math.min(i, t.length - 1)], ph[start]]);
      start = i;
    }
  }
  return spans;
}

function axisCommon() {
  return { stroke: "#333", grid: { stroke: "rgba(0,0,0,0.07)" }, ticks: { stroke: "rgba(0,0,0,0.2)" } };
}

// A cursor line (the animation's time) inside a plot's overlay.
function addAnimCursor(u) {
  const line = document.createElement("div");
  line.className = "ss-anim-cursor";
  u.over.appendChild(line);
  return line;
}

// Time plots for one or several results. opts: {onSeek(t), syncKey, shading}.
SS.makeTimePlots = function (container, results, opts) {
  const plots = [];
  const rows = mergeTimes(results);
  const single = results.length === 1;
  const xs = rows.map((r) => r[0]);
  const spans = single && opts.shading !== false ? phaseSpans(results[0]) : [];
  for (const spec of SS.TIME_PLOTS) {
    if (!results.some((r) => spec.series.some((s) => r.trajectory[s.col]))) continue;
    const data = [xs];
    const series = [{ label: "t, s", value: (u, v) => (v == null ? "--" : v.toFixed(4)) }];
    results.forEach((r, k) => {
      spec.series.forEach((s, q) => {
        const col = r.trajectory[s.col] || [];
        data.push(rows.map(([, rk, i]) => (rk === k ? val(col[i], s.scale) : null)));
        series.push({
          label: (single ? "" : SS.resultLabel(r, k) + ": ") + s.label,
          stroke: single ? SS.COLORS[q % SS.COLORS.length] : SS.COLORS[k % SS.COLORS.length],
          dash: single ? (s.axis2 ? [6, 3] : []) : DASHES[q % DASHES.length],
          width: 1.6,
          scale: s.axis2 ? "y2" : "y",
          spanGaps: true,
          points: { show: false },
          value: (u, v) => (v == null ? "--" : SS.fmt(v, 4)),
        });
      });
    });
    if (spec.limit) {
      results.forEach((r, k) => {
        const lim = r.scenario && r.scenario.robot ? r.scenario.robot[spec.limit] : null;
        if (typeof lim !== "number") return;
        data.push(rows.map(() => lim));
        series.push({ label: (single ? "" : SS.resultLabel(r, k) + ": ") + "tire friction", stroke: "#888",
                      dash: [2, 4], width: 1, scale: "y", points: { show: false } });
      });
    }
    const events = [];
    results.forEach((r, k) => (r.events || []).forEach((e) => {
      if (typeof e.t === "number") events.push({ t: e.t, kind: e.kind, color: single ? "#444" : SS.COLORS[k % SS.COLORS.length] });
    }));
    const box = SS.el("div", { class: "ss-plot", "data-plot-id": spec.id });
    box.appendChild(SS.el("div", { class: "ss-plot-title", text: spec.title }));
    container.appendChild(box);
    const width = () => Math.max(300, box.clientWidth - 8);
    const plot = { id: spec.id, title: spec.title, events: 0, cursor: null, u: null };
    const scales = { x: { time: false }, y: {} };
    if (spec.clamp) {
      scales.y.range = (u, min, max) => {
        if (min == null || max == null) return [-5, 50];
        const lo = Math.min(min, -2);
        const hi = Math.min(max, Math.max(50, 4 * Math.abs(Math.min(min, 0)) + 30));
        return [lo - 0.05 * (hi - lo), hi];
      };
    }
    const axes = [Object.assign(axisCommon(), { label: "t, s", size: 40, labelSize: 18 }),
                  Object.assign(axisCommon(), { label: spec.unit, scale: "y", size: 60, labelSize: 18 })];
    if (spec.unit2) {
      scales.y2 = {};
      axes.push(Object.assign(axisCommon(), { label: spec.unit2, scale: "y2", side: 1, size: 55, labelSize: 18, grid: { show: false } }));
    }
    const u = new uPlot({
      width: width(), height: 190,
      scales, axes, series,
      cursor: { sync: { key: opts.syncKey || "ss-time" }, drag: { x: true, y: false } },
      legend: { live: true },
      hooks: {
        drawClear: [(u) => {
          const ctx = u.ctx, bb = u.bbox;
          ctx.save();
          for (const [t0, t1, ph] of spans) {
            const a = Math.max(bb.left, u.valToPos(t0, "x", true));
            const b = Math.min(bb.left + bb.width, u.valToPos(t1, "x", true));
            if (b > a) { ctx.fillStyle = SS.phaseColor(ph); ctx.fillRect(a, bb.top, b - a, bb.height); }
          }
          ctx.restore();
        }],
        draw: [(u) => {
          const ctx = u.ctx, bb = u.bbox;
          const [x0, x1] = [u.scales.x.min, u.scales.x.max];
          let n = 0;
          ctx.save();
          ctx.setLineDash([4, 3]);
          ctx.lineWidth = 1;
          for (const e of events) {
            if (e.t < x0 || e.t > x1) continue;
            const px = Math.round(u.valToPos(e.t, "x", true)) + 0.5;
            ctx.strokeStyle = e.color;
            ctx.beginPath(); ctx.moveTo(px, bb.top); ctx.lineTo(px, bb.top + bb.height); ctx.stroke();
            n++;
          }
          ctx.restore();
          plot.events = n;
          box.setAttribute("data-events", String(n));
        }],
      },
    }, data, box);
    plot.u = u;
    plot.eventList = events;
    plot.cursor = addAnimCursor(u);
    box.setAttribute("data-points", String(u.data[0].length));
    box.setAttribute("data-series", String(u.series.length - 1));
    u.over.addEventListener("click", (ev) => {
      if (opts.onSeek) opts.onSeek(u.posToVal(ev.offsetX, "x"));
    });
    plots.push(plot);
  }

  const onResize = () => plots.forEach((p) => p.u.setSize({ width: Math.max(300, p.u.root.parentNode.clientWidth - 8), height: 190 }));
  window.addEventListener("resize", onResize);
  return {
    plots,
    setTime(T) {
      for (const p of plots) {
        const left = p.u.valToPos(T, "x");
        p.cursor.style.left = left.toFixed(1) + "px";
        p.cursor.setAttribute("data-t", String(T));
        p.cursor.style.display = isFinite(left) ? "block" : "none";
      }
    },
    destroy() {
      window.removeEventListener("resize", onResize);
      plots.forEach((p) => p.u.destroy());
    },
  };
};

// A scatter-with-lines plot of points [{x, y1, y2}] with a click on a point.
// spec: {id, title, xLabel, y1Label, y2Label, y1Name, y2Name, onPick(index), zeroY2}.
SS.makePointPlot = function (container, points, spec) {
  const order = points.map((p, i) => i).sort((a, b) => points[a].x - points[b].x);
  const xs = order.map((i) => points[i].x);
  const y1 = order.map((i) => val(points[i].y1));
  const y2 = order.map((i) => val(points[i].y2));
  const box = SS.el("div", { class: "ss-plot", "data-plot-id": spec.id });
  box.appendChild(SS.el("div", { class: "ss-plot-title", text: spec.title }));
  container.appendChild(box);
  const width = () => Math.max(300, box.clientWidth - 8);
  const series = [
    { label: spec.xLabel, value: (u, v) => (v == null ? "--" : SS.fmt(v, 5)) },
    { label: spec.y1Name, stroke: SS.COLORS[0], width: 1.5, scale: "y", spanGaps: true,
      points: { show: true, size: 9, fill: SS.COLORS[0] }, value: (u, v) => (v == null ? "--" : SS.fmt(v, 4)) },
    { label: spec.y2Name, stroke: SS.COLORS[1], width: 1.5, dash: [6, 3], scale: "y2", spanGaps: true,
      points: { show: true, size: 9, fill: SS.COLORS[1] }, value: (u, v) => (v == null ? "--" : SS.fmt(v, 4)) },
  ];
  const hooks = {};
  if (spec.zeroY2) {
    hooks.draw = [(u) => {
      const ctx = u.ctx, bb = u.bbox;
      const py = u.valToPos(0, "y2", true);
      if (py < bb.top || py > bb.top + bb.height) return;
      ctx.save(); ctx.strokeStyle = "rgba(214,39,40,0.5)"; ctx.setLineDash([2, 2]);
      ctx.beginPath(); ctx.moveTo(bb.left, py); ctx.lineTo(bb.left + bb.width, py); ctx.stroke(); ctx.restore();
    }];
  }
  const u = new uPlot({
    width: width(), height: 260,
    scales: { x: { time: false }, y: {}, y2: {} },
    axes: [Object.assign(axisCommon(), { label: spec.xLabel, size: 40, labelSize: 18 }),
           Object.assign(axisCommon(), { label: spec.y1Label, scale: "y", size: 60, labelSize: 18 }),
           Object.assign(axisCommon(), { label: spec.y2Label, scale: "y2", side: 1, size: 60, labelSize: 18, grid: { show: false } })],
    series,
    cursor: { drag: { x: false, y: false } },
    hooks,
  }, [xs, y1, y2], box);
  box.setAttribute("data-points", String(xs.length));
  u.over.addEventListener("click", () => {
    const idx = u.cursor.idx;
    if (idx != null && spec.onPick) spec.onPick(order[idx]);
  });
  const onResize = () => u.setSize({ width: width(), height: 260 });
  window.addEventListener("resize", onResize);
  return {
    u,
    order,
    // Page coordinates of point i (original order) on the left-axis series (or the right if null).
    position(i) {
      const k = order.indexOf(i);
      const rect = u.over.getBoundingClientRect();
      const y = y1[k] != null ? u.valToPos(y1[k], "y") : u.valToPos(y2[k], "y2");
      return { x: rect.left + u.valToPos(xs[k], "x"), y: rect.top + y };
    },
    destroy() { window.removeEventListener("resize", onResize); u.destroy(); },
  };
};

// Several frontiers in one plot (a report of several sweeps): one series per
// curve, each curve's points [{x, y, filled}] in its own color; a marker is
// drawn filled when `filled` (verified and confirmed by MuJoCo) and open
// otherwise, as `stepsynth plot` draws frontier.svg (report/svg_plot.cpp).
// spec: {id, title, xLabel, yLabel, onPick(curve, index)}.
SS.makeCurvesPlot = function (container, curves, spec) {
  const xs = [...new Set(curves.flatMap((c) => c.points.map((p) => p.x)))].sort((a, b) => a - b);
  // Per curve: the y at each x (null where the curve has no point there) and
  // the point's index in the curve.
  const at = curves.map((c) => {
    const ys = xs.map(() => null), index = xs.map(() => -1);
    c.points.forEach((p, i) => { const k = xs.indexOf(p.x); ys[k] = val(p.y); index[k] = i; });
    return { ys, index };
  });
  const box = SS.el("div", { class: "ss-plot", "data-plot-id": spec.id });
  box.appendChild(SS.el("div", { class: "ss-plot-title", text: spec.title }));
  container.appendChild(box);
  const width = () => Math.max(300, box.clientWidth - 8);
  const color = (k) => SS.COLORS[k % SS.COLORS.length];
  const series = [{ label: spec.xLabel, value: (u, v) => (v == null ? "--" : SS.fmt(v, 5)) }];
  curves.forEach((c, k) => series.push({ label: c.label, stroke: color(k), width: 1.5, scale: "y", spanGaps: true,
    points: { show: false }, value: (u, v) => (v == null ? "--" : SS.fmt(v, 4)) }));
  const drawMarkers = (u) => {
    const ctx = u.ctx;
    ctx.save();
    ctx.lineWidth = 1.5 * devicePixelRatio;
    curves.forEach((c, k) => at[k].ys.forEach((y, j) => {
      if (y === null || !u.series[k + 1].show) return;
      const px = u.valToPos(xs[j], "x", true), py = u.valToPos(y, "y", true);
      ctx.beginPath();
      ctx.arc(px, py, 4 * devicePixelRatio, 0, 2 * Math.PI);
      ctx.fillStyle = c.points[at[k].index[j]].filled ? color(k) : "#fff";
      ctx.strokeStyle = color(k);
      ctx.fill();
      ctx.stroke();
    }));
    ctx.restore();
  };
  const pad = (u, lo, hi) => {
    if (lo == null || hi == null) return [0, 1];
    const m = 0.05 * (hi - lo || Math.abs(hi) || 1);
    return [lo - m, hi + m];
  };
  const u = new uPlot({
    width: width(), height: 300,
    // A margin around the points, so that a marker at the ends is drawn whole.
    scales: { x: { time: false, range: pad }, y: { range: pad } },
    axes: [Object.assign(axisCommon(), { label: spec.xLabel, size: 40, labelSize: 18 }),
           Object.assign(axisCommon(), { label: spec.yLabel, scale: "y", size: 60, labelSize: 18 })],
    series,
    cursor: { drag: { x: false, y: false } },
    hooks: { draw: [drawMarkers] },
  }, [xs, ...at.map((a) => a.ys)], box);
  box.setAttribute("data-series", String(curves.length));
  if (curves.some((c) => c.points.some((p) => !p.filled && val(p.y) !== null))) {
    box.appendChild(SS.el("div", { class: "ss-note ss-open-note", text: "open markers: not verified or not confirmed by MuJoCo" }));
  }
  // A click picks the curve whose point at the cursor's step height is nearest.
  u.over.addEventListener("click", () => {
    const j = u.cursor.idx;
    if (j == null || !spec.onPick) return;
    let best = -1, dist = Infinity;
    at.forEach((a, k) => {
      if (a.ys[j] === null || !u.series[k + 1].show) return;
      const d = Math.abs(u.valToPos(a.ys[j], "y") - u.cursor.top);
      if (d < dist) { dist = d; best = k; }
    });
    if (best >= 0) spec.onPick(best, at[best].index[j]);
  });
  const onResize = () => u.setSize({ width: width(), height: 300 });
  window.addEventListener("resize", onResize);
  return {
    u,
    // The drawn series: label and, per point in the curve's order, its marker.
    series: () => curves.map((c, k) => ({ label: u.series[k + 1].label, points: at[k].ys.filter((y) => y !== null).length,
      filled: c.points.filter((p) => p.filled && val(p.y) !== null).length,
      open: c.points.filter((p) => !p.filled && val(p.y) !== null).length })),
    // Page coordinates of point i of curve k (null when it has no value).
    position(k, i) {
      const j = xs.indexOf(curves[k].points[i].x), y = at[k].ys[j];
      if (y === null) return null;
      const rect = u.over.getBoundingClientRect();
      return { x: rect.left + u.valToPos(xs[j], "x"), y: rect.top + u.valToPos(y, "y") };
    },
    destroy() { window.removeEventListener("resize", onResize); u.destroy(); },
  };
};
})(window.SS);
