"""stepsynth from Python: the commands of the ``stepsynth`` program as functions.

Each function runs what the command of the same name runs (the same library
code, so the same numbers and the same JSON as its ``--json``) and returns an
object over that JSON::

    import stepsynth
    r = stepsynth.simulate("examples/climbing.toml", duration=3, **{"slider.mass": "300 g"})
    r.outcome, r.margins["climb_margin"], r.trajectory["t"], r.trajectory["theta"]

Scenario overrides are scenario keys (``"slider.mass"``, or ``slider__mass`` as
a keyword) or the ``simulate`` options that stand for one (``rate``, ``model``,
``integrator``, ``dt``, ``rtol``, ``atol``, ``duration``); their values are
what a scenario file takes: SI numbers or strings with units (``"5 mm"``).

Bad input raises :class:`InputError` (a ``ValueError``) with the message the
CLI prints after ``stepsynth: error:``; other failures :class:`Error` (a
``RuntimeError``). Long calls release the GIL; Ctrl-C stops them as it stops
the CLI (cleanly, at the next evaluation) and then raises ``KeyboardInterrupt``.
"""

import json as _json
import os as _os

import numpy as _np

from . import _stepsynth as _core
from ._stepsynth import Error, InputError

__all__ = ["simulate", "robustness", "reliability", "sensitivities", "optimise", "optimize", "compare", "crosscheck",
           "Result", "Run", "InputError", "Error", "TRAJECTORY_COLUMNS", "__version__"]

__version__ = _core.VERSION
#: The trajectory columns in the CSV's order (``t`` first).
TRAJECTORY_COLUMNS = tuple(_core.TRAJECTORY_COLUMNS)


def _source(source):
    """A path (str or os.PathLike) as text, or a dict as it is."""
    if isinstance(source, dict):
        return source
    return _os.fspath(source)


def _overrides(kwargs):
    """Keyword overrides with ``section__key`` spelled ``section.key``."""
    return {k.replace("__", "."): v for k, v in kwargs.items()}


class Run:
    """A command's result: ``json`` (the dict its ``--json`` writes) and ``text``
    (what it prints). ``run[key]`` and ``run.get(key)`` read the JSON."""

    def __init__(self, json_text, text):
        self.json = _json.loads(json_text)
        self.text = text

    def __getitem__(self, key):
        return self.json[key]

    def get(self, key, default=None):
        return self.json.get(key, default)

    def __repr__(self):
        keys = ", ".join(list(self.json)[:6])
        return f"<stepsynth.{type(self).__name__} {{{keys}, ...}}>"


class Result(Run):
    """A simulation (``stepsynth simulate``): ``outcome`` (e.g. ``"climbed"``),
    ``message``, ``margins`` and ``peaks`` (dicts, SI; ``None`` when unknown),
    ``events`` (list of dicts ``t, kind, from, to, energy_loss``),
    ``warnings``, ``mujoco_check`` (MuJoCo's opinion of a climb, or ``None``),
    ``scenario`` (the scenario as run) and ``trajectory``: a dict of numpy
    arrays by column, in :data:`TRAJECTORY_COLUMNS` order (``t`` first; ``phase``
    is an array of strings, the others floats with NaN for non-finite values)."""

    def __init__(self, json_text, text):
        super().__init__(json_text, text)
        j = self.json
        self.outcome = j["outcome"]
        self.message = j["message"]
        self.end_time = j["end_time"]
        self.margins = j["margins"]
        self.peaks = j["peaks"]
        self.events = j["events"]
        self.warnings = j.get("warnings", [])
        self.mujoco_check = j.get("mujoco_check")
        self.scenario = j["scenario"]
        columns = j["trajectory"]
        self.trajectory = {}
        for name in TRAJECTORY_COLUMNS:
            values = columns[name]
            if name == "phase":
                self.trajectory[name] = _np.array(values, dtype=str)
            else:
                self.trajectory[name] = _np.array([_np.nan if v is None else v for v in values], dtype=float)

    @property
    def climbed(self):
        return self.outcome == "climbed"


def simulate(source, *, no_mujoco=False, full=False, **overrides):
    """``stepsynth simulate``: a scenario file's path, or a dict laid out as
    the file, with overrides (see the module's doc). ``no_mujoco=True`` skips
    MuJoCo's second opinion on a climb; ``full`` makes ``text`` the full report."""
    json_text, text = _core.simulate(_source(source), _overrides(overrides), not no_mujoco, full)
    return Result(json_text, text)


def crosscheck(source, *, mujoco_options=None, **overrides):
    """``stepsynth crosscheck``: the scenario in the rigid model and in MuJoCo;
    ``json`` holds both verdicts. Overrides as for :func:`simulate`
    (``duration=`` is the CLI's ``--duration``). ``mujoco_options`` is the
    CLI's ``--mujoco-option``: ``{"tyre_stiffness": 1e6, ...}``, SI values
    (``json["mujoco"]["options"]`` echoes every one); ``"contact_log": 1`` is the
    CLI's ``--contact-log`` (``json["mujoco"]["contact_log"]``)."""
    return Run(*_core.crosscheck(_source(source), _overrides(overrides), dict(mujoco_options or {})))


def robustness(scenario, *, samples=None, seed=None, threads=0, worst=5, map=None, mujoco=0):
    """``stepsynth robustness``: P(climbed) under the scenario's ``[uncertainty]``
    table (or the default set). ``samples``/``seed`` default to the table's;
    ``threads`` 0 = all cores; ``map="X,Y"`` the outcome map's inputs;
    ``mujoco=N`` also runs the first N samples in MuJoCo. Sharded runs are the
    CLI's (``--shard``, ``merge``)."""
    return Run(*_core.robustness(_os.fspath(scenario), samples, seed, threads, worst, map or "", mujoco))


def sensitivities(source, *, wrt=None, check=False, **overrides):
    """``stepsynth sensitivities``: the exact derivative of every margin, event
    time and the end state by scenario keys, through the run's events.
    ``wrt`` is a list of keys (default: every key a problem can free that applies);
    ``check=True`` also compares with central differences of whole runs.
    ``json["outputs"][NAME]["gradient"][KEY]`` is dNAME/dKEY in SI units;
    ``json["event_sequence"]`` the events they hold for. Overrides as for :func:`simulate`."""
    return Run(*_core.sensitivities(_source(source), _overrides(overrides), list(wrt or []), check))


def reliability(scenario, *, rule="clear", max_iterations=40, samples=0, importance_samples=0, seed=None,
                threads=0):
    """``stepsynth robustness SCENARIO --form``: first-order reliability (FORM)
    under the scenario's ``[uncertainty]`` (or the default set): ``json["beta"]``,
    ``json["failure_probability"]`` (Phi(-beta)), the design point
    (``json["inputs"]``: each input's value there and its importance alpha^2)
    and the checks across it. ``rule``: ``"clear"`` (climb_margin >= 0) or
    ``"counted"`` (front_clearance >= -2 mm). ``samples=N`` also runs N Monte
    Carlo samples scored by the same rule (``json["monte_carlo"]``);
    ``importance_samples=N`` N draws of importance sampling about the design
    points (``json["importance_sampling"]``: an unbiased P_f)."""
    return Run(*_core.reliability(_os.fspath(scenario), rule, max_iterations, samples, importance_samples, seed,
                                  threads))


def optimise(question, problem, *, strategy=None, backend=None, algorithm=None, max_evaluations=None,
             starts=None, threads=None, seed=None, max_time=None, sweep=None, quiet=False, no_mujoco=False):
    """``stepsynth optimise QUESTION PROBLEM``: ``question`` is
    ``"shortest-slider"``, ``"min-accel"`` or ``"tallest-step"``; the options are the CLI's
    (``None``: the problem file's). Progress goes to stderr unless ``quiet``.
    ``json`` is the answer (``json["scenario_toml"]`` the optimum as a scenario)."""
    return Run(*_core.optimise(question, _os.fspath(problem), strategy, backend, algorithm, max_evaluations,
                               starts, threads, seed, max_time, sweep, quiet, not no_mujoco))


optimize = optimise


def compare(designs, *, no_mujoco=False):
    """``stepsynth compare DESIGNS``: several designs side by side."""
    return Run(*_core.compare(_os.fspath(designs), not no_mujoco))
