// stepsynth report: the climb, drawn by hand on a <canvas>, to scale, from the
// simulation's own trajectory (rear axle world x, z and pitch theta; slider
// deflection delta) and the scenario's geometry (docs/model.md conventions:
// body frame at the rear axle, x_b towards the front axle, z_b up, theta
// positive nose-up; slider at b_x = b_x0 - delta, height b_y; riser at world
// x = L + r + gap, step height H).
(function (SS) {
"use strict";

const num = (v) => (typeof v === "number" && isFinite(v) ? v : NaN);

// One result's trajectory and geometry, with interpolation in time.
class Track {
  constructor(result) {
    this.result = result;
    const tr = result.trajectory;
    const sc = result.scenario;
    this.t = tr.t.map(num);
    this.n = this.t.length;
    this.cols = tr;
    const rb = sc.robot, sl = sc.slider;
    this.L = rb.wheelbase;
    this.r = rb.wheel_radius;
    this.h = rb.height;
    this.ax = rb.cog[0];
    this.ay = rb.cog[1];
    this.M = rb.mass;
    this.m = sl.mass;
    this.bx0 = sl.rest;
    this.by = sl.height;
    this.railMin = sl.rail[0];
    this.railMax = sl.rail[1];
    // The rail's inclination phi (docs/model.md section 11; older results have none):
    // rail positions are measured along it from the rest point (bx0, by).
    const phi = isFinite(num(sl.inclination)) ? num(sl.inclination) : 0;
    this.railCos = Math.cos(phi);
    this.railSin = Math.sin(phi);
    this.locked = !!sl.locked;
    this.drive = rb.drive;
    this.H = sc.step.height;
    this.xs = this.L + this.r + sc.step.gap;
    this.events = result.events || [];
    this.tEnd = this.n ? this.t[this.n - 1] : 0;
    if (typeof result.end_time === "number") this.tEnd = Math.max(this.tEnd, result.end_time);
    this.maxLoad = 1e-9;
    for (const k of ["rear_load", "front_load", "traction"]) {
      for (const v of tr[k] || []) if (isFinite(num(v))) this.maxLoad = Math.max(this.maxLoad, Math.abs(v));
    }
    this.bbox = this.computeBBox();
  }

  // Last sample index with t[i] <= T (0 if T is before the first).
  index(T) {
    let lo = 0, hi = this.n - 1;
    if (this.n === 0 || T <= this.t[0]) return 0;
    if (T >= this.t[hi]) return hi;
    while (hi - lo > 1) {
      const mid = (lo + hi) >> 1;
      if (this.t[mid] <= T) lo = mid; else hi = mid;
    }
    return lo;
  }

  state(T) {
    const i = this.index(T);
    const j = Math.min(i + 1, this.n - 1);
    const t0 = this.t[i], t1 = this.t[j];
    const w = t1 > t0 ? Math.min(1, Math.max(0, (T - t0) / (t1 - t0))) : 0;
    const c = this.cols;
    const lerp = (k) => {
      const a = num(c[k][i]), b = num(c[k][j]);
      return isFinite(b) && isFinite(a) ? a + (b - a) * w : a;
    };
    const s = { T, i, phase: c.phase ? c.phase[i] : "" };
    for (const k of ["x", "z", "theta", "delta", "speed", "accel", "rear_load", "front_load", "traction",
                     "friction_required", "front_clearance", "rear_clearance"]) {
      s[k] = c[k] ? lerp(k) : NaN;
    }
    return s;
  }

  // Body frame -> world.
  world(s, bx, bz) {
    const c = Math.cos(s.theta), sn = Math.sin(s.theta);
    return [s.x + bx * c - bz * sn, s.z + bx * sn + bz * c];
  }

  // Rail position of the slider, b_x = b_x0 - delta (along the rail).
  sliderX(s) {
    return this.bx0 - (isFinite(s.delta) ? s.delta : 0);
  }

  // Body-frame point at rail position u, offset v across the rail (toward its upper side).
  railPoint(u, v = 0) {
    const d = u - this.bx0;
    return [this.bx0 + d * this.railCos - v * this.railSin, this.by + d * this.railSin + v * this.railCos];
  }

  // System centre of gravity (base + slider) in the body frame.
  cogBody(s) {
    const [bx, bz] = this.railPoint(this.sliderX(s));
    const mt = this.M + this.m;
    return [(this.M * this.ax + this.m * bx) / mt, (this.M * this.ay + this.m * bz) / mt];
  }

  // The world box that holds the whole run (robot at every sample and the step corner).
  computeBBox() {
    let x0 = Math.min(0, this.xs) - this.r, x1 = this.xs + this.r, z0 = 0, z1 = this.H;
    const pts = [[0, 0], [this.L, 0], [0, this.h], [this.L, this.h], this.railPoint(this.railMin), this.railPoint(this.railMax)];
    const step = Math.max(1, Math.floor(this.n / 400));
    for (let i = 0; i < this.n; i += step) {
      const s = { x: num(this.cols.x[i]), z: num(this.cols.z[i]), theta: num(this.cols.theta[i]) };
      if (!isFinite(s.x) || !isFinite(s.z) || !isFinite(s.theta)) continue;
      for (const [bx, bz] of pts) {
        const [X, Z] = this.world(s, bx, bz);
        x0 = Math.min(x0, X - this.r); x1 = Math.max(x1, X + this.r);
        z0 = Math.min(z0, Z - this.r); z1 = Math.max(z1, Z + this.r);
      }
    }
    return { x0, x1, z0, z1 };
  }

  // Body-frame extent of the robot itself (for the riding view).
  span() {
    const xa = Math.min(-this.r, this.railPoint(this.railMin)[0]), xb = Math.max(this.L + this.r, this.railPoint(this.railMax)[0]);
    return xb - xa;
  }
}

// One canvas showing one track, either fixed on the step or riding with the robot.
class ClimbView {
  constructor(canvas, track, opts) {
    this.canvas = canvas;
    this.track = track;
    this.view = (opts && opts.view) || "step";
    this.arrows = !!(opts && opts.arrows);
    this.label = (opts && opts.label) || "";
    this.color = (opts && opts.color) || "#1f77b4";
    this.lastT = 0;
  }

  // World -> canvas pixel transform for this view at state s.
  frame(s, W, Hpx) {
    const tk = this.track, b = tk.bbox;
    const pad = 0.04 * Math.max(b.x1 - b.x0, b.z1 - b.z0);
    const zr = b.z1 - b.z0 + 2 * pad;
    let scale, cx, cz;
    if (this.view === "robot") {
      const wm = 1.9 * tk.span();
      scale = Math.min(W / wm, Hpx / zr);
      const mid = isFinite(s.x) ? tk.world(s, tk.L / 2, 0)[0] : (b.x0 + b.x1) / 2;
      cx = mid;
    } else {
      scale = Math.min(W / (b.x1 - b.x0 + 2 * pad), Hpx / zr);
      cx = (b.x0 + b.x1) / 2;
    }
    cz = (b.z0 + b.z1) / 2;
    const ox = W / 2 - cx * scale, oy = Hpx / 2 + cz * scale;
    return { scale, P: (X, Z) => [ox + X * scale, oy - Z * scale] };
  }

  draw(T) {
    this.lastT = T;
    const cv = this.canvas;
    const dpr = window.devicePixelRatio || 1;
    const W = cv.clientWidth || 600, Hpx = cv.clientHeight || 300;
    if (cv.width !== Math.round(W * dpr) || cv.height !== Math.round(Hpx * dpr)) {
      cv.width = Math.round(W * dpr);
      cv.height = Math.round(Hpx * dpr);
    }
    const ctx = cv.getContext("2d");
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    ctx.clearRect(0, 0, W, Hpx);
    ctx.fillStyle = "#fbfcfe";
    ctx.fillRect(0, 0, W, Hpx);
    const tk = this.track;
    if (tk.n === 0) return;
    const s = tk.state(T);
    const { scale, P } = this.frame(s, W, Hpx);
    this.drawStep(ctx, P, W, Hpx);
    if (this.view === "step") this.drawTrail(ctx, P, T);
    if (isFinite(s.x) && isFinite(s.z) && isFinite(s.theta)) this.drawRobot(ctx, P, scale, s);
    this.drawScaleBar(ctx, scale, Hpx);
    this.drawText(ctx, s, W);
  }

  drawStep(ctx, P, W, Hpx) {
    const tk = this.track;
    const far = 1e3;
    ctx.beginPath();
    let p = P(-far, 0); ctx.moveTo(p[0], p[1]);
    p = P(tk.xs, 0); ctx.lineTo(p[0], p[1]);
    p = P(tk.xs, tk.H); ctx.lineTo(p[0], p[1]);
    p = P(far, tk.H); ctx.lineTo(p[0], p[1]);
    ctx.lineTo(W + 10, Hpx + 10);
    ctx.lineTo(-10, Hpx + 10);
    ctx.closePath();
    ctx.fillStyle = "#d9d4cb";
    ctx.fill();
    ctx.strokeStyle = "#6b6256";
    ctx.lineWidth = 1.5;
    ctx.beginPath();
    p = P(-far, 0); ctx.moveTo(p[0], p[1]);
    p = P(tk.xs, 0); ctx.lineTo(p[0], p[1]);
    p = P(tk.xs, tk.H); ctx.lineTo(p[0], p[1]);
    p = P(far, tk.H); ctx.lineTo(p[0], p[1]);
    ctx.stroke();
    p = P(tk.xs, tk.H);
    ctx.fillStyle = "#6b6256";
    ctx.beginPath(); ctx.arc(p[0], p[1], 2.5, 0, 2 * Math.PI); ctx.fill();
  }

  drawTrail(ctx, P, T) {
    const tk = this.track, c = tk.cols;
    const last = tk.index(T);
    ctx.beginPath();
    let pen = false;
    for (let i = 0; i <= last; i++) {
      const s = { x: num(c.x[i]), z: num(c.z[i]), theta: num(c.theta[i]), delta: num(c.delta[i]) };
      if (!isFinite(s.x) || !isFinite(s.z) || !isFinite(s.theta)) { pen = false; continue; }
      const g = tk.cogBody(s);
      const [X, Z] = tk.world(s, g[0], g[1]);
      const p = P(X, Z);
      if (pen) ctx.lineTo(p[0], p[1]); else ctx.moveTo(p[0], p[1]);
      pen = true;
    }
    ctx.strokeStyle = "rgba(0,0,0,0.25)";
    ctx.lineWidth = 1;
    ctx.setLineDash([3, 3]);
    ctx.stroke();
    ctx.setLineDash([]);
  }

  drawRobot(ctx, P, scale, s) {
    const tk = this.track;
    const B = (bx, bz) => P(...tk.world(s, bx, bz));
    const path = (pts, close) => {
      ctx.beginPath();
      pts.forEach((q, k) => (k ? ctx.lineTo(q[0], q[1]) : ctx.moveTo(q[0], q[1])));
      if (close) ctx.closePath();
    };
    // Body box L x h above the axle line, and struts up to the rail.
    path([B(0, 0), B(tk.L, 0), B(tk.L, tk.h), B(0, tk.h)], true);
    ctx.fillStyle = "rgba(120,140,170,0.55)";
    ctx.fill();
    ctx.strokeStyle = "#34495e";
    ctx.lineWidth = 1.5;
    ctx.stroke();
    if (Math.abs(tk.by - tk.h) > 1e-6) {
      const from = tk.by > tk.h ? tk.h : 0;
      ctx.strokeStyle = "#7f8c8d";
      ctx.lineWidth = 2;
      for (const u of [Math.max(tk.railMin, 0), Math.min(tk.railMax, tk.L)]) {
        const [bx, bz] = tk.railPoint(u);
        path([B(bx, from), B(bx, bz)]);
        ctx.stroke();
      }
    }
    // Rail with its end stops.
    ctx.strokeStyle = "#2c3e50";
    ctx.lineWidth = 2;
    // R: a point on the rail (position u along it, offset v across it) on the canvas.
    const R = (u, v = 0) => B(...tk.railPoint(u, v));
    path([R(tk.railMin), R(tk.railMax)]);
    ctx.stroke();
    const side = Math.max(0.45 * tk.r, 6 / scale);
    for (const u of [tk.railMin, tk.railMax]) {
      path([R(u, -side * 0.6), R(u, side * 0.6)]);
      ctx.stroke();
    }
    // Spring from the rear stop to the slider, then the slider block.
    const sx = tk.sliderX(s);
    const a = tk.railMin, b = sx - side / 2;
    const coils = 12;
    const pts = [R(a)];
    for (let k = 1; k < 2 * coils; k++) {
      const u = a + ((b - a) * k) / (2 * coils);
      pts.push(R(u, (k % 2 ? 1 : -1) * side * 0.35));
    }
    pts.push(R(b));
    path(pts);
    ctx.strokeStyle = "#16a085";
    ctx.lineWidth = 1.3;
    ctx.stroke();
    path([R(sx - side / 2, -side / 2), R(sx + side / 2, -side / 2), R(sx + side / 2, side / 2),
          R(sx - side / 2, side / 2)], true);
    const atStop = /STOP/.test(s.phase || "");
    ctx.fillStyle = atStop ? "#c0392b" : "#e67e22";
    ctx.fill();
    ctx.strokeStyle = "#7e3c06";
    ctx.lineWidth = 1;
    ctx.stroke();
    // Wheels, with a spoke that turns as they roll.
    const phi = -(s.x - num(tk.cols.x[0])) / tk.r;
    for (const ax of [0, tk.L]) {
      const [cx, cz] = tk.world(s, ax, 0);
      const p = P(cx, cz);
      ctx.beginPath();
      ctx.arc(p[0], p[1], tk.r * scale, 0, 2 * Math.PI);
      ctx.fillStyle = "rgba(40,40,40,0.85)";
      ctx.fill();
      ctx.strokeStyle = "#111";
      ctx.stroke();
      ctx.strokeStyle = "#bbb";
      ctx.lineWidth = 1.5;
      for (const off of [0, Math.PI / 2]) {
        const ang = phi + off;
        const q1 = P(cx + Math.cos(ang) * tk.r * 0.85, cz + Math.sin(ang) * tk.r * 0.85);
        const q2 = P(cx - Math.cos(ang) * tk.r * 0.85, cz - Math.sin(ang) * tk.r * 0.85);
        path([q1, q2]);
        ctx.stroke();
      }
      ctx.fillStyle = "#eee";
      ctx.beginPath(); ctx.arc(p[0], p[1], 2, 0, 2 * Math.PI); ctx.fill();
    }
    // System centre of gravity, with a plumb line to the ground.
    const g = tk.cogBody(s);
    const [GX, GZ] = tk.world(s, g[0], g[1]);
    const gp = P(GX, GZ);
    const ground = GX >= tk.xs ? tk.H : 0;
    ctx.strokeStyle = "rgba(0,0,0,0.45)";
    ctx.setLineDash([4, 3]);
    ctx.lineWidth = 1;
    path([gp, P(GX, ground)]);
    ctx.stroke();
    ctx.setLineDash([]);
    const rc = 6;
    for (let k = 0; k < 4; k++) {
      ctx.beginPath();
      ctx.moveTo(gp[0], gp[1]);
      ctx.arc(gp[0], gp[1], rc, (k * Math.PI) / 2, ((k + 1) * Math.PI) / 2);
      ctx.closePath();
      ctx.fillStyle = k % 2 ? "#fff" : "#000";
      ctx.fill();
    }
    ctx.beginPath(); ctx.arc(gp[0], gp[1], rc, 0, 2 * Math.PI); ctx.strokeStyle = "#000"; ctx.stroke();
    if (this.arrows) this.drawArrows(ctx, P, s);
  }

  // Where a wheel at axle (cx, cz) touches: the corner if it rests on it, else below it.
  contact(cx, cz) {
    const tk = this.track;
    const d = Math.hypot(cx - tk.xs, cz - tk.H);
    if (cx < tk.xs && cz > tk.H && Math.abs(d - tk.r) < 0.002) return { p: [tk.xs, tk.H], n: [(cx - tk.xs) / d, (cz - tk.H) / d] };
    return { p: [cx, cz - tk.r], n: [0, 1] };
  }

  drawArrows(ctx, P, s) {
    const tk = this.track;
    const len = (0.6 * tk.L) / tk.maxLoad;  // m of arrow per N
    // An arrow of (dx, dz) metres; "at" is where its head (pushing) or tail (pulling) sits.
    const arrow = (at, dx, dz, color, headAtPoint) => {
      if (!isFinite(dx) || !isFinite(dz) || Math.hypot(dx, dz) < 1e-6) return;
      const from = headAtPoint ? [at[0] - dx, at[1] - dz] : at;
      const p0 = P(from[0], from[1]), p1 = P(from[0] + dx, from[1] + dz);
      ctx.strokeStyle = color; ctx.fillStyle = color; ctx.lineWidth = 2.5;
      ctx.beginPath(); ctx.moveTo(p0[0], p0[1]); ctx.lineTo(p1[0], p1[1]); ctx.stroke();
      const ang = Math.atan2(p1[1] - p0[1], p1[0] - p0[0]);
      ctx.beginPath();
      ctx.moveTo(p1[0], p1[1]);
      ctx.lineTo(p1[0] - 9 * Math.cos(ang - 0.4), p1[1] - 9 * Math.sin(ang - 0.4));
      ctx.lineTo(p1[0] - 9 * Math.cos(ang + 0.4), p1[1] - 9 * Math.sin(ang + 0.4));
      ctx.closePath(); ctx.fill();
    };
    const rear = tk.world(s, 0, 0), front = tk.world(s, tk.L, 0);
    const cr = this.contact(rear[0], rear[1]), cf = this.contact(front[0], front[1]);
    const lr = isFinite(s.rear_load) ? s.rear_load : 0, lf = isFinite(s.front_load) ? s.front_load : 0;
    arrow(cr.p, cr.n[0] * lr * len, cr.n[1] * lr * len, "#1565c0", true);
    arrow(cf.p, cf.n[0] * lf * len, cf.n[1] * lf * len, "#1565c0", true);
    // Traction on the driven wheels (split by load for all-wheel drive).
    const tr = isFinite(s.traction) ? s.traction : 0;
    let shareR = tk.drive === "front" ? 0 : tk.drive === "all" ? (lr + lf > 0 ? lr / (lr + lf) : 0.5) : 1;
    arrow(cr.p, tr * shareR * len, 0, "#c62828", false);
    arrow(cf.p, tr * (1 - shareR) * len, 0, "#c62828", false);
  }

  drawScaleBar(ctx, scale, Hpx) {
    const choices = [0.01, 0.02, 0.05, 0.1, 0.2, 0.5, 1, 2];
    let m = choices[0];
    for (const c of choices) if (c * scale <= 120) m = c;
    const x = 12, y = Hpx - 12, w = m * scale;
    ctx.strokeStyle = "#222"; ctx.lineWidth = 2;
    ctx.beginPath(); ctx.moveTo(x, y); ctx.lineTo(x + w, y);
    ctx.moveTo(x, y - 4); ctx.lineTo(x, y + 1); ctx.moveTo(x + w, y - 4); ctx.lineTo(x + w, y + 1);
    ctx.stroke();
    ctx.fillStyle = "#222"; ctx.font = "11px sans-serif";
    ctx.fillText(m >= 1 ? m + " m" : Math.round(m * 100) + " cm", x + w + 6, y + 3);
  }

  drawText(ctx, s, W) {
    ctx.font = "12px sans-serif";
    ctx.fillStyle = this.color;
    const head = (this.label ? this.label + " \u00b7 " : "") + (this.view === "robot" ? "riding with the robot" : "fixed on the step");
    ctx.fillText(head, 10, 16);
    ctx.fillStyle = "#222";
    ctx.fillText(`t = ${s.T.toFixed(3)} s   ${s.phase || ""}`, 10, 32);
    const th = isFinite(s.theta) ? ((s.theta * 180) / Math.PI).toFixed(1) : "n/a";
    const de = isFinite(s.delta) ? (s.delta * 1000).toFixed(1) : "n/a";
    ctx.fillText(`\u03b8 = ${th} deg   \u03b4 = ${de} mm`, 10, 48);
    if (this.arrows) {
      ctx.fillStyle = "#1565c0"; ctx.fillText("→ wheel loads", 10, 64);
      ctx.fillStyle = "#c62828"; ctx.fillText("→ traction", 100, 64);
    }
    const recent = this.track.events.filter((e) => typeof e.t === "number" && e.t <= s.T && s.T - e.t < 0.08);
    if (recent.length) {
      ctx.fillStyle = "#8e1b10";
      ctx.textAlign = "right";
      ctx.fillText(recent[recent.length - 1].kind, W - 10, 16);
      ctx.textAlign = "left";
    }
  }
}

SS.Track = Track;
SS.ClimbView = ClimbView;
})(window.SS);
