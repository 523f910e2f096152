#!/usr/bin/env bash
# Work-precision study and simulation timings of thesis_final.
#
# Builds bench/work_precision_bench and bench/simulate_bench in Release (only
# what is out of date), runs them with JSON output and turns the JSON into the
# Markdown tables of docs/performance.md, using Debian's /usr/bin/python3 and
# only its standard library. If /usr/bin/python3 has matplotlib, also draws the
# log-log error-vs-time plot (work_precision.svg); otherwise skips it.
#
# Usage: scripts/work_precision.sh [options] [-- extra google-benchmark flags]
#   --build-dir DIR   build directory (default: <repo>/build-bench)
#   --out-dir DIR     JSON, tables.md and (without --update-docs) the plot (default: <repo>/out/perf)
#   --min-time S      --benchmark_min_time for both programs (default: the library's 0.5 s)
#   --skip-simulate   run only the work-precision bench
#   --update-docs     replace the generated blocks of docs/performance.md and
#                     write docs/work_precision.svg
# Example: scripts/work_precision.sh --update-docs
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD_DIR="$ROOT/build-bench"
OUT_DIR="$ROOT/out/perf"
MIN_TIME=""
SKIP_SIMULATE=0
UPDATE_DOCS=0
EXTRA=()
while [[ $# -gt 0 ]]; do
  case "$1" in
    --build-dir) BUILD_DIR="$2"; shift 2 ;;
    --out-dir) OUT_DIR="$2"; shift 2 ;;
    --min-time) MIN_TIME="$2"; shift 2 ;;
    --skip-simulate) SKIP_SIMULATE=1; shift ;;
    --update-docs) UPDATE_DOCS=1; shift ;;
    --) shift; EXTRA=("$@"); break ;;
    -h|--help) sed -n '2,19p' "$0"; exit 0 ;;
    *) echo "work_precision.sh: unknown option '$1' (see --help)" >&2; exit 2 ;;
  esac
done

PY=/usr/bin/python3
[[ -x "$PY" ]] || { echo "work_precision.sh: $PY not found" >&2; exit 1; }

# Configure in Release if the build dir is new or not Release; then build (incremental).
build_type=""
[[ -f "$BUILD_DIR/CMakeCache.txt" ]] && build_type="$(sed -n 's/^CMAKE_BUILD_TYPE:[A-Z]*=//p' "$BUILD_DIR/CMakeCache.txt")"
if [[ "$build_type" != "Release" ]]; then
  cmake -S "$ROOT" -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release
fi
targets=(work_precision_bench)
[[ $SKIP_SIMULATE -eq 1 ]] || targets+=(simulate_bench)
# The bench CMakeLists globs bench/*_bench.cpp: re-run CMake so a new file is seen.
cmake "$BUILD_DIR" >/dev/null
cmake --build "$BUILD_DIR" -j2 --target "${targets[@]}"

mkdir -p "$OUT_DIR"
bench_flags=(--benchmark_format=console)
[[ -n "$MIN_TIME" ]] && bench_flags+=("--benchmark_min_time=$MIN_TIME")
bench_flags+=("${EXTRA[@]+"${EXTRA[@]}"}")

echo "== work_precision_bench" >&2
"$BUILD_DIR/bench/work_precision_bench" "${bench_flags[@]}" \
  --benchmark_out_format=json --benchmark_out="$OUT_DIR/work_precision.json"
SIM_JSON=""
if [[ $SKIP_SIMULATE -eq 0 ]]; then
  echo "== simulate_bench" >&2
  "$BUILD_DIR/bench/simulate_bench" "${bench_flags[@]}" \
    --benchmark_out_format=json --benchmark_out="$OUT_DIR/simulate.json"
  SIM_JSON="$OUT_DIR/simulate.json"
fi

# Context for the tables: CPU, git state (others edit core/ concurrently).
CPU_MODEL="$(lscpu | sed -n 's/^Model name: *//p' | head -n1)"
NPROC="$(nproc)"
GIT_REV="$(git -C "$ROOT" rev-parse --short HEAD 2>/dev/null || echo unknown)"
CORE_DIRTY="$(git -C "$ROOT" status --porcelain -- core 2>/dev/null | wc -l)"

PLOT="$OUT_DIR/work_precision.svg"
DOC=""
if [[ $UPDATE_DOCS -eq 1 ]]; then
  PLOT="$ROOT/docs/work_precision.svg"
  DOC="$ROOT/docs/performance.md"
fi
if ! "$PY" -c 'import matplotlib' 2>/dev/null; then
  echo "work_precision.sh: $PY has no matplotlib: skipping the plot (apt-get install python3-matplotlib to get it)" >&2
  PLOT=""
fi

"$PY" - "$OUT_DIR/work_precision.json" "$SIM_JSON" "$OUT_DIR/tables.md" "$DOC" "$PLOT" \
  "$CPU_MODEL" "$NPROC" "$GIT_REV" "$CORE_DIRTY" <<'PY'
import json, math, re, sys, datetime

wp_path, sim_path, tables_path, doc_path, plot_path, cpu_model, nproc, git_rev, core_dirty = sys.argv[1:10]
TARGET = 1e-6

def load(path):
    with open(path) as f:
        return json.load(f)   # Google Benchmark writes NaN, which json accepts

def medians(data):
    """run name (without /repeats:N) -> median aggregate row (or the single run)."""
    rows, singles = {}, {}
    for b in data["benchmarks"]:
        name = re.sub(r"/repeats:\d+$", "", b.get("run_name", b["name"]))
        if b.get("run_type") == "aggregate":
            if b.get("aggregate_name") == "median":
                rows[name] = dict(b)
            elif b.get("aggregate_name") == "cv":
                rows.setdefault(name + "#cv", dict(b))
        elif b.get("error_occurred"):
            rows[name] = dict(b)
        else:
            singles.setdefault(name, []).append(b)
    for name, runs in singles.items():   # no aggregates (repetitions = 1)
        if name not in rows:
            rows[name] = runs[len(runs) // 2]
    out = {}
    for name, row in rows.items():
        if name.endswith("#cv"):
            continue
        row["cv_real"] = rows.get(name + "#cv", {}).get("real_time")
        row["cv_cpu"] = rows.get(name + "#cv", {}).get("cpu_time")
        out[name] = row
    return out

def to_us(row, key):
    scale = {"ns": 1e-3, "us": 1.0, "ms": 1e3, "s": 1e6}[row.get("time_unit", "ns")]
    return row[key] * scale

def fmt_us(x):
    return f"{x:,.0f}" if x >= 100 else f"{x:.1f}"

def fmt_err(x):
    return "n/a" if x is None or (isinstance(x, float) and math.isnan(x)) else f"{x:.2e}"

def cv(x):
    return "" if x is None else f"{100 * x:.1f}%"

lines = []
wp = load(wp_path)
ctx = wp["context"]
stamp = datetime.datetime.now().strftime("%Y-%m-%d %H:%M")
context_line = (f"Measured {stamp} on {cpu_model}, {nproc} CPUs (shared), load average at start "
                f"{', '.join(f'{x:.2f}' for x in ctx.get('load_avg', []))}; git {git_rev}"
                + (f" with {core_dirty} uncommitted change(s) in core/" if core_dirty.strip() not in ("", "0") else "")
                + f"; Google Benchmark library build type: {ctx.get('library_build_type', '?')}.")

# ---------------------------------------------------------------- simulate_bench
sim_block = []
if sim_path:
    sim = medians(load(sim_path))
    sim_block.append(context_line)
    sim_block.append("")
    sim_block.append("| example | case | median wall time (us) | median CPU time (us) | CPU cv | CPU us per simulated s | vs the thesis program (140 us per simulated s) | steps | rhs evals | root evals | events | outcome |")
    sim_block.append("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|")
    for name in sorted(sim):
        m = re.match(r"BM_(ThesisFinal|Climbing)_(.*)$", name)
        if not m:
            continue
        r = sim[name]
        if r.get("error_occurred"):
            sim_block.append(f"| {m.group(1)} | {m.group(2)} | error: {r.get('error_message', '')} | | | | | | | | | |")
            continue
        per_s = to_us(r, "cpu_time") / r["sim_s"] if r.get("sim_s") else float("nan")
        ratio = 140.0 / per_s  # the thesis program's 0.14 ms per simulated second (docs/performance.md, Goals)
        sim_block.append(
            f"| {m.group(1)} | {m.group(2)} | {fmt_us(to_us(r, 'real_time'))} | {fmt_us(to_us(r, 'cpu_time'))} | "
            f"{cv(r['cv_cpu'])} | {fmt_us(per_s)} | {ratio:.2f}x | {r.get('steps', 0):.0f} | {r.get('rhs_evals', 0):.0f} | "
            f"{r.get('root_evals', 0):.0f} | {r.get('events', 0):.0f} | {r.get('label', '')} |")
    for name in sorted(sim):
        if name.startswith("BM_Batch") and not sim[name].get("error_occurred"):
            r = sim[name]
            sim_block.append(f"\n{name}: {r.get('items_per_second', float('nan')):,.0f} simulations/s (wall clock)")

# ---------------------------------------------------------------- work precision
points = []
for name, r in medians(wp).items():
    m = re.match(r"WP_(Cvode|CvodeBdf|Dopri5|Dopri5Coulomb|Tsit5|Tsit5Coulomb|Euler)/(rtol|dt):(.*)$", name)
    if not m:
        continue
    if r.get("error_occurred"):
        points.append(dict(kind=m.group(1), setting=f"{m.group(2)} {m.group(3)}", error=r.get("error_message", "error")))
        continue
    param = r.get("rtol") if m.group(1) != "Euler" else r.get("dt_s")
    points.append(dict(
        kind=m.group(1), param=param,
        setting=(f"rtol {param:.0e}, atol {param * 1e-2:.0e}" if m.group(1) != "Euler" else f"dt {param:.0e} s"),
        real=to_us(r, "real_time"), cpu=to_us(r, "cpu_time"), cv_cpu=r["cv_cpu"],
        err_theta=r.get("err_theta_max"), err_event=r.get("err_first_event"),
        rhs=r.get("rhs_evals"), kind_mismatch=r.get("kind_mismatch", 0) == 1,
        outcome_mismatch=r.get("outcome_mismatch", 0) == 1, label=r.get("label", "")))
points.sort(key=lambda p: (p["kind"], -(p.get("param") or 0)))

NAMES = {"Cvode": "CVODE Adams", "CvodeBdf": "CVODE BDF", "Dopri5": "DOPRI5",
         "Dopri5Coulomb": "DOPRI5, exact Coulomb rail", "Tsit5": "TSIT5",
         "Tsit5Coulomb": "TSIT5, exact Coulomb rail", "Euler": "Euler"}
# A different friction law, measured against its own reference: not compared
# with the others in the derived table.
OWN_REFERENCE = {"Dopri5Coulomb", "Tsit5Coulomb"}
wp_block = [context_line, ""]
wp_block.append("| integrator | setting | median time (us) | median CPU time (us) | CPU cv | err theta_max (rad) | err first event (s) | rhs evals |")
wp_block.append("|---|---|---:|---:|---:|---:|---:|---:|")
any_mismatch = False
for p in points:
    integ = NAMES[p["kind"]]
    if "error" in p:
        wp_block.append(f"| {integ} | {p['setting']} | error: {p['error']} | | | | | |")
        continue
    flag = ""
    if p["kind_mismatch"]:
        flag += " (first event kind differs)"; any_mismatch = True
    if p["outcome_mismatch"]:
        flag += " (outcome differs)"; any_mismatch = True
    wp_block.append(f"| {integ} | {p['setting']} | {fmt_us(p['real'])} | {fmt_us(p['cpu'])} | {cv(p['cv_cpu'])} | "
                    f"{fmt_err(p['err_theta'])} | {fmt_err(p['err_event'])}{flag} | {p['rhs']:.0f} |")
ref_note = ("Reference: CVODE Adams, rtol 1e-12, atol 1e-14 (for the \"exact Coulomb rail\" rows: the same "
            "with simulation.rail_friction_model = \"coulomb\"). Times are medians over the repetitions; "
            "errors and rhs evals are deterministic.")
wp_block += ["", ref_note + ("" if any_mismatch else " Every setting has the reference's first event kind and outcome.")]

def ok(x):
    return x is not None and not (isinstance(x, float) and math.isnan(x))

def fit_slope(xs, ys):
    lx = [math.log10(x) for x in xs]; ly = [math.log10(y) for y in ys]
    mx = sum(lx) / len(lx); my = sum(ly) / len(ly)
    return sum((a - mx) * (b - my) for a, b in zip(lx, ly)) / sum((a - mx) ** 2 for a in lx)

derived = ["", f"**Derived: cost of an error <= {TARGET:g}** (CPU time; wall-time ratio in brackets; "
           "the rhs-evaluation ratio is deterministic, free of timing noise)", ""]
derived.append("| quantity | fastest adaptive setting | its time (us) | fastest Euler setting | its time (us) | Euler / adaptive time | Euler / adaptive rhs evals |")
derived.append("|---|---|---:|---|---:|---:|---:|")
notes = []
good = [p for p in points if "error" not in p]
for key, title in (("err_theta", "theta_max"), ("err_event", "first event time")):
    cv_ok = [p for p in good if p["kind"] != "Euler" and p["kind"] not in OWN_REFERENCE and ok(p[key])
             and p[key] <= TARGET and not p["kind_mismatch"]]
    eu_all = [p for p in good if p["kind"] == "Euler" and ok(p[key]) and p[key] > 0 and not p["kind_mismatch"]]
    eu_ok = [p for p in eu_all if p[key] <= TARGET]
    if not cv_ok:
        derived.append(f"| {title} | none reaches {TARGET:g} | | | | | |")
        continue
    c = dict(min(cv_ok, key=lambda p: p["cpu"]))
    c["setting"] = f"{NAMES[c['kind']]} {c['setting']}"
    if eu_ok:
        e = min(eu_ok, key=lambda p: p["cpu"])
        derived.append(f"| {title} | {c['setting']} | {fmt_us(c['cpu'])} | {e['setting']} | {fmt_us(e['cpu'])} | "
                       f"{e['cpu'] / c['cpu']:,.0f}x [{e['real'] / c['real']:,.0f}x] | {e['rhs'] / c['rhs']:,.0f}x |")
    elif eu_all:
        f = min(eu_all, key=lambda p: p["param"])   # finest Euler step measured
        # First order: err ~ dt, and time ~ number of steps ~ 1/dt.
        dt_need = f["param"] * TARGET / f[key]
        t_need = f["cpu"] * f[key] / TARGET
        t_need_real = f["real"] * f[key] / TARGET
        rhs_need = f["rhs"] * f[key] / TARGET
        slope_err = fit_slope([p["param"] for p in eu_all], [p[key] for p in eu_all]) if len(eu_all) > 1 else float("nan")
        slope_t = fit_slope([p["param"] for p in eu_all], [p["cpu"] for p in eu_all]) if len(eu_all) > 1 else float("nan")
        derived.append(f"| {title} | {c['setting']} | {fmt_us(c['cpu'])} | none measured reaches it; "
                       f"**extrapolated** dt ~ {dt_need:.1e} s | ~{fmt_us(t_need)} (extrapolated) | "
                       f"~{t_need / c['cpu']:,.0f}x [~{t_need_real / c['real']:,.0f}x] (extrapolated) | "
                       f"~{rhs_need / c['rhs']:,.0f}x (extrapolated) |")
        notes.append(f"{title}: no Euler step down to {f['param']:g} s reaches {TARGET:g} (finest: {f[key]:.2e}). "
                     f"Extrapolation from that point assuming first order (error ~ dt, time ~ 1/dt); "
                     f"the least-squares log-log slopes over the {len(eu_all)} Euler points are "
                     f"{slope_err:.2f} for error vs dt and {slope_t:.2f} for time vs dt.")
derived += [""] + [f"- {n}" for n in notes]
wp_block += derived

text = "## simulate_bench\n\n" + "\n".join(sim_block) + "\n\n## work_precision_bench\n\n" + "\n".join(wp_block) + "\n"
with open(tables_path, "w") as f:
    f.write(text)
print(text)

def replace_block(doc, tag, body):
    begin, end = f"<!-- BEGIN {tag} (scripts/work_precision.sh) -->", f"<!-- END {tag} -->"
    i, j = doc.find(begin), doc.find(end)
    if i < 0 or j < i:
        sys.exit(f"work_precision.sh: {doc_path} lacks the markers '{begin}' ... '{end}'")
    return doc[:i + len(begin)] + "\n" + body + "\n" + doc[j:]

if doc_path:
    with open(doc_path) as f:
        doc = f.read()
    if sim_block:
        doc = replace_block(doc, "simulate", "\n".join(sim_block))
    doc = replace_block(doc, "work_precision", "\n".join(wp_block))
    with open(doc_path, "w") as f:
        f.write(doc)
    print(f"updated {doc_path}", file=sys.stderr)

if plot_path:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    matplotlib.rcParams["svg.hashsalt"] = "stepsynth"   # stable ids in the SVG
    fig, axes = plt.subplots(1, 2, figsize=(10, 4.2))
    for ax, key, title in ((axes[0], "err_theta", "theta_max error (rad)"),
                           (axes[1], "err_event", "first event time error (s)")):
        for kind, style in (("Cvode", "o-"), ("CvodeBdf", "v-"), ("Dopri5", "D-"), ("Dopri5Coulomb", "x-"),
                            ("Tsit5", "^-"), ("Tsit5Coulomb", "+-"), ("Euler", "s--")):
            ps = [p for p in good if p["kind"] == kind and ok(p[key]) and p[key] > 0]
            ax.loglog([p["cpu"] for p in ps], [p[key] for p in ps], style,
                      label=f"{NAMES[kind]} (rtol 1e-4..1e-11)" if kind != "Euler" else "explicit Euler (dt 2e-3..1e-5 s)")
        ax.axhline(TARGET, color="grey", lw=0.8, ls=":")
        ax.set_xlabel("median CPU time per simulation (us)")
        ax.set_ylabel(title)
        ax.grid(True, which="both", lw=0.3)
        ax.legend(fontsize=8)
    fig.suptitle("thesis_final work-precision (reference: CVODE rtol 1e-12)")
    fig.tight_layout()
    fig.savefig(plot_path, metadata={"Date": None})
    print(f"wrote {plot_path}", file=sys.stderr)
PY
