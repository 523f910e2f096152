// stepsynth report: the page for each payload kind (schema in
// report/report_html.hpp): simulate, compare, sweep, optimise. Exposes
// window.stepsynthReport, a small API the browser test (tests/browser/) and
// curious users can drive: time(), play(), pause(), seek(t), plots(), ...
(function (SS) {
"use strict";

const el = SS.el;
const API = (window.stepsynthReport = { ready: false, errors: [] });

function requirementsOf(result, payload) {
  return Object.assign({}, payload.requirements || {}, result.requirements || {});
}

function outcomeBadge(result) {
  const ok = result.outcome === "climbed";
  return el("span", { class: "ss-badge " + (ok ? "ss-good" : "ss-bad"), "data-outcome": result.outcome, text: result.outcome });
}

// The margins table of one result, each margin green (>= requirement) or red.
function marginsTable(result, req) {
  const t = el("table", { class: "ss-table ss-margins" });
  t.appendChild(el("tr", {}, el("th", { text: "margin" }), el("th", { text: "value" }), el("th", { text: "required" }), el("th", { text: "" })));
  for (const [key, label, scale, unit] of SS.MARGINS) {
    const v = result.margins ? result.margins[key] : null;
    const need = typeof req[key] === "number" ? req[key] : 0;
    const known = typeof v === "number" && isFinite(v);
    const ok = known && v >= need;
    const u = unit ? " " + unit : "";
    const row = el("tr", { class: known ? (ok ? "ss-good" : "ss-bad") : "ss-unknown", "data-margin": key, "data-ok": String(ok) },
      el("td", { text: label }),
      el("td", { class: "ss-num", text: known ? SS.fmt(v * scale, 4) + u : "n/a" }),
      el("td", { class: "ss-num", text: "\u2265 " + SS.fmt(need * scale, 4) + u }),
      el("td", { text: known ? (ok ? "OK" : "VIOLATED") : "n/a" }));
    t.appendChild(row);
  }
  return t;
}

// MuJoCo's second opinion of a rigid climb (simulate's and compare's
// "mujoco_check", problems/confirmation.hpp): its outcome and climb margin,
// confirmed or not; null when the result holds none.
function mujocoOpinion(result) {
  const m = result.mujoco_check;
  if (!m || typeof m !== "object" || !m.outcome) return null;
  const margin = m.margins && typeof m.margins.climb_margin === "number" ? `, climb margin ${SS.fmt(m.margins.climb_margin * 1000, 4)} mm` : "";
  return el("p", { class: "ss-opinion " + (m.confirmed ? "ss-good" : "ss-bad"), "data-confirmed": String(!!m.confirmed),
    text: `second opinion ${m.engine || "MuJoCo"}: ${m.outcome}${margin} \u2192 ${m.confirmed ? "confirmed" : "NOT confirmed"}` });
}

// What the design table leaves out: the other model family's keys (thesis.*
// for a rigid run: the rigid model never reads them) and keys without a
// value in every design (null: not set, not used).
function shownKey(key, results) {
  const rigid = results.every((r) => !r.scenario || !r.scenario.simulation || r.scenario.simulation.model !== "thesis");
  if (rigid && key.startsWith("thesis.")) return false;
  return true;
}

function summaryCard(result, k, payload, color) {
  const card = el("div", { class: "ss-card" });
  const label = SS.resultLabel(result, k);
  card.appendChild(el("h3", { style: color ? "color:" + color : null }, label + " ", outcomeBadge(result)));
  if (result.message) card.appendChild(el("p", { class: "ss-message", text: result.message }));
  const p = result.peaks || {};
  const deg = (v) => (typeof v === "number" ? SS.fmt((v * 180) / Math.PI, 4) + " deg" : "n/a");
  const mm = (v) => (typeof v === "number" ? SS.fmt(v * 1000, 4) + " mm" : "n/a");
  card.appendChild(el("p", { class: "ss-peaks" },
    `end ${SS.fmt(result.end_time, 4)} s \u00b7 \u03b8 ${deg(p.theta_min)} .. ${deg(p.theta_max)} \u00b7 ` +
    `\u03b4 ${mm(p.delta_min)} .. ${mm(p.delta_max)} \u00b7 peak \u03bc ${SS.fmt(p.friction_required_max, 3)} \u00b7 ` +
    `${(result.events || []).length} events`));
  const mj = mujocoOpinion(result);
  if (mj) card.appendChild(mj);
  card.appendChild(marginsTable(result, requirementsOf(result, payload)));
  if (result.report_samples) {
    card.appendChild(el("p", { class: "ss-note", text: `trajectory thinned for the report: ${result.report_samples.embedded} of ${result.report_samples.original} samples (events exact)` }));
  }
  return card;
}

// The design table: every scenario parameter with its unit; several results side by side.
function designTable(results, moved) {
  const rowsPer = results.map((r) => new Map(SS.flattenScenario(r.scenario)));
  const keys = [];
  for (const m of rowsPer) for (const k of m.keys()) if (!keys.includes(k)) keys.push(k);
  const t = el("table", { class: "ss-table ss-design" });
  const head = el("tr", {}, el("th", { text: "parameter" }), el("th", { text: "unit (SI)" }));
  results.forEach((r, k) => head.appendChild(el("th", { text: results.length > 1 ? SS.resultLabel(r, k) : "value" })));
  if (results.length === 1) head.appendChild(el("th", { text: "reads" }));
  t.appendChild(head);
  let hidden = 0;
  for (const key of keys) {
    const unit = key in SS.SCENARIO_UNITS ? SS.SCENARIO_UNITS[key] : "?";
    const vals = rowsPer.map((m) => m.get(key));
    if (!shownKey(key, results) || vals.every((v) => v === null || v === undefined)) { hidden += 1; continue; }
    const differs = vals.some((v) => JSON.stringify(v) !== JSON.stringify(vals[0]));
    const isMoved = moved && moved.has(key);
    const row = el("tr", { class: (differs ? "ss-differs " : "") + (isMoved ? "ss-moved" : ""), "data-key": key },
      el("td", { text: key + (isMoved ? "  (moved)" : "") }), el("td", { text: unit }));
    vals.forEach((v) => row.appendChild(el("td", { class: "ss-num", text: v === undefined ? "" : SS.fmt(v, 6) })));
    if (results.length === 1) row.appendChild(el("td", { class: "ss-num ss-dim", text: SS.display(vals[0], unit) }));
    t.appendChild(row);
  }
  const note = hidden ? ` (${hidden} not shown: the other model's keys and unset ones)` : "";
  return el("details", { class: "ss-details ss-design-details" }, el("summary", { text: `design: every parameter, SI units${note}` }), t);
}

// One design's events: time, kind, the trigger's phases and cause (its
// `detail`, e.g. "approach -> accelerate (range_below)"), the contact phases
// before and after, the energy lost; a click seeks the animation.
function eventRows(r, seek) {
  const t = el("table", { class: "ss-table ss-events" });
  t.appendChild(el("tr", {}, el("th", { text: "t, s" }), el("th", { text: "event" }), el("th", { text: "drive phase (trigger)" }),
    el("th", { text: "phase before \u2192 after" }), el("th", { text: "energy lost, J" })));
  for (const e of r.events || []) {
    t.appendChild(el("tr", { class: "ss-clickable" + (e.detail ? " ss-trigger" : ""), onclick: () => seek(e.t) },
      el("td", { class: "ss-num", text: SS.fmt(e.t, 6) }), el("td", { text: e.kind }), el("td", { text: e.detail || "" }),
      el("td", { text: `${e.from} \u2192 ${e.to}` }), el("td", { class: "ss-num", text: SS.fmt(e.energy_loss, 4) })));
  }
  return t;
}

// The event lists, one per design side by side (a compare payload).
function eventsTable(results, seek) {
  const count = results.reduce((n, r) => n + (r.events || []).length, 0);
  const box = el("div", { class: "ss-events-side" });
  results.forEach((r, k) => box.appendChild(el("div", { class: "ss-events-col", "data-design": String(k) },
    ...(results.length > 1 ? [el("h3", { text: `${SS.resultLabel(r, k)} (${(r.events || []).length})`, style: "color:" + SS.COLORS[k % SS.COLORS.length] })] : []),
    eventRows(r, seek))));
  return el("details", { class: "ss-details" }, el("summary", { text: `events (${count}; click one to go there)` }), box);
}

function phaseLegend(results) {
  const seen = new Set();
  results.forEach((r) => (r.trajectory.phase || []).forEach((p) => seen.add(SS.phaseBase(p))));
  const box = el("div", { class: "ss-legend" }, el("span", { text: "phases: " }));
  for (const p of seen) box.appendChild(el("span", { class: "ss-swatch", style: "background:" + SS.phaseColor(p) }, p));
  box.appendChild(el("span", { class: "ss-swatch ss-event-swatch" }, "event"));
  box.appendChild(el("span", { class: "ss-swatch ss-cursor-swatch" }, "animation time"));
  return box;
}

// A climb: summaries, design table, animation with its controls, plots; one clock.
class Climb {
  constructor(container, results, payload, opts) {
    this.results = results;
    this.tracks = results.map((r) => new SS.Track(r));
    this.T = 0;
    this.speed = 0.25;
    this.playing = false;
    this.tEnd = Math.max(...this.tracks.map((t) => t.tEnd), 1e-6);
    this.root = el("section", { class: "ss-climb" });
    container.appendChild(this.root);
    const compare = results.length > 1;

    // The climb first: verdict and margins (with MuJoCo's opinion), the
    // animation and the plots; then what the optimiser moved, every parameter
    // (collapsed) and the events.
    const cards = el("div", { class: "ss-cards" });
    results.forEach((r, k) => cards.appendChild(summaryCard(r, k, payload, compare ? SS.COLORS[k % SS.COLORS.length] : null)));
    this.root.appendChild(cards);

    // Controls.
    this.playBtn = el("button", { id: "ss-play", class: "ss-btn", onclick: () => (this.playing ? this.pause() : this.play()) }, "\u25b6 play");
    const speedSel = el("select", { id: "ss-speed", onchange: (e) => (this.speed = Number(e.target.value)) });
    for (const s of [0.05, 0.1, 0.25, 0.5, 1, 2]) speedSel.appendChild(el("option", { value: String(s), text: s + "\u00d7" }));
    speedSel.value = String(this.speed);
    this.scrub = el("input", { id: "ss-scrubber", type: "range", min: "0", max: String(this.tEnd), step: "any", value: "0",
      oninput: (e) => { this.pause(); this.seek(Number(e.target.value)); } });
    this.timeLabel = el("span", { id: "ss-time", class: "ss-num" });
    const viewSel = el("select", { id: "ss-view", onchange: (e) => this.setView(e.target.value) });
    for (const [v, text] of [["both", "both views"], ["step", "fixed on the step"], ["robot", "riding with the robot"]]) {
      viewSel.appendChild(el("option", { value: v, text }));
    }
    this.viewMode = compare ? "step" : "both";
    viewSel.value = this.viewMode;
    const arrows = el("input", { id: "ss-arrows", type: "checkbox", onchange: (e) => { this.views.forEach((v) => (v.arrows = e.target.checked)); this.render(); } });
    this.root.appendChild(el("div", { class: "ss-controls" }, this.playBtn,
      el("label", {}, "speed ", speedSel), el("label", { class: "ss-scrub" }, "time ", this.scrub), this.timeLabel,
      el("label", {}, "view ", viewSel), el("label", {}, arrows, " load & traction arrows")));

    this.stage = el("div", { class: "ss-stage" });
    this.root.appendChild(this.stage);
    this.views = [];
    this.setView(this.viewMode, true);

    this.root.appendChild(phaseLegend(results));
    const plotBox = el("div", { class: "ss-plots" });
    this.root.appendChild(plotBox);
    this.plots = SS.makeTimePlots(plotBox, results, { onSeek: (t) => { this.pause(); this.seek(t); }, syncKey: "ss-" + Math.random() });
    if (opts.before) this.root.appendChild(opts.before);
    const drawings = results.filter((r) => typeof r.drawing === "string");
    if (drawings.length) {
      // report/design_drawing.hpp: SVG text the writer made (labels escaped), no script.
      const box = el("div", { class: "ss-drawings" });
      drawings.forEach((r) => { const d = el("div", { class: "ss-drawing" }); d.innerHTML = r.drawing; box.appendChild(d); });
      this.root.appendChild(el("details", { class: "ss-details ss-drawing-details", open: "" },
        el("summary", { text: "the design drawn to scale, with its dimensions" }), box));
    }
    this.root.appendChild(designTable(results, opts.moved));
    this.root.appendChild(eventsTable(results, (t) => { this.pause(); this.seek(t); }));

    this.raf = null;
    this.lastFrame = null;
    this.onResize = () => this.render();
    window.addEventListener("resize", this.onResize);
    this.seek(0);
  }

  setView(mode, initial) {
    this.viewMode = mode;
    const arrows = this.views.length ? this.views[0].arrows : false;
    this.stage.innerHTML = "";
    this.views = [];
    const compare = this.results.length > 1;
    const modes = mode === "both" ? ["step", "robot"] : [mode];
    this.stage.className = "ss-stage ss-cols-" + (compare ? this.results.length * modes.length : modes.length);
    this.tracks.forEach((tk, k) => {
      for (const m of modes) {
        const cv = el("canvas", { class: "ss-canvas", "data-view": m, "data-design": String(k) });
        this.stage.appendChild(cv);
        this.views.push(new SS.ClimbView(cv, tk, { view: m, arrows, label: compare ? SS.resultLabel(this.results[k], k) : "",
          color: compare ? SS.COLORS[k % SS.COLORS.length] : "#1f4e79" }));
      }
    });
    if (!initial) this.render();
  }

  render() {
    for (const v of this.views) v.draw(this.T);
    this.plots.setTime(this.T);
    this.scrub.value = String(this.T);
    this.timeLabel.textContent = `${this.T.toFixed(3)} / ${this.tEnd.toFixed(3)} s`;
  }

  seek(t) {
    this.T = Math.min(this.tEnd, Math.max(0, Number(t) || 0));
    this.render();
  }

  play() {
    if (this.T >= this.tEnd) this.T = 0;
    this.playing = true;
    this.playBtn.textContent = "\u275a\u275a pause";
    this.playBtn.setAttribute("data-playing", "true");
    this.lastFrame = null;
    const step = (now) => {
      if (!this.playing) return;
      if (this.lastFrame !== null) this.T += ((now - this.lastFrame) / 1000) * this.speed;
      this.lastFrame = now;
      if (this.T >= this.tEnd) { this.T = this.tEnd; this.render(); this.pause(); return; }
      this.render();
      this.raf = requestAnimationFrame(step);
    };
    this.raf = requestAnimationFrame(step);
  }

  pause() {
    this.playing = false;
    if (this.raf) cancelAnimationFrame(this.raf);
    this.raf = null;
    this.playBtn.textContent = "\u25b6 play";
    this.playBtn.setAttribute("data-playing", "false");
  }

  destroy() {
    this.pause();
    window.removeEventListener("resize", this.onResize);
    this.plots.destroy();
    this.root.remove();
  }
}

function header(app, payload, title, lines) {
  const h = el("header", { class: "ss-header" }, el("h1", { text: title }));
  for (const line of lines) h.appendChild(line);
  app.appendChild(h);
}

function variablesTable(design) {
  const t = el("table", { class: "ss-table ss-variables" });
  t.appendChild(el("tr", {}, ...["variable", "unit", "initial", "value", "lower", "upper", "moved"].map((x) => el("th", { text: x }))));
  const moved = new Set();
  for (const v of design.variables || []) {
    const m = typeof v.moved === "boolean" ? v.moved
      : Math.abs(v.value - v.initial) > 1e-9 * Math.max(1, Math.abs(v.initial));
    if (m) moved.add(v.name);
    const atBound = (typeof v.lower === "number" && Math.abs(v.value - v.lower) <= 1e-9 * Math.max(1, Math.abs(v.lower))) ||
                    (typeof v.upper === "number" && Math.abs(v.value - v.upper) <= 1e-9 * Math.max(1, Math.abs(v.upper)));
    t.appendChild(el("tr", { class: m ? "ss-moved" : "", "data-variable": v.name, "data-moved": String(m) },
      el("td", { text: v.name }), el("td", { text: v.unit || "" }), el("td", { class: "ss-num", text: SS.fmt(v.initial, 6) }),
      el("td", { class: "ss-num", text: SS.fmt(v.value, 6) + (atBound ? " (at bound)" : "") }),
      el("td", { class: "ss-num", text: SS.fmt(v.lower, 6) }), el("td", { class: "ss-num", text: SS.fmt(v.upper, 6) }),
      el("td", { text: m ? "moved" : "\u2014" })));
  }
  return { table: t, moved };
}

function constraintsTable(design) {
  const t = el("table", { class: "ss-table ss-constraints" });
  t.appendChild(el("tr", {}, ...["constraint", "value", "unit", "satisfied", "active"].map((x) => el("th", { text: x }))));
  for (const c of design.constraints || []) {
    const ok = typeof c.value === "number" && c.value >= 0;
    const active = typeof c.active === "boolean" ? c.active : typeof c.value === "number" && Math.abs(c.value) <= 1e-6;
    t.appendChild(el("tr", { class: (ok ? "ss-good" : "ss-bad") + (active ? " ss-active" : ""), "data-constraint": c.name, "data-active": String(active) },
      el("td", { text: c.name }), el("td", { class: "ss-num", text: SS.fmt(c.value, 5) }), el("td", { text: c.unit || "" }),
      el("td", { text: ok ? "yes" : "NO" }), el("td", { text: active ? "active" : "" })));
  }
  return t;
}

// The second engine's verdicts on the first samples (`robustness --mujoco N`,
// robust/engine_agreement.hpp): the rigid probability checked by MuJoCo.
function mujocoCheckLine(m, pct) {
  return el("p", { class: "ss-mujoco-check", "data-both-climbed": String(m.both_climbed), "data-samples": String(m.samples),
    text: `second opinion ${m.engine} on samples ${m.first_sample} to ${m.last_sample}: same verdict in ${m.agree} of ${m.samples}; ` +
      `climbed in both ${m.both_climbed}, rigid only ${m.rigid_only}, ${m.engine} only ${m.engine_only}, neither ${m.neither}` +
      (m.errors ? ` (${m.errors} could not be run)` : "") +
      ` \u00b7 P(climbed in both engines) = ${pct(m.both_probability)} (95 % Wilson interval ${pct(m.both_wilson95[0])} to ${pct(m.both_wilson95[1])})` });
}

// kind "robustness" (robust/summary.hpp): probability, outcomes, margins,
// sensitivity and the outcome map over two inputs (an HTML table heat map).
function robustnessView(app, p, meta) {
  const pct = (x) => (typeof x === "number" ? (100 * x).toFixed(1) + " %" : "\u2014");
  header(app, p, p.title || "robustness", [meta,
    el("p", { class: "ss-prob", "data-probability": String(p.probability),
      text: `P(climbed) = ${pct(p.probability)} (${p.climbed} of ${p.samples} samples; 95 % Wilson interval ${pct(p.wilson95[0])} to ${pct(p.wilson95[1])}), seed ${p.seed}` +
        (p.interrupted ? " \u00b7 INTERRUPTED" : "") }),
    ...(p.clear_climbs ? [el("p", { class: "ss-prob-clear", "data-climbed": String(p.clear_climbs.climbed),
      text: `P(climbed, ${p.clear_climbs.counting.rule}) = ${pct(p.clear_climbs.probability)} ` +
        `(${p.clear_climbs.climbed} of ${p.samples}; 95 % ${pct(p.clear_climbs.wilson95[0])} to ${pct(p.clear_climbs.wilson95[1])}): what optimise counts` })] : []),
    el("p", { text: `nominal design: ${p.nominal ? p.nominal.outcome : "?"}` }),
    ...(p.mujoco_check ? [mujocoCheckLine(p.mujoco_check, pct)] : [])]);
  const table = (head, rows, cls) => {
    const t = el("table", { class: "ss-table " + (cls || "") });
    t.appendChild(el("tr", {}, ...head.map((x) => el("th", { text: x }))));
    for (const r of rows) t.appendChild(el("tr", {}, ...r.map((x) => el("td", { class: typeof x === "number" ? "ss-num" : "", text: typeof x === "number" ? SS.fmt(x, 4) : String(x) }))));
    return t;
  };
  const cards = el("div", { class: "ss-cards" });
  cards.appendChild(el("div", { class: "ss-card" }, el("h3", { text: "outcomes" }),
    table(["outcome", "samples", "share"], Object.entries(p.outcomes).map(([k, v]) => [k, v, pct(v / p.samples)]), "ss-outcomes")));
  const q = ["min", "q05", "q25", "q50", "q75", "q95", "max"];
  cards.appendChild(el("div", { class: "ss-card", style: "overflow-x: auto" }, el("h3", { text: "margins (SI units: m, rad, 1)" }),
    table(["margin", ...q], Object.entries(p.margins || {}).map(([k, v]) => [k, ...q.map((x) => (typeof v[x] === "number" ? v[x] : "\u2014"))]))));
  cards.appendChild(el("div", { class: "ss-card" }, el("h3", { text: "sensitivity (Spearman rank correlation)" }),
    table(["input", "with climb_margin", "with climbed"], (p.sensitivity || []).map((e) => [e.parameter, e.spearman_climb_margin, e.spearman_climbed]), "ss-sensitivity")));
  cards.appendChild(el("div", { class: "ss-card" }, el("h3", { text: "worst samples (scenario TOML in the JSON)" }),
    table(["sample", "outcome", "climb_margin, m"], (p.worst || []).map((w) => [w.sample, w.outcome, typeof w.climb_margin === "number" ? w.climb_margin : "\u2014"]))));
  app.appendChild(cards);
  const m = p.map;
  if (!m) return;
  const box = el("div", { class: "ss-card ss-map", style: "overflow-x: auto" }, el("h3", { text: `P(climbed) over ${m.x} (rows) and ${m.y} (columns); empty cells blank` }));
  const t = el("table", { class: "ss-table ss-heat" });
  const mid = (e, i) => SS.fmt(0.5 * (e[i] + e[i + 1]), 4);
  t.appendChild(el("tr", {}, el("th", { text: `${m.x} \\ ${m.y}` }), ...m.y_edges.slice(0, -1).map((_, j) => el("th", { text: mid(m.y_edges, j) }))));
  m.samples.forEach((row, i) => {
    t.appendChild(el("tr", {}, el("th", { text: mid(m.x_edges, i) }), ...row.map((n, j) => {
      if (!n) return el("td", {});
      const f = m.climbed[i][j] / n;
      return el("td", { class: "ss-num", title: `${m.climbed[i][j]} of ${n} climbed`,
        style: `background: hsl(${Math.round(120 * f)}, 70%, 75%)`, text: (100 * f).toFixed(0) });
    })));
  });
  box.appendChild(t);
  app.appendChild(box);
}

// kind "crosscheck" (mujoco/crosscheck.hpp): stepsynth's verdict and
// MuJoCo's side by side, and MuJoCo's pitch and speed against time.
function crosscheckView(app, p, meta) {
  const r = Object.assign({ peaks: {}, margins: {}, events: {} }, p.rigid);
  const m = Object.assign({ peaks: {}, margins: {}, events: {} }, p.mujoco);
  const same = r.outcome === m.outcome;
  header(app, p, p.title || `${p.scenario_name || "scenario"}: stepsynth ${r.outcome}, MuJoCo ${m.outcome}`, [meta,
    el("p", { class: same ? "ss-good" : "ss-bad", "data-same-outcome": String(same),
      text: same ? "verdict: same outcome" : "verdict: DIFFERENT outcomes (docs/physics-crosscheck.md explains the known ones)" })]);
  const s = (x, unit, k) => (typeof x === "number" ? SS.fmt(x * (k || 1), 4) + (unit ? " " + unit : "") : "\u2014");
  const deg = 180 / Math.PI;
  const ev = (v, key) => s(v.events && v.events[key], "s");
  const rows = [
    ["outcome", r.outcome, m.outcome], ["message", r.message, m.message], ["end time", s(r.end_time, "s"), s(m.end_time, "s")],
    ["front lift-off", ev(r, "front_liftoff"), ev(m, "front_liftoff")], ["front on top", ev(r, "front_on_top"), ev(m, "front_on_top")],
    ["rear lift-off", ev(r, "rear_liftoff"), ev(m, "rear_liftoff")], ["rear on top", ev(r, "rear_on_top"), ev(m, "rear_on_top")],
    ["theta max", s(r.peaks.theta_max, "deg", deg), s(m.peaks.theta_max, "deg", deg)],
    ["  at", s(r.peaks.theta_max_time, "s"), s(m.peaks.theta_max_time, "s")],
    ["theta min", s(r.peaks.theta_min, "deg", deg), s(m.peaks.theta_min, "deg", deg)],
    ["  at", s(r.peaks.theta_min_time, "s"), s(m.peaks.theta_min_time, "s")],
    ["delta max", s(r.peaks.delta_max, "mm", 1000), s(m.peaks.delta_max, "mm", 1000)],
    ["climb margin", s(r.margins.climb_margin, "mm", 1000), s(m.margins.climb_margin, "mm", 1000)],
    ["front clearance", s(r.margins.front_clearance, "mm", 1000), s(m.margins.front_clearance, "mm", 1000)],
    ["rear clearance", s(r.margins.rear_clearance, "mm", 1000), s(m.margins.rear_clearance, "mm", 1000)],
    ["required friction", s(r.peaks.friction_required_max), s(m.peaks.friction_required_max)]];
  const t = el("table", { class: "ss-table ss-crosscheck" });
  t.appendChild(el("tr", {}, ...["", `stepsynth (${p.stepsynth_model || "rigid"})`, "MuJoCo"].map((x) => el("th", { text: x }))));
  for (const row of rows) t.appendChild(el("tr", { "data-row": row[0].trim() }, ...row.map((x) => el("td", { text: String(x) }))));
  const cards = el("div", { class: "ss-cards" });
  cards.appendChild(el("div", { class: "ss-card" }, el("h3", { text: "both verdicts" }), t));
  cards.appendChild(el("div", { class: "ss-card" }, el("h3", { text: "MuJoCo run" }),
    el("p", { text: `${m.steps} steps, ${s(m.wall_time, "s")} wall, warnings: ${m.warning_summary || "none"}` })));
  app.appendChild(cards);
  const tr = m.trajectory;
  if (!tr || !tr.t || !tr.t.length || typeof uPlot === "undefined") return;
  const box = el("div", { class: "ss-card ss-crosscheck-plot" }, el("h3", { text: "MuJoCo: pitch (deg) and speed (m/s) against time (s)" }));
  app.appendChild(box);
  new uPlot({ width: Math.min(900, app.clientWidth || 900), height: 260, scales: { x: { time: false }, y: {}, v: {} },
    series: [{}, { label: "theta, deg", stroke: "#1f77b4" }, { label: "speed, m/s", stroke: "#d62728", scale: "v" }],
    axes: [{}, {}, { scale: "v", side: 1 }] },
  [tr.t, tr.theta.map((x) => x * deg), tr.speed], box);
}

// kind "sensitivities" (`stepsynth sensitivities --json`, commands/sensitivity_run.hpp):
// per margin, the keys ranked by how far each moves it across its range
// (|d margin / d key| x range), with the derivative per unit beside it; the
// run's event sequence (the derivatives hold for this sequence only).
function sensitivitiesView(app, p, meta) {
  const keys = p.keys || [];
  const outputs = p.outputs || {};
  const margins = SS.MARGINS.map((m) => m[0]).filter((k) => outputs[k]);
  header(app, p, p.title || `${(p.scenario && p.scenario.name) || "scenario"}: sensitivities (${p.outcome})`, [meta,
    el("p", { class: "ss-sens-summary", "data-keys": String(keys.length),
      text: `${p.outcome}${p.message ? " (" + p.message + ")" : ""} \u00b7 derivatives by ${keys.length} keys, carried through ` +
        `${(p.event_sequence || []).length} events (exact trajectory sensitivities; valid for this event sequence only)` }),
    ...(p.warnings || []).map((w) => el("p", { class: "ss-bad ss-sens-warning", text: "warning: " + w }))]);
  const ranked = (o) => keys.map((k, i) => {
    const g = o.gradient ? o.gradient[k.key] : null;
    const d = typeof g === "number" ? g : null;
    return { key: k.key, unit: k.unit, range: k.range, value: k.value, per_unit: d, over_range: d === null ? null : d * k.range, index: i };
  }).sort((a, b) => (b.over_range === null ? -1 : Math.abs(b.over_range)) - (a.over_range === null ? -1 : Math.abs(a.over_range)));
  // The summary: which key moves each margin most.
  const top = el("table", { class: "ss-table ss-sens-top" });
  top.appendChild(el("tr", {}, ...["margin", "value", "moved most by (across its range)", "change over the range", "moved most per unit", "d/dkey"].map((x) => el("th", { text: x }))));
  for (const m of margins) {
    const o = outputs[m];
    const unit = o.unit || "";
    if (o.unknown) {
      top.appendChild(el("tr", { "data-margin": m, class: "ss-unknown" }, el("td", { text: m }),
        el("td", { class: "ss-num", text: typeof o.value === "number" ? SS.fmt(o.value, 5) + " " + unit : "\u2014" }),
        el("td", { colspan: "4", text: "no gradient: " + (o.note || "") })));
      continue;
    }
    const r = ranked(o);
    const perUnit = r.filter((x) => x.per_unit !== null).slice().sort((a, b) => Math.abs(b.per_unit) - Math.abs(a.per_unit))[0];
    const best = r[0];
    top.appendChild(el("tr", { "data-margin": m, "data-top-key": best ? best.key : "" },
      el("td", { text: m }), el("td", { class: "ss-num", text: SS.fmt(o.value, 5) + " " + unit }),
      el("td", { text: best ? best.key : "\u2014" }),
      el("td", { class: "ss-num", text: best && best.over_range !== null ? `${SS.fmt(best.over_range, 4)} ${unit} over ${SS.fmt(best.range, 4)} ${best.unit}` : "\u2014" }),
      el("td", { text: perUnit ? perUnit.key : "\u2014" }),
      el("td", { class: "ss-num", text: perUnit ? `${SS.fmt(perUnit.per_unit, 4)} ${unit}/${perUnit.unit}` : "\u2014" })));
  }
  app.appendChild(el("div", { class: "ss-card" }, el("h3", { text: "which key moves each margin most" }), top));
  // Every margin's full ranking.
  const cards = el("div", { class: "ss-cards" });
  for (const m of margins) {
    const o = outputs[m];
    if (o.unknown) continue;
    const unit = o.unit || "";
    const t = el("table", { class: "ss-table ss-sens-ranked", "data-margin": m });
    t.appendChild(el("tr", {}, ...["rank", "key", `d ${m} / d key`, "range", "change over the range"].map((x) => el("th", { text: x }))));
    ranked(o).forEach((x, i) => t.appendChild(el("tr", { "data-key": x.key },
      el("td", { class: "ss-num", text: String(i + 1) }), el("td", { text: x.key }),
      el("td", { class: "ss-num", text: x.per_unit === null ? "\u2014" : `${SS.fmt(x.per_unit, 4)} ${unit}/${x.unit}` }),
      el("td", { class: "ss-num", text: `${SS.fmt(x.range, 4)} ${x.unit}` }),
      el("td", { class: "ss-num", text: x.over_range === null ? "\u2014" : `${SS.fmt(x.over_range, 4)} ${unit}` }))));
    cards.appendChild(el("div", { class: "ss-card", style: "overflow-x: auto" }, el("h3", { text: `${m} = ${SS.fmt(o.value, 5)} ${unit}` }), t));
  }
  app.appendChild(cards);
  const seq = el("table", { class: "ss-table ss-sens-events" });
  seq.appendChild(el("tr", {}, ...["#", "event", "t, s"].map((x) => el("th", { text: x }))));
  for (const e of p.event_sequence || []) seq.appendChild(el("tr", {}, el("td", { class: "ss-num", text: String(e.index) }),
    el("td", { text: e.name }), el("td", { class: "ss-num", text: SS.fmt(e.t, 6) })));
  app.appendChild(el("div", { class: "ss-card" }, el("h3", { text: "the event sequence the derivatives hold for" }), seq));
  API.sensitivities = () => margins.map((m) => ({ margin: m, top: outputs[m].unknown ? null : ranked(outputs[m])[0].key }));
}

// kind "reliability" (`stepsynth robustness --form --json`, commands/reliability_run.hpp):
// beta and FORM's failure probability (and Monte Carlo's beside it when it
// ran), the design point by importance (alpha^2), and the checks across it
// that say whether FORM's linearisation holds there.
function reliabilityView(app, p, meta) {
  const num = (x, d) => (typeof x === "number" && isFinite(x) ? SS.fmt(x, d) : "\u2014");
  const mc = p.monte_carlo || null;
  const lines = [meta,
    el("p", { class: "ss-rel-summary", "data-beta": String(p.beta), "data-pf": String(p.failure_probability),
      text: `${p.method || "FORM"} \u00b7 failure: not counted by the rule ${(p.counting && p.counting.rule) || ""} \u00b7 ` +
        `beta ${num(p.beta, 4)}, P_f(FORM) ${num(p.failure_probability, 4)} (${p.termination || ""})` +
        (typeof p.series_failure_probability === "number" ? `, series of the two modes ${num(p.series_failure_probability, 4)}` : "") +
        ` \u00b7 ${p.simulations} simulations, ${num(p.wall_time_s, 3)} s` }),
    ...(p.notes || []).map((n) => el("p", { class: "ss-bad ss-rel-note", text: "note: " + n }))];
  if (mc) lines.push(el("p", { class: "ss-rel-mc", text: `Monte Carlo of the same rule: P_f ${num(mc.probability, 4)}` +
    (mc.wilson95 ? ` (95 % ${num(mc.wilson95[0], 4)} .. ${num(mc.wilson95[1], 4)})` : "") + (mc.samples ? ` over ${mc.samples} samples` : "") }));
  const is = p.importance_sampling || null;
  if (is) lines.push(el("p", { class: "ss-rel-is", "data-pf": String(is.probability),
    text: `importance sampling about ${(is.centres || []).length} design point(s): P_f ${num(is.probability, 4)}` +
      (is.interval95 ? ` (95 % ${num(is.interval95[0], 4)} .. ${num(is.interval95[1], 4)})` : "") +
      ` over ${is.samples} draws, ${is.failing_draws} failing` }));
  header(app, p, p.title || `${p.scenario || "scenario"}: first-order reliability`, lines);
  const t = el("table", { class: "ss-table ss-rel-inputs" });
  t.appendChild(el("tr", {}, ...["input", "alpha^2", "alpha", "median", "at the design point", "u*", "unit"].map((x) => el("th", { text: x }))));
  const inputs = (p.inputs || []).slice().sort((a, b) => (b.importance || 0) - (a.importance || 0));
  for (const x of inputs) t.appendChild(el("tr", { "data-input": x.name },
    el("td", { text: x.name + (x.held ? " (held at nominal)" : "") }), el("td", { class: "ss-num", text: num(x.importance, 4) }),
    el("td", { class: "ss-num", text: num(x.alpha, 3) }), el("td", { class: "ss-num", text: num(x.median, 6) }),
    el("td", { class: "ss-num", text: num(x.design_value, 6) }), el("td", { class: "ss-num", text: num(x.u, 3) }),
    el("td", { text: x.unit || "" })));
  app.appendChild(el("div", { class: "ss-card", style: "overflow-x: auto" },
    el("h3", { text: "the design point by importance (alpha > 0: raising the input leads to failure)" }), t));
  const pt = (name, q) => (q ? el("tr", {}, el("td", { text: name }), el("td", { text: q.outcome || "" }),
    el("td", { class: "ss-num", text: num(typeof q.g === "number" ? 1e3 * q.g : null, 3) + " mm" }), el("td", { text: q.term || "" }),
    el("td", { text: q.counted ? "counted" : "not counted" }), el("td", { class: "ss-num", text: String((q.event_sequence || []).length) })) : null);
  const checks = el("table", { class: "ss-table ss-rel-checks" });
  checks.appendChild(el("tr", {}, ...["point", "outcome", "g", "term", "rule", "events"].map((x) => el("th", { text: x }))));
  for (const [n, q] of [["start (u = 0)", p.start], ["design point u*", p.design_point], ["safe side", p.safe_side], ["failure side", p.failure_side]]) {
    const row = pt(n, q);
    if (row) checks.appendChild(row);
  }
  app.appendChild(el("div", { class: "ss-card" }, el("h3", { text: "across the design point" +
    (p.continuous_at_design_point === false ? ": g is NOT continuous there (FORM's linearisation does not hold)" : "") }), checks));
  API.reliability = () => ({ beta: p.beta, top: inputs.length ? inputs[0].name : null });
}

// kind "sweep" with "curves" (`stepsynth report SWEEP.json SWEEP.json ...`,
// problems/frontier_curves.hpp): one series per sweep, labelled by its
// acceleration limit, a point drawn open when not verified or not confirmed
// by MuJoCo (as frontier.svg); per curve the table of its points; a click on
// a point or a row opens its climb below.
function frontierCurvesView(app, payload, meta, setClimb) {
  const height = (payload.objective || "slider_height") === "slider_height";
  header(app, payload, payload.title || "frontier: what it takes to climb a step", [meta,
    el("p", { text: `${payload.curves.length} sweeps, one curve each; click a point (or a row of its table) that has a climb to open it below.` })]);
  const answer = (p) => (height ? (typeof p.slider_height === "number" ? p.slider_height * 1000 : null)
                                : (typeof p.peak_accel === "number" ? p.peak_accel : null));
  const filled = (p) => p.verified === true && p.mujoco_confirmed === true;
  const curves = payload.curves.map((c) => ({ label: c.label,
    points: c.frontier.map((p) => ({ x: p.step_height * 1000, y: answer(p), filled: filled(p) })) }));
  const plotBox = el("div", { class: "ss-plots" });
  app.appendChild(plotBox);
  const tables = el("div", { class: "ss-cards ss-curve-tables" });
  app.appendChild(tables);
  const area = el("div", { id: "ss-opened" });
  const open = (k, i) => {
    const p = payload.curves[k].frontier[i];
    area.innerHTML = "";
    area.setAttribute("data-curve", String(k));
    area.setAttribute("data-point", String(i));
    API.openedPoint = [k, i];
    area.appendChild(el("h2", { text: `${payload.curves[k].label} · step height ${SS.fmt(p.step_height * 1000, 4)} mm` + (p.label ? ` · ${p.label}` : "") }));
    if (!p.result) { setClimb(null); area.appendChild(el("p", { text: "no climb stored for this point" })); return; }
    setClimb(new Climb(area, [Object.assign({ label: p.label }, p.result)], payload, {}));
  };
  const fp = SS.makeCurvesPlot(plotBox, curves, { id: "frontier",
    title: height ? "lowest slider height vs step height, one curve per sweep" : "least peak acceleration vs step height, one curve per sweep",
    xLabel: "step height H, mm", yLabel: height ? "slider height b_y, mm" : "peak |a|, m/s²", onPick: open });
  const yes = (v) => (v === true ? "yes" : v === false ? "no" : "—");
  payload.curves.forEach((c, k) => {
    const t = el("table", { class: "ss-table ss-curve-points", "data-curve": String(k) });
    t.appendChild(el("tr", {}, ...["step height, mm", height ? "slider height, mm" : "peak |a|, m/s²", "feasible", "verified", "MuJoCo", "verdict"]
      .map((x) => el("th", { text: x }))));
    const order = c.frontier.map((p, i) => i).sort((a, b) => c.frontier[a].step_height - c.frontier[b].step_height);
    for (const i of order) {
      const p = c.frontier[i], y = answer(p);
      const mj = p.mujoco_confirmed === true ? "confirmed" : p.mujoco_confirmed === false ? "not confirmed" : "—";
      t.appendChild(el("tr", { class: (p.result ? "ss-clickable " : "") + (filled(p) ? "ss-good" : ""), "data-point": String(i),
        "data-filled": String(filled(p)), onclick: () => open(k, i) },
        el("td", { class: "ss-num", text: SS.fmt(p.step_height * 1000, 4) }),
        el("td", { class: "ss-num", text: y === null ? "—" : SS.fmt(y, 4) }),
        el("td", { text: yes(p.feasible) }), el("td", { text: yes(p.verified) }), el("td", { text: mj }),
        el("td", { text: p.label || "" })));
    }
    const title = el("h3", { style: "color:" + SS.COLORS[k % SS.COLORS.length], text: c.label + (c.source && !c.label.includes(c.source) ? ` (${c.source})` : "") });
    tables.appendChild(el("div", { class: "ss-card", style: "overflow-x: auto" }, title, t));
  });
  app.appendChild(area);
  API.frontier = { curves: () => fp.series(), position: (k, i) => fp.position(k, i), open };
  API.openedPoint = null;
}

function main() {
  const app = document.getElementById("app");
  app.innerHTML = "";
  const payload = JSON.parse(document.getElementById("stepsynth-payload").textContent);
  const kind = payload.kind || (payload.outcome ? "simulate" : "?");
  API.kind = kind;
  let climb = null;
  const setClimb = (c) => { if (climb) climb.destroy(); climb = c; };
  API.time = () => (climb ? climb.T : null);
  API.duration = () => (climb ? climb.tEnd : null);
  API.playing = () => !!(climb && climb.playing);
  API.play = () => climb && climb.play();
  API.pause = () => climb && climb.pause();
  API.seek = (t) => climb && climb.seek(t);
  API.setSpeed = (s) => climb && (climb.speed = s);
  API.setView = (v) => climb && climb.setView(v);
  API.plots = () => (climb ? climb.plots.plots.map((p) => ({
    id: p.id, points: p.u.data[0].length, series: p.u.series.length - 1, events: p.events,
    cursorLeft: parseFloat(p.cursor.style.left), cursorT: Number(p.cursor.getAttribute("data-t")) })) : []);
  API.animations = () => (climb ? climb.views.map((v) => ({ view: v.view, label: v.label, time: v.lastT, design: v.track.result.label || null })) : []);
  API.results = () => (climb ? climb.results.map((r) => ({ outcome: r.outcome, samples: r.trajectory.t.length, events: (r.events || []).length })) : []);
  const version = payload.stepsynth_version || (payload.results && payload.results[0] && payload.results[0].stepsynth_version) || "";
  const meta = el("p", { class: "ss-meta", text: `stepsynth ${version} \u00b7 ${kind} report \u00b7 self-contained: opens offline, no network` });

  if (kind === "simulate") {
    header(app, payload, payload.title || `${payload.scenario.name}: ${payload.outcome}`, [meta]);
    setClimb(new Climb(app, [payload], payload, {}));
  } else if (kind === "compare") {
    header(app, payload, payload.title || `comparison of ${payload.results.length} designs`, [meta]);
    if (payload.robustness) app.appendChild(SS.robustnessComparison(payload.robustness));
    if (payload.gap_sweep) app.appendChild(SS.gapSweepComparison(payload.gap_sweep));
    setClimb(new Climb(app, payload.results, payload, {}));
  } else if (kind === "sweep" && Array.isArray(payload.curves)) {
    frontierCurvesView(app, payload, meta, setClimb);
  } else if (kind === "sweep") {
    header(app, payload, payload.title || "frontier: what it takes to climb a step", [meta,
      el("p", { text: "Each point is a step height; click one that has a climb to open it below." })]);
    const plotBox = el("div", { class: "ss-plots" });
    app.appendChild(plotBox);
    const area = el("div", { id: "ss-opened" });
    const pts = payload.frontier.map((p) => ({
      x: p.step_height * 1000,
      y1: typeof p.slider_height === "number" ? p.slider_height * 1000 : null,
      y2: typeof p.peak_accel === "number" ? p.peak_accel : null,
    }));
    const open = (i) => {
      const p = payload.frontier[i];
      area.innerHTML = "";
      area.setAttribute("data-point", String(i));
      API.openedPoint = i;
      area.appendChild(el("h2", { text: `step height ${SS.fmt(p.step_height * 1000, 4)} mm` + (p.label ? ` \u00b7 ${p.label}` : "") }));
      if (!p.result) { setClimb(null); area.appendChild(el("p", { text: "no climb stored for this point" })); return; }
      const r = Object.assign({ label: p.label }, p.result);
      setClimb(new Climb(area, [r], payload, {}));
    };
    const fp = SS.makePointPlot(plotBox, pts, { id: "frontier", title: "lowest slider height and least peak acceleration vs step height",
      xLabel: "step height H, mm", y1Label: "slider height b_y, mm", y2Label: "peak |a|, m/s\u00b2",
      y1Name: "lowest slider height", y2Name: "least peak acceleration", onPick: open });
    app.appendChild(area);
    API.frontier = { points: () => fp.u.data[0].length, position: (i) => fp.position(i), open };
    API.openedPoint = null;
  } else if (kind === "optimise") {
    const hist = payload.history || [];
    const designs = payload.designs || [];
    const objName = payload.objective_name || "objective";
    const evaluations = typeof payload.evaluations === "number" ? payload.evaluations : hist.length;
    const lines = [meta, el("p", { text: `${evaluations} evaluations, ${designs.length} design(s)` })];
    if (typeof payload.verdict === "string") {
      // problems/confirmation.hpp: verified only when MuJoCo also climbs.
      const mj = payload.mujoco_check;
      const second = mj ? ` \u00b7 MuJoCo: ${mj.outcome} (${mj.confirmed ? "confirmed" : "NOT confirmed"})` : "";
      lines.push(el("p", { class: "ss-verdict", text: `${payload.verified ? "verified" : "NOT verified"}${second}: ${payload.verdict}` }));
    }
    // The KKT check of the answer on exact gradients (optimize/kkt_check.hpp).
    const opt = payload.optimality;
    if (opt && typeof opt.verdict === "string") {
      const list = (v) => (v && v.length ? v.join(", ") : "none");
      lines.push(el("p", { class: "ss-optimality", text: `optimality: ${opt.verdict} \u00b7 active bounds: ${list(opt.active_bounds)}` +
        ` \u00b7 active constraints: ${list(opt.active_constraints)}` }));
    }
    // The probability of climbing under the scatter, in both engines (robust answers).
    const sp = payload.success_probability;
    if (sp && (sp.rigid || sp.mujoco)) {
      const one = (name, e) => e ? `${name} ${SS.fmt(e.p, 3)} (${e.climbed} of ${e.samples}, 95 % ${SS.fmt(e.low, 3)} .. ${SS.fmt(e.high, 3)})` : `${name} not run`;
      lines.push(el("p", { class: "ss-probability", text: `P(climbed) under ${sp.uncertainty}, required ${SS.fmt(sp.required, 3)}: ` +
        `${one("rigid", sp.rigid)} \u00b7 ${one("MuJoCo", sp.mujoco)}` }));
    }
    header(app, payload, payload.title || `optimisation: ${objName}`, lines);
    const plotBox = el("div", { class: "ss-plots" });
    app.appendChild(plotBox);
    // Best so far against evaluations (the answer's history is thinned: optimize/history.hpp).
    const best = hist.length > 0 && "best_worst_constraint" in hist[0];
    const pts = hist.map((h, i) => ({ x: typeof h.evaluation === "number" ? h.evaluation : i,
      y1: best ? h.best_objective : h.objective, y2: best ? h.best_worst_constraint : h.worst_constraint }));
    const cp = SS.makePointPlot(plotBox, pts, { id: "convergence",
      title: best ? "convergence: best feasible objective and best worst constraint so far" : "convergence: objective and worst constraint per evaluation",
      xLabel: "evaluation", y1Label: objName, y2Label: "worst constraint (\u2265 0 feasible)",
      y1Name: best ? `best feasible ${objName}` : objName, y2Name: best ? "best worst constraint" : "worst constraint", zeroY2: true });
    API.convergence = { points: () => cp.u.data[0].length };
    const picker = el("div", { class: "ss-controls" }, el("span", { text: "design: " }));
    app.appendChild(picker);
    const area = el("div", { id: "ss-opened" });
    app.appendChild(area);
    const show = (i) => {
      const d = designs[i];
      area.innerHTML = "";
      area.setAttribute("data-design", String(i));
      API.openedDesign = i;
      picker.querySelectorAll("button").forEach((b, k) => b.classList.toggle("ss-on", k === i));
      const vars = variablesTable(d);
      const before = el("div", { class: "ss-cards" },
        el("div", { class: "ss-card" }, el("h3", { text: "variables (what the optimiser moved)" }), vars.table),
        el("div", { class: "ss-card" }, el("h3", { text: "constraints (active ones highlighted)" }), constraintsTable(d)));
      if (d.result) {
        const r = Object.assign({ label: d.label }, d.result);
        setClimb(new Climb(area, [r], payload, { before, moved: vars.moved }));
      } else {
        setClimb(null);
        area.appendChild(before);
      }
    };
    designs.forEach((d, i) => picker.appendChild(el("button", { class: "ss-btn", "data-design": String(i), onclick: () => show(i) }, d.label || `design ${i + 1}`)));
    API.openDesign = show;
    if (designs.length) show(designs.length - 1);
  } else if (kind === "robustness") {
    robustnessView(app, payload, meta);
  } else if (kind === "crosscheck") {
    crosscheckView(app, payload, meta);
  } else if (kind === "sensitivities") {
    sensitivitiesView(app, payload, meta);
  } else if (kind === "reliability") {
    reliabilityView(app, payload, meta);
  } else {
    app.appendChild(el("p", { text: "unknown report kind: " + kind }));
  }
  API.ready = true;
  document.body.setAttribute("data-ready", "true");
}

window.addEventListener("error", (e) => API.errors.push(String(e.message)));
if (document.readyState === "loading") document.addEventListener("DOMContentLoaded", main);
else main();
})(window.SS);
