// stepsynth report: the tables a compare payload adds beside its climbs
// (schema in report/report_html.hpp): each design's probability of climbing
// on the same samples, and the start gaps over which each climbs.
(function (SS) {
"use strict";

const el = SS.el;

// compare payload's "robustness" (problems/compare_robustness.hpp): each
// design's slider height against its probability of climbing under scatter
// (the same samples for every design), e.g. a robust optimum beside the nominal one.
SS.robustnessComparison = function (rows) {
  const pct = (x) => (typeof x === "number" ? (100 * x).toFixed(1) + " %" : "\u2014");
  const t = el("table", { class: "ss-table ss-robust-compare" });
  t.appendChild(el("tr", {}, ...["design", "slider height, mm", "P(climbed)", "95 % Wilson interval", "climbed / samples"].map((x) => el("th", { text: x }))));
  for (const r of rows) {
    const m = r.robust || {};
    t.appendChild(el("tr", { "data-probability": String(m.probability) },
      el("td", { text: r.label }),
      el("td", { class: "ss-num", text: SS.fmt(r.slider_height * 1000, 4) }),
      el("td", { class: "ss-num", text: pct(m.probability) }),
      el("td", { class: "ss-num", text: m.wilson95 ? `${pct(m.wilson95[0])} to ${pct(m.wilson95[1])}` : "\u2014" }),
      el("td", { class: "ss-num", text: `${m.climbed} / ${m.samples}` })));
  }
  return el("div", { class: "ss-card" }, el("h3", { text: "probability of climbing under scatter (the same samples for every design)" }), t);
};

// compare payload's "gap_sweep" (problems/compare_gap_sweep.hpp): each
// design's outcome at every start gap of one grid, the ranges that climb and
// a strip of cells (green: climbed), its own gap outlined.
SS.gapSweepComparison = function (rows) {
  const t = el("table", { class: "ss-table ss-gap-compare" });
  t.appendChild(el("tr", {}, ...["design", "its gap, m", "climbs at, m", "widest, mm", "climbed / gaps", "outcome at each gap"].map((x) => el("th", { text: x }))));
  for (const r of rows) {
    const s = r.sweep;
    const strip = el("div", { class: "ss-gap-strip" });
    const step = s.gaps.length > 1 ? s.gaps[1] - s.gaps[0] : 0;
    s.gaps.forEach((g, i) => {
      const own = Math.abs(g - r.gap) <= step / 2;
      strip.appendChild(el("span", { class: (s.outcomes[i] === "climbed" ? "ss-gap-ok" : "ss-gap-fail") + (own ? " ss-gap-own" : ""),
        title: `${SS.fmt(g, 4)} m: ${s.outcomes[i]}` }));
    });
    const ranges = s.climbs.map(([a, b]) => (a === b ? SS.fmt(a, 4) : `${SS.fmt(a, 4)}\u2013${SS.fmt(b, 4)}`)).join(", ") || "none";
    t.appendChild(el("tr", { "data-climbed": String(s.climbed) },
      el("td", { text: r.label }), el("td", { class: "ss-num", text: SS.fmt(r.gap, 4) }), el("td", { text: ranges }),
      el("td", { class: "ss-num", text: s.widest ? SS.fmt(1000 * (s.widest[1] - s.widest[0]), 4) : "\u2014" }),
      el("td", { class: "ss-num", text: `${s.climbed} / ${s.gaps.length}` }), el("td", {}, strip)));
  }
  const g = rows[0].sweep.gaps;
  const grid = g.length ? `${SS.fmt(g[0], 4)} to ${SS.fmt(g[g.length - 1], 4)} m` : "";
  return el("div", { class: "ss-card" }, el("h3", { text: `start gaps that climb (${grid}, the same grid for every design)` }), t);
};

})(window.SS);
