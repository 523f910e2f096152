#!/usr/bin/python3
"""Mutation run over the example scenarios and problems (issue 14).

Mutates examples/*.toml and examples/problems/*.toml (numbers to extremes, NaN,
negative or huge; types swapped; keys dropped, duplicated or unknown; units
garbled; files truncated), runs `stepsynth simulate` on each scenario and
`stepsynth optimise` with a tiny budget on each problem, each with a timeout,
and reports what a hostile user must never see:

  SIGNAL    the program died of a signal (crash, abort, sanitizer)
  TIMEOUT   it ran longer than --timeout seconds (default 15)
  HIDDEN    exit 0 with a result that hides a failure: a failed run whose
            margins print OK, bad_alloc as a result, NaN accepted as input,
            `climbed` with the tip or nose margin violated, non-finite numbers in a result
            that claims success, a verified answer with no evaluation...
  BADERROR  exit 2 without the one-line "stepsynth: error:" message, or with
            a file written
  SUSPECT   exit 0, `climbed` with the travel margin violated (listed: a
            margin is reported, not enforced, by simulate). A climb with a
            negative traction margin must carry the warning traction_exceeded
            (else HIDDEN); negative clearances on a climb are a wheel that
            touched the corner and rolled over it, not listed.
  EXIT1     exit 1 (listed: may be legitimate, e.g. out of memory)

  /usr/bin/python3 scripts/mutate.py --stepsynth build/stepsynth --cases 3000 --jobs 2
Findings go to OUT/findings.jsonl with the mutated input of each in OUT/cases/.
Exit status 1 if any SIGNAL, TIMEOUT, HIDDEN or BADERROR was found.
"""
import argparse
import concurrent.futures
import json
import math
import os
import random
import re
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
EXAMPLES = ROOT / "examples"

EXTREME_NUMBERS = ["0", "-0.0", "-1", "-1e-12", "1e-300", "1e-9", "1e308", "-1e308", "1e9",
                   "2147483647", "2147483648", "4294967297", "9223372036854775807",
                   "-9223372036854775808", "nan", "+inf", "-inf", "0.0", "1e-14", "1e15"]
GARBLED_UNITS = ["m m", "i n", "xyz", "", "lb lb", "in/", "deg deg", "1", "m/s/s/s", "kg*m",
                 "K", "%", "mm!", "g g", "inch es"]
SWAPPED_VALUES = ['"abc"', "true", "false", "[1, 2]", "{ a = 1 }", "5", '"5 s"',
                  "1979-05-27", '"10"', "[]", '""', "-3", '"nan m"', "[[1], [2]]"]
KEY_LINE = re.compile(r'^(\s*)("?[A-Za-z0-9_.]+"?)(\s*=\s*)(.+?)\s*(#.*)?$')
NUMBER = re.compile(r'[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?')


def key_lines(lines):
    return [i for i, l in enumerate(lines) if KEY_LINE.match(l) and not l.lstrip().startswith("#")]


def replace_value(line, new_value):
    m = KEY_LINE.match(line)
    return f"{m.group(1)}{m.group(2)}{m.group(3)}{new_value}"


def mutate_number(rng, line):
    m = KEY_LINE.match(line)
    value = m.group(4)
    nums = list(NUMBER.finditer(value))
    if not nums:
        return replace_value(line, rng.choice(EXTREME_NUMBERS)), "number"
    n = rng.choice(nums)
    new = rng.choice(EXTREME_NUMBERS)
    if value.startswith('"') and new in ("nan", "+inf", "-inf"):
        new = new.lstrip("+")
    return replace_value(line, value[:n.start()] + new + value[n.end():]), f"number->{new}"


def mutate_unit(rng, line):
    value = KEY_LINE.match(line).group(4)
    m = re.match(r'"\s*([-+0-9.eE]+)\s*([^"]*)"', value)
    if not m:
        return mutate_number(rng, line)
    unit = rng.choice(GARBLED_UNITS)
    return replace_value(line, f'"{m.group(1)} {unit}"'), f"unit->{unit!r}"


def mutate_once(rng, lines):
    """One mutation of the file's lines in place; returns its description."""
    keys = key_lines(lines)
    op = rng.choice(["number", "number", "number", "unit", "swap", "drop", "dup", "unknown",
                     "table", "truncate"])
    if not keys or op == "truncate":
        text = "\n".join(lines)
        cut = rng.randrange(len(text) + 1)
        lines[:] = text[:cut].split("\n")
        return f"truncate@{cut}"
    i = rng.choice(keys)
    key = KEY_LINE.match(lines[i]).group(2)
    table = next((l.split("#")[0].strip().strip("[]") for l in reversed(lines[:i])
                  if l.strip().startswith("[")), "")
    key = f"{table}.{key}" if table else key
    if op == "number":
        lines[i], what = mutate_number(rng, lines[i])
    elif op == "unit":
        lines[i], what = mutate_unit(rng, lines[i])
    elif op == "swap":
        new = rng.choice(SWAPPED_VALUES)
        lines[i], what = replace_value(lines[i], new), f"type->{new}"
    elif op == "drop":
        del lines[i]
        what = "dropped"
    elif op == "dup":
        lines.insert(i + 1, lines[i])
        what = "duplicated"
    elif op == "unknown":
        lines.insert(i + 1, "no_such_key_x = 1")
        what = "unknown key after"
    else:
        tables = [j for j, l in enumerate(lines) if l.strip().startswith("[")]
        if not tables:
            return mutate_once(rng, lines)
        j = rng.choice(tables)
        header = lines[j].strip()
        if rng.random() < 0.5:
            del lines[j]
            return f"table dropped: {header}"
        lines.append(lines[j])
        return f"table duplicated: {header}"
    return f"{key}: {what}"


def make_case(rng, sources):
    kind, src = rng.choice(sources)
    lines = src.read_text().split("\n")
    what = [mutate_once(rng, lines) for _ in range(rng.choice([1, 1, 1, 2, 3]))]
    return kind, src, "\n".join(lines), what


def finite_all(x):
    if isinstance(x, float):
        return math.isfinite(x)
    if x is None:
        return False
    if isinstance(x, dict):
        return all(finite_all(v) for v in x.values())
    if isinstance(x, list):
        return all(finite_all(v) for v in x)
    return True


def judge_simulate(out_json, stdout, what):
    try:
        r = json.loads(out_json.read_text())
    except Exception as e:  # noqa: BLE001
        return "HIDDEN", f"exit 0 but the JSON does not read back: {e}"
    outcome, message = r.get("outcome"), r.get("message", "")
    margins = r.get("margins", {})
    if "bad_alloc" in message:
        return "HIDDEN", "bad_alloc reported as a result"
    if outcome == "solver_failure" and re.search(r"\bOK\b", stdout):
        return "HIDDEN", f"solver_failure with margins printed OK: {message[:120]}"
    if outcome == "climbed":
        unknown = [k for k, v in margins.items() if v is None]
        if unknown:
            return "HIDDEN", f"climbed with margins unknown: {unknown}"
        # A violated tip or nose margin means the robot went over: not a climb.
        over = [k for k in ("tip_margin", "nose_margin")
                if isinstance(margins.get(k), float) and margins[k] < 0]
        if over:
            return "HIDDEN", f"climbed with {over} violated"
        # A climb the tyres cannot drive must say so (warning traction_exceeded).
        warned = {w.get("kind") for w in r.get("warnings", [])}
        traction = margins.get("traction_margin")
        if isinstance(traction, float) and traction < 0 and "traction_exceeded" not in warned:
            return "HIDDEN", f"climbed with traction_margin {traction:.3g} and no traction_exceeded warning"
        # Negative clearances on a climb are a wheel that touched the corner and
        # rolled over it (MODEL.md: negative when touched); anything else is listed.
        explained = {"traction_margin", "climb_margin", "front_clearance", "rear_clearance"}
        violated = [k for k, v in margins.items() if isinstance(v, float) and v < 0 and k not in explained]
        if violated:
            return "SUSPECT", f"climbed with {violated} violated"
        if not finite_all(r.get("peaks", {})):
            return "HIDDEN", "climbed with non-finite peaks"
    if any("nan" in w for w in what):
        return "HIDDEN", "a NaN in the input was accepted"
    return None, None


def judge_optimise(out_json, what):
    try:
        a = json.loads(out_json.read_text())
    except Exception as e:  # noqa: BLE001
        return "HIDDEN", f"exit 0 but the JSON does not read back: {e}"
    if a.get("verified") and not a.get("evaluations"):
        return "HIDDEN", "verified with no evaluation"
    if "nan" in str(a.get("verdict", "")).lower():
        return "HIDDEN", f"NaN in the verdict: {a.get('verdict', '')[:120]}"
    if a.get("feasible") and not all(finite_all(c.get("value")) for c in a.get("constraints", [])):
        return "HIDDEN", "feasible with a non-finite constraint"
    if any("nan" in w for w in what):
        return "HIDDEN", "a NaN in the input was accepted"
    return None, None


# The tiny optimise budget of every problem case, by [solver] key. A key the
# case gives a new value keeps it (its reading is what the case tests); a key
# the case dropped, or never touched, gets the tiny value, so that a dropped
# budget key (falling back to the default of hundreds of evaluations) does not
# turn into a timeout.
TINY_BUDGET = {"max_evaluations": ["--max-evaluations", "8"], "starts": ["--starts", "1"],
               "threads": ["--threads", "1"]}


def tiny_budget_flags(what):
    flags = []
    for key, flag in TINY_BUDGET.items():
        changed = any(w.startswith(f"solver.{key}:") and not w.endswith(": dropped") for w in what)
        if not changed:
            flags += flag
    return flags


def run_case(args, index, kind, src, text, what):
    work = Path(tempfile.mkdtemp(prefix=f"case{index}_", dir=args.scratch))
    try:
        shutil.copytree(EXAMPLES, work / "examples")
        out = work / "out"
        out.mkdir()
        if kind == "scenario":
            case = work / "examples" / src.name
            case.write_text(text)
            cmd = [args.stepsynth, "simulate", str(case), "--json", str(out / "r.json")]
        else:
            case = work / "examples" / "problems" / src.name
            case.write_text(text)
            question = "min-accel" if "min_accel" in src.name else "shortest-slider"
            cmd = [args.stepsynth, "optimise", question, str(case), "--quiet",
                   "--json", str(out / "r.json"), "--max-time", "5"]
            cmd += tiny_budget_flags(what)
        t0 = time.monotonic()
        try:
            p = subprocess.run(cmd, capture_output=True, text=True, timeout=args.timeout,
                               errors="replace")
        except subprocess.TimeoutExpired:
            return dict(cls="TIMEOUT", detail=f"> {args.timeout} s"), text
        seconds = time.monotonic() - t0
        rc, stderr = p.returncode, p.stderr.strip()
        written = sorted(f.name for f in out.iterdir())
        finding = None
        if rc < 0 or rc >= 128:
            finding = ("SIGNAL", f"rc {rc}: {stderr[-300:]}")
        elif rc == 2:
            if len(stderr.splitlines()) != 1 or not stderr.startswith("stepsynth: error:"):
                finding = ("BADERROR", f"stderr: {stderr[:300]!r}")
            elif written:
                finding = ("BADERROR", f"exit 2 but wrote {written}")
        elif rc == 1:
            finding = ("EXIT1", stderr[:300])
        elif rc == 0:
            judged = (judge_simulate(out / "r.json", p.stdout, what) if kind == "scenario"
                      else judge_optimise(out / "r.json", what))
            if judged[0]:
                finding = judged
        else:
            finding = ("BADERROR", f"unexpected exit {rc}: {stderr[:300]}")
        if finding:
            return dict(cls=finding[0], detail=finding[1], rc=rc, seconds=round(seconds, 2)), text
        return dict(cls=f"OK (exit {rc})", rc=rc, seconds=round(seconds, 2)), None
    finally:
        shutil.rmtree(work, ignore_errors=True)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--stepsynth", default=str(ROOT / "build" / "stepsynth"))
    ap.add_argument("--cases", type=int, default=3000)
    ap.add_argument("--problem-fraction", type=float, default=0.25,
                    help="share of cases that mutate a problem file (slower: optimise)")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--timeout", type=float, default=15.0)
    ap.add_argument("--out", default="/tmp/stepsynth_mutate")
    args = ap.parse_args()
    out = Path(args.out)
    shutil.rmtree(out, ignore_errors=True)
    (out / "cases").mkdir(parents=True)
    args.scratch = str(out / "scratch")
    os.makedirs(args.scratch)
    rng = random.Random(args.seed)
    scenarios = [("scenario", p) for p in sorted(EXAMPLES.glob("*.toml"))]
    problem_files = [("problem", p) for p in sorted((EXAMPLES / "problems").glob("*.toml"))
                     if p.name != "compare.toml"]
    cases = []
    for i in range(args.cases):
        pool = problem_files if rng.random() < args.problem_fraction else scenarios
        cases.append((i,) + make_case(rng, pool))

    counts, t0 = {}, time.monotonic()
    with open(out / "findings.jsonl", "w") as findings, \
         concurrent.futures.ThreadPoolExecutor(args.jobs) as ex:
        futures = {ex.submit(run_case, args, *c): c for c in cases}
        for n, fut in enumerate(concurrent.futures.as_completed(futures), 1):
            index, kind, src, _, what = futures[fut]
            result, text = fut.result()
            counts[result["cls"]] = counts.get(result["cls"], 0) + 1
            if text is not None:
                name = f"{index:05d}_{result['cls']}_{src.name}"
                (out / "cases" / name).write_text(text)
                findings.write(json.dumps(dict(case=name, source=str(src.relative_to(ROOT)),
                                               mutations=what, **result)) + "\n")
                findings.flush()
            if n % 250 == 0:
                print(f"{n}/{len(cases)} cases, {time.monotonic() - t0:.0f} s: {counts}", flush=True)
    print(f"done: {len(cases)} cases in {time.monotonic() - t0:.0f} s: {counts}")
    print(f"findings: {out / 'findings.jsonl'}")
    bad = sum(counts.get(c, 0) for c in ("SIGNAL", "TIMEOUT", "HIDDEN", "BADERROR"))
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
