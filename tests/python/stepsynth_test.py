"""The Python module against the CLI (ctest python_module: /usr/bin/python3 with
PYTHONPATH=<build>/python, STEPSYNTH_CLI the program, STEPSYNTH_SOURCE_DIR the tree)."""

import json
import math
import os
import signal
import subprocess
import sys
import tempfile
import time
import tomllib
import unittest

import numpy as np

import stepsynth

SOURCE = os.environ.get("STEPSYNTH_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
CLI = os.environ.get("STEPSYNTH_CLI", "stepsynth")
CLIMBING = os.path.join(SOURCE, "examples", "climbing.toml")
THESIS_FINAL = os.path.join(SOURCE, "examples", "thesis_final.toml")


def cli(*args):
    """Runs the program; returns (exit code, stdout, stderr)."""
    p = subprocess.run([CLI, *args], capture_output=True, text=True, timeout=600)
    return p.returncode, p.stdout, p.stderr


def cli_error(*args):
    code, _, err = cli(*args)
    assert code == 2, (code, err)
    prefix = "stepsynth: error: "
    assert err.startswith(prefix), err
    return err[len(prefix):].strip()


class Simulate(unittest.TestCase):
    def test_example_equals_the_cli_json(self):
        r = stepsynth.simulate(CLIMBING, no_mujoco=True)
        self.assertEqual(r.outcome, "climbed")
        self.assertTrue(r.climbed)
        code, out, _ = cli("simulate", CLIMBING, "--no-mujoco", "--json", "-")
        self.assertEqual(code, 0)
        self.assertEqual(r.json, json.loads(out))
        self.assertGreater(r.margins["climb_margin"], 0.0)
        self.assertEqual(list(r.trajectory)[0], "t")
        self.assertEqual(tuple(r.trajectory), stepsynth.TRAJECTORY_COLUMNS)
        n = len(r.trajectory["t"])
        self.assertGreater(n, 100)
        for name, column in r.trajectory.items():
            self.assertIsInstance(column, np.ndarray)
            self.assertEqual(len(column), n, name)
        self.assertEqual(r.trajectory["theta"].dtype, np.float64)
        self.assertTrue(np.all(np.diff(r.trajectory["t"]) >= 0))
        self.assertIn(r.trajectory["phase"][0], {"BOTH_DOWN"})
        kinds = [e["kind"] for e in r.events]
        self.assertTrue(kinds, "a climb has events")
        self.assertIn("scenario: climbing", r.text)
        self.assertIsNone(r.mujoco_check)

    def test_mujoco_opinion_on_a_climb(self):
        r = stepsynth.simulate(CLIMBING)
        self.assertIsNotNone(r.mujoco_check)
        self.assertIn("engine", r.mujoco_check)
        self.assertIn("second opinion", r.text)

    def test_overrides_by_key_with_units_and_by_option_name(self):
        base = stepsynth.simulate(THESIS_FINAL, no_mujoco=True)
        r = stepsynth.simulate(THESIS_FINAL, no_mujoco=True, duration=1.5, rate=50, **{"slider.mass": "300 g"})
        self.assertAlmostEqual(r.scenario["slider"]["mass"], 0.3, places=12)
        self.assertEqual(r.scenario["simulation"]["duration"], 1.5)
        self.assertEqual(r.scenario["simulation"]["sample_rate"], 50)
        self.assertNotEqual(r.json["trajectory"]["theta"], base.json["trajectory"]["theta"])
        # section__key is section.key
        r2 = stepsynth.simulate(THESIS_FINAL, no_mujoco=True, duration=1.5, rate=50, slider__mass=0.3)
        self.assertEqual(r2.json, r.json)

    def test_a_dict_scenario_equals_its_file(self):
        with open(CLIMBING, "rb") as f:
            doc = tomllib.load(f)
        from_dict = stepsynth.simulate(doc, no_mujoco=True)
        from_file = stepsynth.simulate(CLIMBING, no_mujoco=True)
        self.assertEqual(from_dict.json, from_file.json)
        doc["slider"]["mass"] = "1 kg"
        changed = stepsynth.simulate(doc, no_mujoco=True)
        self.assertEqual(changed.scenario["slider"]["mass"], 1.0)
        self.assertNotEqual(changed.margins, from_file.margins)

    def test_a_bad_value_raises_the_cli_message(self):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "bad.toml")
            with open(CLIMBING) as f:
                text = f.read().replace("stiffness = 149.12", "stiffness = nan")
            with open(path, "w") as f:
                f.write(text)
            expected = cli_error("simulate", path)
            with self.assertRaises(stepsynth.InputError) as caught:
                stepsynth.simulate(path)
            self.assertEqual(str(caught.exception), expected)
            self.assertIn("slider.stiffness", expected)
            self.assertIsInstance(caught.exception, ValueError)

    def test_a_missing_file_and_a_bad_override_raise(self):
        missing = os.path.join(SOURCE, "no_such_scenario.toml")
        with self.assertRaises(stepsynth.InputError) as caught:
            stepsynth.simulate(missing)
        self.assertEqual(str(caught.exception), cli_error("simulate", missing))
        with self.assertRaisesRegex(stepsynth.InputError, r"slider\.mass.*> 0"):
            stepsynth.simulate(CLIMBING, **{"slider.mass": -1})
        with self.assertRaisesRegex(stepsynth.InputError, "unknown key"):
            stepsynth.simulate(CLIMBING, **{"slider.mas": 1})
        with self.assertRaisesRegex(stepsynth.InputError, "override speed: unknown"):
            stepsynth.simulate(CLIMBING, speed=1)
        with self.assertRaisesRegex(stepsynth.InputError, "cannot be a scenario value"):
            stepsynth.simulate(CLIMBING, **{"slider.mass": object()})


class Robustness(unittest.TestCase):
    def test_equals_the_cli_json(self):
        args = dict(samples=6, seed=3, threads=1)
        r = stepsynth.robustness(CLIMBING, **args)
        code, out, err = cli("robustness", CLIMBING, "--samples", "6", "--seed", "3", "--threads", "1",
                             "--quiet", "--json", "-")
        self.assertEqual(code, 0, err)
        self.assertEqual(r.json, json.loads(out))
        self.assertIn("P(climbed)", r.text)
        # threads do not change the answer
        self.assertEqual(stepsynth.robustness(CLIMBING, samples=6, seed=3, threads=2).json, r.json)

    def test_bad_options_raise_the_cli_message(self):
        with self.assertRaises(stepsynth.InputError) as caught:
            stepsynth.robustness(CLIMBING, samples=4, mujoco=5)
        self.assertEqual(str(caught.exception),
                         cli_error("robustness", CLIMBING, "--samples", "4", "--mujoco", "5"))
        with self.assertRaisesRegex(stepsynth.InputError, "--map"):
            stepsynth.robustness(CLIMBING, samples=4, map="step.gap,nothing")

    def test_ctrl_c_stops_the_run_and_raises_keyboard_interrupt(self):
        # A child process: SIGINT goes to its main thread while the C++ run is
        # on the worker; the stop request ends the run at the next batch.
        code = ("import sys, time, stepsynth\n"
                "print('start', flush=True)\n"
                "t = time.monotonic()\n"
                "try:\n"
                "    stepsynth.robustness(sys.argv[1], samples=2000000, threads=1)\n"
                "except KeyboardInterrupt:\n"
                "    print('interrupted %.2f' % (time.monotonic() - t), flush=True)\n")
        p = subprocess.Popen([sys.executable, "-c", code, CLIMBING], stdout=subprocess.PIPE, text=True,
                             env=dict(os.environ))
        self.assertEqual(p.stdout.readline().strip(), "start")
        time.sleep(1.5)
        sent = time.monotonic()
        p.send_signal(signal.SIGINT)
        out, _ = p.communicate(timeout=60)
        self.assertLess(time.monotonic() - sent, 30.0)
        self.assertTrue(out.startswith("interrupted"), out)
        self.assertEqual(p.returncode, 0)


def without(d, *keys):
    """The dict without the keys that hold wall times."""
    return {k: v for k, v in d.items() if k not in keys}


class Sensitivities(unittest.TestCase):
    def test_equals_the_cli_json(self):
        r = stepsynth.sensitivities(CLIMBING, wrt=["step.gap", "slider.mass"])
        code, out, err = cli("sensitivities", CLIMBING, "--wrt", "step.gap,slider.mass", "--json", "-")
        self.assertEqual(code, 0, err)
        self.assertEqual(without(r.json, "seconds"), without(json.loads(out), "seconds"))
        self.assertEqual([k["key"] for k in r["keys"]], ["step.gap", "slider.mass"])
        g = r["outputs"]["climb_margin"]["gradient"]
        self.assertEqual(set(g), {"step.gap", "slider.mass"})
        self.assertTrue(all(isinstance(v, float) for v in g.values()), g)
        self.assertEqual(len(r["event_sequence"]), len([e for e in stepsynth.simulate(CLIMBING, no_mujoco=True).events]))
        self.assertIn("Which key moves each margin most", r.text)

    def test_an_override_moves_the_margin_by_its_gradient(self):
        # First order: the margin at gap + 0.1 mm is the margin plus 0.1 mm times the gradient.
        base = stepsynth.sensitivities(CLIMBING, wrt=["step.gap"])
        m0 = base["outputs"]["climb_margin"]["value"]
        dm = base["outputs"]["climb_margin"]["gradient"]["step.gap"]
        gap = base["keys"][0]["value"]
        moved = stepsynth.simulate(CLIMBING, no_mujoco=True, rate=0, **{"step.gap": gap + 1e-4})
        self.assertAlmostEqual(moved.margins["climb_margin"], m0 + dm * 1e-4, delta=2e-3 * abs(dm * 1e-4) + 1e-8)

    def test_an_unknown_key_raises_the_cli_message(self):
        with self.assertRaises(stepsynth.InputError) as caught:
            stepsynth.sensitivities(CLIMBING, wrt=["slider.mas"])
        self.assertEqual(str(caught.exception), cli_error("sensitivities", CLIMBING, "--wrt", "slider.mas"))


class Reliability(unittest.TestCase):
    def test_equals_the_cli_json(self):
        r = stepsynth.reliability(CLIMBING, max_iterations=6)
        code, out, err = cli("robustness", CLIMBING, "--form", "--form-max-iterations", "6", "--json", "-")
        self.assertEqual(code, 0, err)
        self.assertEqual(without(r.json, "wall_time_s"), without(json.loads(out), "wall_time_s"))
        self.assertEqual(r["kind"], "reliability")
        self.assertAlmostEqual(r["failure_probability"], 0.5 * math.erfc(r["beta"] / math.sqrt(2)), places=12)
        importance = sum(i["importance"] for i in r["inputs"] if not i["held"])
        self.assertAlmostEqual(importance, 1.0, places=9)
        self.assertIn("beta", r.text)

    def test_monte_carlo_of_the_same_rule(self):
        r = stepsynth.reliability(CLIMBING, max_iterations=2, samples=8, seed=3, threads=1)
        mc = r["monte_carlo"]
        self.assertEqual((mc["samples"], mc["seed"]), (8, 3))
        self.assertLessEqual(mc["wilson95"][0], mc["probability"])
        self.assertLessEqual(mc["probability"], mc["wilson95"][1])

    def test_importance_sampling_beside_form(self):
        r = stepsynth.reliability(CLIMBING, max_iterations=4, importance_samples=16, seed=2, threads=1)
        code, out, err = cli("robustness", CLIMBING, "--form", "--form-max-iterations", "4", "--importance-samples",
                             "16", "--seed", "2", "--threads", "1", "--json", "-")
        self.assertEqual(code, 0, err)
        self.assertEqual(without(r["importance_sampling"], "wall_time_s"),
                         without(json.loads(out)["importance_sampling"], "wall_time_s"))
        im = r["importance_sampling"]
        self.assertEqual((im["samples"], im["seed"]), (16, 2))
        self.assertLessEqual(im["interval95"][0], im["probability"])
        self.assertLessEqual(im["probability"], im["interval95"][1])
        self.assertIn("importance sampling", r.text)

    def test_a_bad_rule_raises_the_cli_message(self):
        with self.assertRaises(stepsynth.InputError) as caught:
            stepsynth.reliability(CLIMBING, rule="clean")
        self.assertEqual(str(caught.exception), cli_error("robustness", CLIMBING, "--form", "--form-rule", "clean"))


class OtherCommands(unittest.TestCase):
    def test_crosscheck(self):
        r = stepsynth.crosscheck(CLIMBING, duration=4)
        code, out, err = cli("crosscheck", CLIMBING, "--duration", "4", "--json", "-")
        self.assertEqual(code, 0, err)
        cli_json = json.loads(out)
        self.assertEqual(sorted(r.json), sorted(cli_json))
        # MuJoCo's wall time differs between runs; every verdict is the same
        self.assertEqual(r.json["rigid"]["outcome"], cli_json["rigid"]["outcome"])
        self.assertEqual(r.json["mujoco"]["outcome"], cli_json["mujoco"]["outcome"])

    def test_crosscheck_mujoco_options_are_the_clis_and_are_echoed(self):
        r = stepsynth.crosscheck(CLIMBING, duration=1, mujoco_options={"tyre_stiffness": 2e5, "drive_time_constant": 0.01})
        code, out, err = cli("crosscheck", CLIMBING, "--duration", "1", "--mujoco-option", "tyre_stiffness=2e5",
                             "--mujoco-option", "drive_time_constant=0.01", "--json", "-")
        self.assertEqual(code, 0, err)
        cli_json = json.loads(out)
        self.assertEqual(r.json["mujoco"]["options"], cli_json["mujoco"]["options"])
        self.assertEqual(r.json["mujoco"]["options"]["tyre_stiffness"], 2e5)
        self.assertEqual(r.json["mujoco"]["tyres"]["rear"]["stiffness"], 2e5)
        self.assertEqual(r.json["mujoco"]["outcome"], cli_json["mujoco"]["outcome"])
        with self.assertRaisesRegex(stepsynth.InputError, r"unknown mujoco option 'tyre_softness'"):
            stepsynth.crosscheck(CLIMBING, duration=1, mujoco_options={"tyre_softness": 1.0})
        with self.assertRaisesRegex(stepsynth.InputError, r"wheel_mass_fraction = 0.5: must be in \(0, 0.25\)"):
            stepsynth.crosscheck(CLIMBING, duration=1, mujoco_options={"wheel_mass_fraction": 0.5})

    def test_optimise_option_errors_are_the_cli_checks(self):
        problem = os.path.join(SOURCE, "examples", "problems", "shortest_slider.toml")
        with self.assertRaisesRegex(stepsynth.InputError, r"--max-time 0: must be in"):
            stepsynth.optimise("shortest-slider", problem, max_time=0)
        with self.assertRaisesRegex(stepsynth.InputError, r"--backend cplex: must be one of nlopt, ipopt"):
            stepsynth.optimise("shortest-slider", problem, backend="cplex")
        with self.assertRaisesRegex(stepsynth.InputError, "question"):
            stepsynth.optimise("tallest-slider", problem)

    def test_optimise_equals_the_cli_answer(self):
        problem = os.path.join(SOURCE, "examples", "problems", "shortest_slider.toml")
        opts = ["--strategy", "backend", "--algorithm", "LN_COBYLA", "--max-evaluations", "12", "--threads", "1",
                "--no-mujoco", "--quiet"]
        code, out, err = cli("optimise", "shortest-slider", problem, *opts, "--json", "-")
        self.assertEqual(code, 0, err)
        r = stepsynth.optimise("shortest-slider", problem, strategy="backend", algorithm="LN_COBYLA",
                               max_evaluations=12, threads=1, no_mujoco=True, quiet=True)
        cli_json = json.loads(out)
        for key in ("status", "verified", "evaluations", "variables", "constraints", "scenario_toml"):
            self.assertEqual(r[key], cli_json[key], key)


if __name__ == "__main__":
    unittest.main()
