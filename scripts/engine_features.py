#!/usr/bin/python3
"""What makes the rigid model and MuJoCo differ: each model feature switched alone.

Issue 26 asks, by measurement, which of the two engines' modelling choices makes their
verdicts differ (docs/physics-crosscheck.md, "What makes the engines differ"). This
script re-judges a fixed set of designs, once per *variant*, each variant changing one
feature of one engine (or the same physical feature in both), everything else at its
default:

- MuJoCo's numerical features (`stepsynth crosscheck --mujoco-option`): its wheels'
  mass and spin inertia (`wheel_mass_fraction`), the tyres' stiffness and damping, the
  drive servo's time constant, MuJoCo's own step (a convergence check, not a feature);
- the rigid model's choices: the speed-servo drive (`robot.traction = "slip"`), the
  impact law (`simulation.impact`) and the corner landing's restitution
  (`simulation.corner_restitution`);
- physics put into both: wheels with MuJoCo's default mass and spin inertia in the rigid
  model too (`[drivetrain] wheel_mass`, `wheel_inertia`), rail friction switched off in
  both (MuJoCo's is a constant mu m g, the rigid model's mu |N_rail|), and the drive a
  speed servo of a declared time constant in both (`drivetrain.servo_time_constant`).

The designs are the agreement benchmark's border designs (`scripts/agreement_benchmark.py
--json FILE`, 192 of them with its defaults) and, with --examples, every examples/*.toml.
Per variant: the outcome agreement (climbed or not in both), the same outcome name, the
median |rigid - MuJoCo climb margin| where both climb, the median |rigid - MuJoCo peak
pitch|, and against the default variant how many verdicts moved in each engine.

  scripts/engine_features.py --designs BENCH.json [--examples] [--variants A,B,...]
                             [--jobs N] [--json OUT] [--limit N]
  scripts/engine_features.py --from-json OUT [OUT...] [--variants A,B,...]

--from-json reports the rows of earlier --json files (a variant's rows from the last file
that has it; the runs are deterministic, so a variant run alone gives the same rows).

Uses the Python module (build/python). About 1-2 s per design and variant on one core.
"""
import argparse
import glob
import json
import math
import multiprocessing
import os
import statistics
import sys
import tomllib

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "build", "python"))
import stepsynth  # noqa: E402
import border_rows  # noqa: E402  (scripts/, beside this file)

# MuJoCo's default wheel: each axle's wheel body takes this share of the robot's mass,
# with a solid sphere's spin inertia 0.4 m r^2 (mujoco/mjcf_export.cpp).
MUJOCO_WHEEL_MASS_FRACTION = 0.005
MUJOCO_WHEEL_INERTIA_FACTOR = 0.4


def wheels_in_both(sc):
    """The rigid model's wheels given MuJoCo's default mass and spin inertia (the export
    then uses the same numbers, so both engines carry identical wheels)."""
    m = stepsynth.simulate(sc, no_mujoco=True, duration=0.001).json["scenario"]["robot"]
    wheel_mass = MUJOCO_WHEEL_MASS_FRACTION * m["mass"]
    sc.setdefault("drivetrain", {})
    sc["drivetrain"]["wheel_mass"] = wheel_mass
    sc["drivetrain"]["wheel_inertia"] = MUJOCO_WHEEL_INERTIA_FACTOR * wheel_mass * m["wheel_radius"] ** 2
    return sc


def set_key(section, key, value):
    def edit(sc):
        sc.setdefault(section, {})[key] = value
        return sc
    return edit


# name: (what it switches, scenario edit or None, MuJoCo options)
VARIANTS = {
    "default": ("every feature at its default", None, {}),
    "mj_light_wheels": ("MuJoCo: wheels 0.05 % of M each, 10x lighter (the rigid model's are massless; "
                        "1e-5 of M makes MuJoCo unstable)", None, {"wheel_mass_fraction": 5e-4}),
    "wheels_in_both": ("both: MuJoCo's default wheels (0.5 % of M per axle, 0.4 m r^2) in the rigid model too",
                       wheels_in_both, {}),
    "mj_tyre_stiff_x10": ("MuJoCo: tyre stiffness 1e6 N/m (default 1e5)", None, {"tyre_stiffness": 1e6}),
    "mj_tyre_soft_x0.3": ("MuJoCo: tyre stiffness 3e4 N/m", None, {"tyre_stiffness": 3e4}),
    "mj_tyre_damping_0.3": ("MuJoCo: tyre damping 0.3 of critical (default 1)", None, {"tyre_damping_ratio": 0.3}),
    "mj_feedforward": ("MuJoCo: the drive servo's command led by its lag at the profile's acceleration "
                       "(MjcfOptions::drive_feedforward = 1; default 0, a pure velocity loop)", None,
                       {"drive_feedforward": 1.0}),
    "mj_servo_0.5ms": ("MuJoCo: drive servo time constant 0.5 ms (default 5 ms)", None, {"drive_time_constant": 0.0005}),
    "mj_servo_1ms": ("MuJoCo: drive servo time constant 1 ms", None, {"drive_time_constant": 0.001}),
    "mj_servo_2ms": ("MuJoCo: drive servo time constant 2 ms", None, {"drive_time_constant": 0.002}),
    "mj_servo_20ms": ("MuJoCo: drive servo time constant 20 ms", None, {"drive_time_constant": 0.02}),
    "mj_step_half": ("MuJoCo: step 5e-5 s (default 1e-4 s; convergence, not a feature)", None, {"timestep": 5e-5}),
    "rigid_slip_drive": ("rigid: speed-servo drive, robot.traction = \"slip\" (MuJoCo's drive)",
                         set_key("robot", "traction", "slip"), {}),
    "slip_and_servo_1ms": ("rigid \"slip\" drive and MuJoCo's servo at 1 ms together",
                           set_key("robot", "traction", "slip"), {"drive_time_constant": 0.001}),
    "rigid_impact_complementarity": ("rigid: impact law \"complementarity\" (default \"frictional\")",
                                     set_key("simulation", "impact", "complementarity"), {}),
    "no_rail_friction": ("both: rail friction 0", set_key("slider", "rail_friction", 0.0), {}),
    "servo_5ms_both": ("both: the drive a 5 ms speed servo declared in the scenario (drivetrain.servo_time_constant "
                       "= 0.005: MuJoCo's default servo, now in the rigid model's flat drive phases too)",
                       set_key("drivetrain", "servo_time_constant", 0.005), {}),
    "servo_2ms_both": ("both: a 2 ms speed servo (drivetrain.servo_time_constant = 0.002)",
                       set_key("drivetrain", "servo_time_constant", 0.002), {}),
    "servo_10ms_both": ("both: a 10 ms speed servo (drivetrain.servo_time_constant = 0.01)",
                        set_key("drivetrain", "servo_time_constant", 0.01), {}),
    "rigid_corner_restitution_0.2": ("rigid: a wheel landing on the corner rebounds at 0.2 of its normal approach "
                                     "speed (simulation.corner_restitution = 0.2, MuJoCo's tyre's median measured "
                                     "by scripts/corner_landing.py; default 0, plastic)",
                                     set_key("simulation", "corner_restitution", 0.2), {}),
    "rigid_corner_landing_held": ("rigid: a driven wheel landing on the corner from the air holds its rims' speed "
                                  "with Coulomb friction (simulation.corner_landing_drive = \"held\"; default "
                                  "\"free\": no tangential impulse)",
                                  set_key("simulation", "corner_landing_drive", "held"), {}),
    "slip_and_corner_landing_held": ("rigid \"slip\" drive and corner_landing_drive = \"held\" together",
                                     lambda sc: set_key("simulation", "corner_landing_drive", "held")(
                                         set_key("robot", "traction", "slip")(sc)), {}),
    "rigid_corner_compliant": ("rigid: a wheel meeting the corner from the air is carried by a compliant tyre "
                               "(simulation.corner_landing = \"compliant\": K = 1e5 N/m, damping ratio 1, "
                               "MuJoCo's tyre; default \"impact\", plastic)",
                               set_key("simulation", "corner_landing", "compliant"), {}),
    "servo_5ms_and_corner_compliant": ("both: the 5 ms speed servo (servo_5ms_both), and the rigid model's "
                                       "compliant corner landing",
                                       lambda sc: set_key("simulation", "corner_landing", "compliant")(
                                           set_key("drivetrain", "servo_time_constant", 0.005)(sc)), {}),
    "servo_5ms_and_compliant_tyre_1e6_both": ("both: the 5 ms servo, the rigid compliant corner landing, and a 10x "
                                              "stiffer tyre in both engines (simulation.corner_tyre_stiffness and "
                                              "MuJoCo's tyre_stiffness = 1e6 N/m)",
                                              lambda sc: set_key("simulation", "corner_tyre_stiffness", 1e6)(
                                                  set_key("simulation", "corner_landing", "compliant")(
                                                      set_key("drivetrain", "servo_time_constant", 0.005)(sc))),
                                              {"tyre_stiffness": 1e6}),
    "servo_5ms_and_compliant_tyre_3e4_both": ("both: as above with a 0.3x tyre in both engines (3e4 N/m)",
                                              lambda sc: set_key("simulation", "corner_tyre_stiffness", 3e4)(
                                                  set_key("simulation", "corner_landing", "compliant")(
                                                      set_key("drivetrain", "servo_time_constant", 0.005)(sc))),
                                              {"tyre_stiffness": 3e4}),
    "servo_5ms_and_compliant_smoothing_0.001": ("both: the 5 ms servo, and the rigid compliant corner landing with "
                                                "its friction smoothed 10x less (simulation.corner_tyre_slip_smoothing "
                                                "= 0.001 m/s, default 0.01)",
                                                lambda sc: set_key("simulation", "corner_tyre_slip_smoothing", 0.001)(
                                                    set_key("simulation", "corner_landing", "compliant")(
                                                        set_key("drivetrain", "servo_time_constant", 0.005)(sc))),
                                                {}),
    "slip_and_corner_restitution_0.2": ("rigid \"slip\" drive and corner restitution 0.2 together",
                                        lambda sc: set_key("simulation", "corner_restitution", 0.2)(
                                            set_key("robot", "traction", "slip")(sc)), {}),
}


def finite(x):
    return x is not None and not (isinstance(x, float) and math.isnan(x))


def judge(task):
    """One design in one variant: both engines' outcome, climb margin and peak pitch."""
    variant, label, sc = task
    _, edit, mj = VARIANTS[variant]
    sc = json.loads(json.dumps(sc))
    try:
        if edit is not None:
            sc = edit(sc)
        c = stepsynth.crosscheck(sc, mujoco_options=mj).json
    except (stepsynth.InputError, stepsynth.Error) as e:
        return {"variant": variant, "design": label, "error": str(e)}
    out = {"variant": variant, "design": label}
    for engine in ("rigid", "mujoco"):
        v = c[engine]
        out[engine] = v["outcome"]
        out[engine + "_margin"] = v["margins"].get("climb_margin")
        out[engine + "_theta_max"] = v["peaks"].get("theta_max")
    return out


def load_designs(args):
    designs = []
    if args.designs:
        with open(args.designs) as f:
            for i, row in enumerate(json.load(f)):
                label = f"{row['robot']}, {row['drive']}, {1e3 * row['offset']:.0f} mm, #{i}"
                designs.append(("border", label, row["scenario"]))
    if args.examples:
        for path in sorted(glob.glob(os.path.join(ROOT, "examples", "*.toml"))):
            with open(path, "rb") as f:
                designs.append(("example", os.path.basename(path)[:-5], tomllib.load(f)))
    return designs[: args.limit] if args.limit else designs


def climbed(outcome):
    return outcome == "climbed"


def summary(rows, base):
    ok = [r for r in rows if "error" not in r]
    n = len(ok)
    if n == 0:
        return None
    agree = sum(climbed(r["rigid"]) == climbed(r["mujoco"]) for r in ok)
    same = sum(r["rigid"] == r["mujoco"] for r in ok)
    both = [abs(r["rigid_margin"] - r["mujoco_margin"]) * 1e3 for r in ok
            if climbed(r["rigid"]) and climbed(r["mujoco"]) and finite(r["rigid_margin"]) and finite(r["mujoco_margin"])]
    pitch = [abs(r["rigid_theta_max"] - r["mujoco_theta_max"]) * 180 / math.pi for r in ok
             if finite(r["rigid_theta_max"]) and finite(r["mujoco_theta_max"])]
    moved_rigid = moved_mujoco = 0
    for r in ok:
        b = base.get(r["design"])
        if b is None or "error" in b:
            continue
        moved_rigid += climbed(r["rigid"]) != climbed(b["rigid"])
        moved_mujoco += climbed(r["mujoco"]) != climbed(b["mujoco"])
    return {"n": n, "errors": len(rows) - n + sum(r["mujoco"] == "solver_failure" for r in ok), "rigid_climbs": sum(climbed(r["rigid"]) for r in ok),
            "mujoco_climbs": sum(climbed(r["mujoco"]) for r in ok), "agree": agree, "same_outcome": same,
            "both_climbed": len(both), "median_margin_diff_mm": statistics.median(both) if both else None,
            "median_pitch_diff_deg": statistics.median(pitch) if pitch else None,
            "moved_rigid": moved_rigid, "moved_mujoco": moved_mujoco}


def fmt(x, spec):
    return "-" if x is None else format(x, spec)


def report(results, kinds, variants):
    for kind in kinds:
        rows_of = {v: [r for r in results if r["kind"] == kind and r["variant"] == v] for v in variants}
        base = {r["design"]: r for r in rows_of.get("default", [])}
        print(f"\n{kind} designs:\n")
        print("| variant | designs | rigid climbs | MuJoCo climbs | climbed-or-not agree | same outcome | both climbed "
              "| median abs margin diff mm | median abs pitch-peak diff deg | verdicts moved vs default: rigid / MuJoCo |")
        print("|---|---|---|---|---|---|---|---|---|---|")
        for v in variants:
            s = summary(rows_of[v], base)
            if s is None:
                print(f"| {v} | 0 | | | | | | | | |")
                continue
            err = f" ({s['errors']} errors or MuJoCo failures)" if s["errors"] else ""
            print(f"| {v} | {s['n']}{err} | {s['rigid_climbs']} | {s['mujoco_climbs']} | {s['agree']} "
                  f"({100.0 * s['agree'] / s['n']:.1f} %) | {s['same_outcome']} | {s['both_climbed']} "
                  f"| {fmt(s['median_margin_diff_mm'], '.2f')} | {fmt(s['median_pitch_diff_deg'], '.2f')} "
                  f"| {s['moved_rigid']} / {s['moved_mujoco']} |")
        if kind == "example":
            print("\nper example (rigid / MuJoCo outcome, climb margin mm):\n")
            print("| example | " + " | ".join(variants) + " |")
            print("|---|" + "---|" * len(variants))
            for design in sorted(base):
                cells = []
                for v in variants:
                    r = next((r for r in rows_of[v] if r["design"] == design), None)
                    if r is None or "error" in r:
                        cells.append("error" if r else "-")
                        continue
                    short = {"climbed": "C", "flipped_forward": "FF", "flipped_backward": "FB", "fell_back": "FB*",
                             "front_blocked": "B", "rear_blocked": "RB", "timeout": "T"}
                    cells.append(f"{short.get(r['rigid'], r['rigid'])}/{short.get(r['mujoco'], r['mujoco'])} "
                                 f"{fmt(r['mujoco_margin'] and 1e3 * r['mujoco_margin'], '+.1f')}")
                print(f"| {design} | " + " | ".join(cells) + " |")
    print("\nvariants:")
    for v in variants:
        print(f"- {v}: {VARIANTS[v][0]}")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--designs", help="the agreement benchmark's --json file")
    ap.add_argument("--examples", action="store_true", help="also every examples/*.toml")
    ap.add_argument("--variants", default=",".join(VARIANTS), help="comma-separated (default: all)")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--limit", type=int, default=0, help="only the first N designs")
    ap.add_argument("--json", help="write every judged row here")
    ap.add_argument("--from-json", nargs="+", help="report earlier --json files instead of running")
    args = ap.parse_args()
    variants = args.variants.split(",")
    for v in variants:
        if v not in VARIANTS:
            sys.exit(f"unknown variant '{v}' (known: {', '.join(VARIANTS)})")
    if "default" not in variants:
        variants.insert(0, "default")
    if args.from_json:
        found = {}
        for path in args.from_json:
            with open(path) as f:
                rows = json.load(f)
            for v in {r["variant"] for r in rows}:
                found[v] = [r for r in rows if r["variant"] == v]
        variants = [v for v in variants if v in found]
        results = [r for v in variants for r in found[v]]
        report(results, [k for k in ("border", "example") if any(r["kind"] == k for r in results)], variants)
        return
    designs = load_designs(args)
    if not designs:
        sys.exit("no designs: give --designs FILE and/or --examples")
    tasks = [(v, label, sc) for v in variants for (_, label, sc) in designs]
    kinds_of = {label: kind for (kind, label, _) in designs}
    results = []
    with multiprocessing.Pool(args.jobs) as pool:
        for i, r in enumerate(pool.imap(judge, tasks, chunksize=4), 1):
            r["kind"] = kinds_of[r["design"]]
            results.append(r)
            if i % 50 == 0 or i == len(tasks):
                print(f"{i} of {len(tasks)} runs", file=sys.stderr)
    report(results, [k for k in ("border", "example") if any(d[0] == k for d in designs)], variants)
    if args.json:
        border_rows.write_json(args.json, results)


if __name__ == "__main__":
    main()
