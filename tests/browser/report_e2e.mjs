// End-to-end test of stepsynth's HTML reports in headless Chromium.
//
//   node report_e2e.mjs --stepsynth BUILD/stepsynth --examples examples --out DIR [--chromium /usr/bin/chromium]
//
// Generates reports with the real CLI (simulate --report for a climbing and a
// failing scenario; `stepsynth report` for hand-made compare, sweep and
// optimise payloads built from those results; `robustness --mujoco 2 --report`;
// `stepsynth report` of the JSON of optimise, optimise --sweep, compare,
// robustness and crosscheck; of two sweeps together, one frontier with a
// curve each), opens each in Debian's Chromium
// through playwright-core and checks: no console errors, no network requests,
// the plots hold the expected number of points and event markers, pressing play
// advances the animation and moves the plots' time cursor, the scrubber seeks;
// the simulate page shows the climb first (the parameter table collapsed after
// the animation, no thesis.* rows for a rigid run, MuJoCo's opinion as its JSON
// holds it); and saves a screenshot of each page to DIR. Exits 1 if any check fails, 77
// (ctest's skip code here) if playwright-core is not installed (npm ci).
import { execFileSync } from "node:child_process";
import fs from "node:fs";
import path from "node:path";
import { pathToFileURL } from "node:url";

const args = Object.fromEntries(
  process.argv.slice(2).reduce((acc, a, i, all) => (a.startsWith("--") ? [...acc, [a.slice(2), all[i + 1]]] : acc), []));
const stepsynth = args.stepsynth;
const examples = args.examples;
const out = args.out;
const chromiumPath = args.chromium || "/usr/bin/chromium";
if (!stepsynth || !examples || !out) {
  console.error("usage: node report_e2e.mjs --stepsynth BIN --examples DIR --out DIR [--chromium PATH]");
  process.exit(2);
}

let chromium;
try {
  ({ chromium } = await import("playwright-core"));
} catch {
  console.error("SKIP: playwright-core is not installed; run `npm ci` in tests/browser");
  process.exit(77);
}

fs.mkdirSync(out, { recursive: true });
const failures = [];
const check = (cond, what) => {
  if (cond) console.log("  ok   " + what);
  else { console.log("  FAIL " + what); failures.push(what); }
};

// --- Reports from the CLI -------------------------------------------------
function simulate(name) {
  const json = path.join(out, name + ".json");
  const html = path.join(out, name + ".html");
  execFileSync(stepsynth, ["simulate", path.join(examples, name + ".toml"), "--json", json, "--report", html], { stdio: "pipe" });
  return { name, json, html, result: JSON.parse(fs.readFileSync(json, "utf8")) };
}
function render(name, payload) {
  const json = path.join(out, name + ".payload.json");
  const html = path.join(out, name + ".html");
  fs.writeFileSync(json, JSON.stringify(payload));
  execFileSync(stepsynth, ["report", json, "-o", html], { stdio: "pipe" });
  return { name, json, html, payload };
}

const climbing = simulate("climbing");
const failing = simulate("thesis_final");
check(climbing.result.outcome === "climbed", `climbing.toml climbs (outcome ${climbing.result.outcome})`);
check(failing.result.outcome !== "climbed", `thesis_final.toml fails (outcome ${failing.result.outcome})`);

const compare = render("compare", {
  kind: "compare",
  results: [Object.assign({ label: "climbing" }, climbing.result), Object.assign({ label: "thesis final" }, failing.result)],
  requirements: { climb_margin: 0.002 },
});
const sweep = render("sweep", {
  kind: "sweep",
  frontier: [
    { step_height: 0.035, slider_height: 0.21, peak_accel: 5.9, label: "H = 35 mm (hand-made)", result: climbing.result },
    { step_height: 0.041275, slider_height: 0.2475, peak_accel: 6.86, label: "H = 1.625 in", result: failing.result },
    { step_height: 0.05, slider_height: null, peak_accel: null, label: "no design found" },
  ],
});
const history = Array.from({ length: 25 }, (_, i) => ({
  evaluation: i, objective: 0.3 - 0.05 * (1 - Math.exp(-i / 6)), worst_constraint: -0.01 * Math.exp(-i / 5) + (i > 15 ? 0.0004 : 0),
}));
const optimise = render("optimise", {
  kind: "optimise",
  objective_name: "slider height b_y, m",
  history,
  designs: [
    { label: "start", result: failing.result,
      variables: [{ name: "slider.height", unit: "m", initial: 0.2475, value: 0.2475, lower: 0.05, upper: 0.3 }],
      constraints: [{ name: "climb_margin", value: -0.01, unit: "m" }] },
    { label: "optimum", result: climbing.result,
      variables: [
        { name: "slider.height", unit: "m", initial: 0.2475, value: 0.24747, lower: 0.05, upper: 0.3 },
        { name: "slider.mass", unit: "kg", initial: 1.2156, value: 1.2156, lower: 0.1, upper: 2 },
        { name: "slider.stiffness", unit: "N/m", initial: 100, value: 149.12, lower: 0, upper: 500 },
      ],
      constraints: [
        { name: "climb_margin", value: 0.0, unit: "m" },
        { name: "traction_margin", value: 0.04, unit: "1" },
      ] },
  ],
});

// A clock-timed and a range-triggered design side by side through `stepsynth
// compare` (issue 12): events per design with the trigger's phases, P(climbed)
// on the same samples, the start-gap strip.
function compareCli(name, designs) {
  const file = path.join(out, name + ".designs.toml");
  const html = path.join(out, name + ".html");
  const json = path.join(out, name + ".json");
  fs.writeFileSync(file, designs);
  execFileSync(stepsynth, ["compare", file, "--json", json, "--report", html], { stdio: "pipe" });
  return { name, html, data: JSON.parse(fs.readFileSync(json, "utf8")) };
}
const clockVsTriggered = compareCli("clock_vs_triggered", [
  "[common]", "robustness_samples = 16", 'gap_sweep = ["0.37 m", "0.6 m", "10 mm"]',
  "[[design]]", 'name = "clock"', `scenario = ${JSON.stringify(path.resolve(examples, "climbing.toml"))}`,
  "[[design]]", 'name = "triggered"', `scenario = ${JSON.stringify(path.resolve(examples, "climbing_triggered.toml"))}`, ""].join("\n"));

// `stepsynth robustness --mujoco 2 --report`: the probability and MuJoCo's
// verdicts on the first samples.
const robustness = (() => {
  const json = path.join(out, "robustness.json");
  const html = path.join(out, "robustness.html");
  execFileSync(stepsynth, ["robustness", path.join(examples, "climbing.toml"), "--samples", "8", "--threads", "1",
                           "--mujoco", "2", "--quiet", "--json", json, "--report", html], { stdio: "pipe" });
  return { name: "robustness", html, data: JSON.parse(fs.readFileSync(json, "utf8")) };
})();

// `stepsynth report` of the JSON every other command writes (issue 27): the
// page of each kind renders without errors.
const reportOf = (name, command, kind) => {
  const json = path.join(out, name + ".cli.json");
  const html = path.join(out, name + ".cli.html");
  execFileSync(stepsynth, [...command, "--json", json], { stdio: "pipe" });
  execFileSync(stepsynth, ["report", json, "-o", html], { stdio: "pipe" });
  return { name, html, kind, data: JSON.parse(fs.readFileSync(json, "utf8")) };
};
const myProblem = path.join(examples, "problems", "my_robot.toml");
const cheap = ["--max-evaluations", "30", "--threads", "1", "--no-mujoco", "--quiet"];
const everyKind = [
  reportOf("optimise-json", ["optimise", "shortest-slider", myProblem, ...cheap], "optimise"),
  reportOf("sweep-json", ["optimise", "shortest-slider", myProblem, ...cheap, "--sweep", "step.height=4cm:5cm:1cm"], "sweep"),
  reportOf("compare-json", ["compare", path.join(examples, "problems", "compare.toml")], "compare"),
  reportOf("robustness-json", ["robustness", path.join(examples, "climbing.toml"), "--samples", "6", "--threads", "1", "--quiet"], "robustness"),
  reportOf("crosscheck-json", ["crosscheck", path.join(examples, "climbing.toml")], "crosscheck"),
  reportOf("sensitivities-json", ["sensitivities", path.join(examples, "climbing.toml")], "sensitivities"),
  reportOf("reliability-json", ["robustness", path.join(examples, "optimum_0.5g_seed2.toml"), "--form", "--quiet"], "reliability"),
];

// `stepsynth report SWEEP.json SWEEP.json -o FILE.html` (issue 25): two tiny
// sweeps (the keys SweepToJson writes), at 0.5 and 0.7 g, drawn as one
// frontier with a curve each. A point is filled when verified and confirmed
// by MuJoCo, open otherwise; a point with no answer is not drawn.
const G = 9.80665;
function tinySweep(name, accelG, points) {
  const answer = (result) => ({ problem: { requirements: { accel_limit: accelG * G, brake_limit: accelG * G } }, result });
  const json = path.join(out, name + ".sweep.json");
  fs.writeFileSync(json, JSON.stringify({ kind: "sweep", name, objective: "slider_height",
    sweep: { key: "step.height", from: 0.04, to: 0.05, step: 0.005 },
    frontier: points.map(([h, slider, verified, confirmed, result]) => ({ step_height: h, feasible: slider !== null, verified,
      mujoco_confirmed: confirmed, objective: slider, verdict: verified ? "verified" : "not verified", frontier_note: null,
      answer: slider === null ? null : answer(result) })) }));
  return json;
}
const curves = (() => {
  const a = tinySweep("at_0.5g", 0.5, [[0.04, 0.21, true, true, climbing.result], [0.045, 0.25, false, null, failing.result], [0.05, null, false, null]]);
  const b = tinySweep("at_0.7g", 0.7, [[0.04, 0.15, true, true, failing.result], [0.05, 0.2, true, false, climbing.result]]);
  const html = path.join(out, "frontier_curves.html");
  execFileSync(stepsynth, ["report", a, b, "-o", html], { stdio: "pipe" });
  return { name: "frontier_curves", html, want: [{ label: "0.5 g", points: 2, filled: 1, open: 1, rows: 3 },
                                                 { label: "0.7 g", points: 2, filled: 1, open: 1, rows: 2 }] };
})();

// --- The browser ------------------------------------------------------------
const userDataDir = fs.mkdtempSync(path.join(out, "chromium-profile-"));
const context = await chromium.launchPersistentContext(userDataDir, {
  executablePath: chromiumPath,
  headless: true,
  args: ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking", "--disable-component-update",
         "--disable-sync", "--no-first-run", "--disable-quic"],
  viewport: { width: 1400, height: 1000 },
});

async function open(report) {
  const url = pathToFileURL(path.resolve(report.html)).href;
  const page = await context.newPage();
  const errors = [], requests = [];
  page.on("console", (m) => { if (m.type() === "error") errors.push(m.text()); });
  page.on("pageerror", (e) => errors.push(String(e)));
  page.on("request", (r) => { if (r.url() !== url) requests.push(r.url()); });
  await page.route("**/*", (route) => (route.request().url() === url ? route.continue() : route.abort()));
  await page.goto(url);
  await page.waitForSelector("body[data-ready=true]", { timeout: 15000 });
  const size = fs.statSync(report.html).size;
  return { page, errors, requests, url, size };
}

function trajectoryStats(results) {
  let points = 0, events = 0;
  for (const r of results) {
    const t = r.trajectory.t;
    points += t.length;
    events += r.events.filter((e) => e.t >= t[0] && e.t <= t[t.length - 1]).length;
  }
  return { points, events };
}

async function checkClimbPage(page, name, results) {
  const api = (fn, arg) => page.evaluate(fn, arg);
  const expected = trajectoryStats(results);
  const plots = await api(() => window.stepsynthReport.plots());
  check(plots.length === 8, `${name}: 8 time plots (got ${plots.length})`);
  for (const p of plots) {
    check(p.points === expected.points, `${name}: plot ${p.id} holds ${expected.points} points (got ${p.points})`);
    check(p.events === expected.events, `${name}: plot ${p.id} marks ${expected.events} events (got ${p.events})`);
  }
  const domPoints = await page.$$eval(".ss-plot[data-plot-id=theta]", (els) => els.map((e) => Number(e.getAttribute("data-points"))));
  check(domPoints[0] === expected.points, `${name}: data-points attribute of the theta plot = ${expected.points}`);
  const badges = await page.$$eval(".ss-badge", (els) => els.map((e) => e.getAttribute("data-outcome")));
  check(JSON.stringify(badges) === JSON.stringify(results.map((r) => r.outcome)), `${name}: outcome badges ${badges.join(", ")}`);
  const margins = await page.$$eval("tr[data-margin]", (els) => els.map((e) => [e.getAttribute("data-margin"), e.getAttribute("data-ok")]));
  check(margins.length === 7 * results.length, `${name}: ${7 * results.length} margin rows (got ${margins.length})`);
  const views = await api(() => window.stepsynthReport.animations());
  check(views.length >= results.length, `${name}: ${views.length} animation views for ${results.length} design(s)`);

  // Play: the clock advances, every view redraws at the new time, the cursor moves.
  await api(() => window.stepsynthReport.seek(0));
  const before = await api(() => window.stepsynthReport.plots()[0].cursorLeft);
  await page.click("#ss-play");
  await page.waitForTimeout(700);
  // The clock and the cursors read in one call: under load the time between
  // two calls can be more than the check's 0.05 s of animation time.
  const snapshot = await api(() => ({ t: window.stepsynthReport.time(), plots: window.stepsynthReport.plots() }));
  const t1 = snapshot.t, after = snapshot.plots;
  const playing = await api(() => window.stepsynthReport.playing());
  const views1 = await api(() => window.stepsynthReport.animations());
  await page.click("#ss-play");  // pause
  const t2 = await api(() => window.stepsynthReport.time());
  await page.waitForTimeout(300);
  const t3 = await api(() => window.stepsynthReport.time());
  check(playing && t1 > 0.02, `${name}: play advances the animation (t = ${t1.toFixed(3)} s after 0.7 s at 0.25x)`);
  check(after.every((p) => p.cursorLeft > before + 1), `${name}: every plot's time cursor moved (${before.toFixed(1)} -> ${after[0].cursorLeft.toFixed(1)} px)`);
  check(after.every((p) => Math.abs(p.cursorT - t1) < 0.05), `${name}: the plot cursors show the animation's time`);
  check(views1.every((v) => v.time > 0.02), `${name}: every animation view drew a later frame`);
  check(t3 === t2, `${name}: pause stops the clock`);

  // The scrubber seeks.
  const target = results[0].peaks.theta_max_time || 0.3;
  await page.$eval("#ss-scrubber", (e, v) => { e.value = String(v); e.dispatchEvent(new Event("input", { bubbles: true })); }, target);
  const ts = await api(() => window.stepsynthReport.time());
  check(Math.abs(ts - target) < 1e-3, `${name}: the scrubber seeks to ${target.toFixed(3)} s (got ${ts.toFixed(3)})`);
  await page.check("#ss-arrows");
}

async function finish(report, opened, name) {
  const { page, errors, requests, size } = opened;
  check(errors.length === 0, `${name}: no console errors${errors.length ? ": " + errors.join(" | ") : ""}`);
  check(requests.length === 0, `${name}: no network requests${requests.length ? ": " + requests.join(", ") : ""}`);
  check(size < 2 * 1024 * 1024, `${name}: report ${(size / 1024).toFixed(0)} KiB < 2 MiB`);
  const shot = path.join(out, name + ".png");
  await page.screenshot({ path: shot, fullPage: true });
  const stage = await page.$(".ss-stage");
  if (stage) await stage.screenshot({ path: path.join(out, name + "-animation.png") });
  console.log(`  screenshot ${shot}`);
  await page.close();
}

for (const report of [climbing, failing]) {
  console.log(`${report.name}: ${report.html}`);
  const o = await open(report);
  check((await o.page.evaluate(() => window.stepsynthReport.kind)) === "simulate", `${report.name}: kind simulate`);
  // The climb first: the animation above the parameter table, which is
  // collapsed and holds no thesis.* row for a rigid run.
  const layout = await o.page.evaluate(() => {
    const stage = document.querySelector(".ss-stage"), design = document.querySelector(".ss-design-details");
    return { before: !!(stage && design && (stage.compareDocumentPosition(design) & Node.DOCUMENT_POSITION_FOLLOWING)),
             open: design ? design.open : null, thesisRows: document.querySelectorAll('tr[data-key^="thesis."]').length,
             opinion: document.querySelector(".ss-opinion") ? document.querySelector(".ss-opinion").dataset.confirmed : null };
  });
  check(layout.before && layout.open === false, `${report.name}: animation first, the parameter table collapsed after it`);
  check(layout.thesisRows === 0, `${report.name}: no thesis.* rows for a rigid run (got ${layout.thesisRows})`);
  const asked = report.result.mujoco_check;
  check(asked ? layout.opinion === String(asked.confirmed) : layout.opinion === null,
        `${report.name}: MuJoCo's opinion shown as the JSON holds it (${asked ? asked.outcome : "not asked"})`);
  await checkClimbPage(o.page, report.name, [report.result]);
  await finish(report, o, report.name);
}

{
  console.log(`compare: ${compare.html}`);
  const o = await open(compare);
  await checkClimbPage(o.page, "compare", compare.payload.results);
  const canvases = await o.page.$$eval("canvas.ss-canvas", (e) => e.length);
  check(canvases === 2, `compare: two animations side by side (got ${canvases})`);
  const series = await o.page.evaluate(() => window.stepsynthReport.plots().find((p) => p.id === "theta").series);
  check(series === 2, `compare: theta plot overlays 2 designs (got ${series})`);
  const red = await o.page.$$eval("tr[data-margin=climb_margin]", (e) => e.map((x) => x.getAttribute("data-ok")));
  const want = compare.payload.results.map((r) => String(r.margins.climb_margin >= 0.002));
  check(JSON.stringify(red) === JSON.stringify(want), `compare: climb margins judged against the payload's 2 mm requirement (${red})`);
  await finish(compare, o, "compare");
}

{
  const c = clockVsTriggered;
  console.log(`clock vs triggered: ${c.html}`);
  const o = await open(c);
  await checkClimbPage(o.page, c.name, c.data.designs.map((d) => d.result));
  const columns = await o.page.$$eval(".ss-events-col", (e) => e.length);
  check(columns === 2, `${c.name}: two event lists side by side (got ${columns})`);
  const triggers = await o.page.$$eval('.ss-events-col[data-design="1"] tr.ss-trigger td:nth-child(3)', (e) => e.map((x) => x.textContent));
  const want = c.data.designs[1].result.events.filter((e) => e.kind === "trigger").map((e) => e.detail);
  check(want.length === 4 && JSON.stringify(triggers) === JSON.stringify(want),
        `${c.name}: the triggered design's trigger events name its phases (${triggers.join("; ")})`);
  const clockTriggers = await o.page.$$eval('.ss-events-col[data-design="0"] tr.ss-trigger', (e) => e.length);
  check(clockTriggers === 0, `${c.name}: the clock-timed design has no trigger events (got ${clockTriggers})`);
  const probabilities = await o.page.$$eval("tr[data-probability]", (e) => e.map((x) => Number(x.getAttribute("data-probability"))));
  check(JSON.stringify(probabilities) === JSON.stringify(c.data.designs.map((d) => d.robust.probability)),
        `${c.name}: P(climbed) of both on the same samples (${probabilities.join(", ")})`);
  const strips = await o.page.$$eval(".ss-gap-compare tr[data-climbed]", (rows) => rows.map((r) => ({
    cells: r.querySelectorAll(".ss-gap-strip span").length, green: r.querySelectorAll(".ss-gap-ok").length,
    own: r.querySelectorAll(".ss-gap-own").length })));
  const sweeps = c.data.designs.map((d) => d.gap_sweep);
  check(strips.length === 2 && strips.every((s, k) => s.cells === sweeps[k].gaps.length && s.green === sweeps[k].climbed),
        `${c.name}: a start-gap strip per design, green where it climbs (${JSON.stringify(strips)})`);
  check(strips[1].green > strips[0].green, `${c.name}: the triggered design climbs at more gaps (${strips[1].green} > ${strips[0].green})`);
  await finish(c, o, c.name);
}

{
  console.log(`sweep: ${sweep.html}`);
  const o = await open(sweep);
  const n = await o.page.evaluate(() => window.stepsynthReport.frontier.points());
  check(n === 3, `sweep: the frontier plot holds 3 points (got ${n})`);
  for (const i of [1, 0]) {
    const pos = await o.page.evaluate((k) => window.stepsynthReport.frontier.position(k), i);
    await o.page.mouse.move(pos.x, pos.y);
    await o.page.mouse.click(pos.x, pos.y);
    const opened = await o.page.evaluate(() => window.stepsynthReport.openedPoint);
    check(opened === i, `sweep: clicking point ${i} opens its climb (opened ${opened})`);
  }
  await checkClimbPage(o.page, "sweep point 0", [sweep.payload.frontier[0].result]);
  await finish(sweep, o, "sweep");
}

{
  console.log(`frontier curves: ${curves.html}`);
  const o = await open(curves);
  check((await o.page.evaluate(() => window.stepsynthReport.kind)) === "sweep", "frontier curves: kind sweep");
  const drawn = await o.page.evaluate(() => window.stepsynthReport.frontier.curves());
  check(JSON.stringify(drawn) === JSON.stringify(curves.want.map(({ rows, ...c }) => c)),
        `frontier curves: two series, labelled and marked as the sweeps say (${JSON.stringify(drawn)})`);
  const legend = await o.page.$$eval('.ss-plot[data-plot-id=frontier] .u-legend .u-series .u-label', (els) => els.map((e) => e.textContent));
  check(JSON.stringify(legend.slice(1)) === JSON.stringify(["0.5 g", "0.7 g"]), `frontier curves: the legend names both curves (${legend.join(", ")})`);
  const note = await o.page.$$eval(".ss-open-note", (els) => els.length);
  check(note === 1, "frontier curves: the legend says what an open marker means");
  const rows = await o.page.$$eval("table.ss-curve-points", (ts) => ts.map((t) => ({
    rows: t.querySelectorAll("tr[data-point]").length, filled: t.querySelectorAll('tr[data-filled="true"]').length,
    heads: [...t.querySelectorAll("th")].map((h) => h.textContent) })));
  check(rows.length === 2 && rows.every((r, k) => r.rows === curves.want[k].rows && r.filled === curves.want[k].filled),
        `frontier curves: a table of points per curve (${rows.map((r) => r.rows + " rows").join(", ")})`);
  check(rows.length && JSON.stringify(rows[0].heads) === JSON.stringify(["step height, mm", "slider height, mm", "feasible", "verified", "MuJoCo", "verdict"]),
        `frontier curves: the table's columns (${rows.length ? rows[0].heads.join(", ") : ""})`);
  for (const [k, i] of [[1, 0], [0, 0]]) {
    const pos = await o.page.evaluate(([c, j]) => window.stepsynthReport.frontier.position(c, j), [k, i]);
    await o.page.mouse.move(pos.x, pos.y);
    await o.page.mouse.click(pos.x, pos.y);
    const opened = await o.page.evaluate(() => window.stepsynthReport.openedPoint);
    check(JSON.stringify(opened) === JSON.stringify([k, i]), `frontier curves: clicking point ${i} of curve ${k} opens its climb (opened ${JSON.stringify(opened)})`);
  }
  await checkClimbPage(o.page, "frontier curves point 0 of 0.5 g", [climbing.result]);
  await finish(curves, o, "frontier_curves");
}

{
  console.log(`optimise: ${optimise.html}`);
  const o = await open(optimise);
  const n = await o.page.evaluate(() => window.stepsynthReport.convergence.points());
  check(n === history.length, `optimise: the convergence plot holds ${history.length} evaluations (got ${n})`);
  const moved = await o.page.$$eval("tr[data-variable]", (e) => e.map((x) => x.getAttribute("data-variable") + "=" + x.getAttribute("data-moved")));
  check(JSON.stringify(moved) === JSON.stringify(["slider.height=true", "slider.mass=false", "slider.stiffness=true"]),
        `optimise: moved variables flagged (${moved.join(", ")})`);
  const active = await o.page.$$eval("tr[data-constraint]", (e) => e.map((x) => x.getAttribute("data-constraint") + "=" + x.getAttribute("data-active")));
  check(JSON.stringify(active) === JSON.stringify(["climb_margin=true", "traction_margin=false"]), `optimise: active constraints flagged (${active.join(", ")})`);
  const movedRows = await o.page.$$eval("tr.ss-moved[data-key]", (e) => e.map((x) => x.getAttribute("data-key")));
  check(movedRows.includes("slider.height") && movedRows.includes("slider.stiffness"), `optimise: design table marks the moved parameters (${movedRows})`);
  await checkClimbPage(o.page, "optimise design", [optimise.payload.designs[1].result]);
  await finish(optimise, o, "optimise");
}

{
  const o = await open(robustness);
  const shown = await o.page.evaluate(() => {
    const prob = document.querySelector(".ss-prob");
    const m = document.querySelector(".ss-mujoco-check");
    return { probability: prob && Number(prob.dataset.probability), both: m && Number(m.dataset.bothClimbed),
             samples: m && Number(m.dataset.samples), outcomeRows: document.querySelectorAll(".ss-outcomes tr").length,
             clear: document.querySelector(".ss-prob-clear") && Number(document.querySelector(".ss-prob-clear").dataset.climbed) };
  });
  const d = robustness.data;
  check(shown.probability === d.probability, `robustness: P(climbed) ${d.probability} shown`);
  check(shown.clear === d.clear_climbs.climbed, `robustness: the climbs optimise counts (front clearance >= -2 mm) shown (${shown.clear})`);
  check(shown.samples === 2 && shown.both === d.mujoco_check.both_climbed,
        `robustness: MuJoCo's verdicts on the first 2 samples shown (${shown.both} of ${shown.samples} climbed in both)`);
  check(shown.outcomeRows === 1 + Object.keys(d.outcomes).length, `robustness: one row per outcome (${shown.outcomeRows - 1})`);
  await finish(robustness, o, "robustness");
}

for (const report of everyKind) {
  console.log(`${report.name}: ${report.html}`);
  const o = await open(report);
  const kind = await o.page.evaluate(() => window.stepsynthReport.kind);
  check(kind === report.kind, `${report.name}: \`stepsynth report\` of the command's JSON draws a ${report.kind} page (got ${kind})`);
  if (kind === "sensitivities") {
    // The ranked table: one row per margin, each naming the key that moves it most.
    const rows = await o.page.$$eval("table.ss-sens-top tr[data-margin]", (els) => els.map((e) => [e.dataset.margin, e.dataset.topKey]));
    check(rows.length === 7, `${report.name}: 7 margin rows in the ranked table (got ${rows.length})`);
    const cm = rows.find((r) => r[0] === "climb_margin");
    check(cm && cm[1], `${report.name}: climb_margin's top key shown (${cm && cm[1]})`);
  }
  if (kind === "reliability") {
    // The design point's inputs by importance, and beta in the summary.
    const rows = await o.page.$$eval("table.ss-rel-inputs tr[data-input]", (els) => els.map((e) => e.dataset.input));
    check(rows.length === report.data.inputs.length, `${report.name}: one row per uncertain input (got ${rows.length})`);
    const top = await o.page.evaluate(() => window.stepsynthReport.reliability());
    check(Number.isFinite(top.beta) && top.top === rows[0], `${report.name}: beta ${top.beta}, most important input ${top.top} first`);
  }
  await finish(report, o, report.name);
}

await context.close();
fs.rmSync(userDataDir, { recursive: true, force: true });
if (failures.length) {
  console.log(`\n${failures.length} check(s) failed`);
  process.exit(1);
}
console.log("\nall browser checks passed");
