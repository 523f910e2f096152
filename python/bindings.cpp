// The extension `stepsynth._stepsynth`: the commands of commands/ (what the CLI
// runs) for python/stepsynth/__init__.py, which wraps their JSON in result
// objects. Contracts:
//  - every call returns what the CLI's --json writes (as text) and what it
//    prints; the same inputs give the same JSON as the CLI;
//  - a bad input raises stepsynth.InputError (a ValueError) with the CLI's
//    message; another failure stepsynth.Error (a RuntimeError); out of memory MemoryError;
//  - the GIL is released while C++ runs; a long call (robustness, optimise,
//    compare) runs on a worker thread while the calling thread polls
//    PyErr_CheckSignals: Ctrl-C requests a stop (optimize::RequestStop, what
//    the CLI's SIGINT handler does), the run ends with what it has, and the
//    call then raises KeyboardInterrupt. The Python SIGINT handler is never replaced.
#include <chrono>
#include <exception>
#include <future>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <fmt/format.h>
#include <toml++/toml.h>

#include "commands/input_error.hpp"
#include "commands/optimise_run.hpp"
#include "commands/output_units.hpp"
#include "commands/reliability_run.hpp"
#include "commands/robustness_run.hpp"
#include "commands/scenario_overrides.hpp"
#include "commands/sensitivity_run.hpp"
#include "commands/simulate_run.hpp"
#include "core/scenario/scenario.hpp"
#include "core/sim/result_io.hpp"
#include "core/version.hpp"
#include "mujoco/crosscheck.hpp"
#include "mujoco/mjcf_option_set.hpp"
#include "optimize/solver.hpp"
#include "optimize/stop.hpp"
#include "robust/summary.hpp"

namespace py = pybind11;
using namespace stepsynth;

namespace {

/// A Python value as a TOML node: bool, int, float, str, list/tuple, dict
/// (and numpy scalars through .item()). Anything else is an InputError naming `key`.
void Insert(toml::table& table, const std::string& key, const py::handle& value);

toml::array ToArray(const std::string& key, const py::handle& value) {
  toml::array out;
  for (const py::handle item : value) {
    toml::table holder;
    Insert(holder, key, item);
    holder[key].visit([&](const auto& v) { out.push_back(v); });
  }
  return out;
}

toml::table ToTable(const py::dict& dict, const std::string& prefix) {
  toml::table out;
  for (const auto& [k, v] : dict) {
    if (!py::isinstance<py::str>(k)) throw commands::InputError(fmt::format("{}: keys must be strings", prefix));
    Insert(out, k.cast<std::string>(), v);
  }
  return out;
}

void Insert(toml::table& table, const std::string& key, const py::handle& value) {
  if (py::isinstance<py::bool_>(value)) {
    table.insert_or_assign(key, value.cast<bool>());
  } else if (py::isinstance<py::int_>(value)) {
    table.insert_or_assign(key, value.cast<std::int64_t>());
  } else if (py::isinstance<py::float_>(value)) {
    table.insert_or_assign(key, value.cast<double>());
  } else if (py::isinstance<py::str>(value)) {
    table.insert_or_assign(key, value.cast<std::string>());
  } else if (py::isinstance<py::dict>(value)) {
    table.insert_or_assign(key, ToTable(value.cast<py::dict>(), key));
  } else if (py::isinstance<py::list>(value) || py::isinstance<py::tuple>(value)) {
    table.insert_or_assign(key, ToArray(key, value));
  } else if (py::hasattr(value, "item") && py::hasattr(value, "dtype")) {  // a numpy scalar
    Insert(table, key, value.attr("item")());
  } else {
    throw commands::InputError(fmt::format("{}: a value of Python type {} cannot be a scenario value "
                                           "(give a number, a string such as \"5 mm\", a bool, a list or a dict)",
                                           key, py::str(value.get_type().attr("__name__")).cast<std::string>()));
  }
}

/// The scenario of a path or a dict, with overrides (commands/scenario_overrides.hpp).
Scenario ScenarioOf(const py::object& source, const py::dict& overrides) {
  const toml::table patch = ToTable(overrides, "override");
  if (py::isinstance<py::dict>(source)) {
    return commands::ScenarioFromDocument(ToTable(source.cast<py::dict>(), "scenario"), "<dict>", patch);
  }
  return commands::LoadScenarioWithOverrides(py::str(source).cast<std::string>(), patch);
}

/// Runs `work` on a worker thread with the GIL released, polling for Ctrl-C
/// on the calling thread (see the file comment). `work` must not touch Python.
template <class Work>
auto RunInterruptible(Work work) -> decltype(work()) {
  using R = decltype(work());
  optimize::ResetStop();
  std::packaged_task<R()> task(std::move(work));
  std::future<R> done = task.get_future();
  std::thread worker(std::move(task));
  bool interrupted = false;
  for (;;) {
    std::future_status status;
    {
      py::gil_scoped_release release;
      status = done.wait_for(std::chrono::milliseconds(50));
    }
    if (status == std::future_status::ready) break;
    if (!interrupted && PyErr_CheckSignals() != 0) {  // KeyboardInterrupt is now set
      interrupted = true;
      optimize::RequestStop();
    }
  }
  worker.join();
  if (interrupted) {
    optimize::ResetStop();
    try {
      (void)done.get();  // the partial result is dropped; an error of the run gives way to the interrupt
    } catch (...) {
    }
    throw py::error_already_set();
  }
  return done.get();
}

/// The printed text's unit system: a file's own (commands/output_units.hpp); SI for a dict.
UnitSystem UnitsOf(const py::object& source) {
  if (py::isinstance<py::dict>(source)) return UnitSystem::kSi;
  return commands::OutputUnits(std::nullopt, {py::str(source).cast<std::string>()});
}

py::tuple JsonAndText(const nlohmann::json& json, const std::string& text) {
  return py::make_tuple(json.dump(), text);
}

py::tuple Simulate(const py::object& source, const py::dict& overrides, bool mujoco, bool full) {
  const Scenario scenario = ScenarioOf(source, overrides);
  const std::string name = py::isinstance<py::dict>(source) ? "<dict>" : py::str(source).cast<std::string>();
  commands::SimulateRun run;
  {
    py::gil_scoped_release release;
    run = commands::RunSimulate(scenario, mujoco);
  }
  return JsonAndText(commands::SimulateRunToJson(run, scenario),
                     commands::SimulateRunText(run, scenario, name, full, UnitsOf(source)));
}

py::tuple Crosscheck(const py::object& source, const py::dict& overrides, const py::dict& mujoco_options) {
  const Scenario scenario = ScenarioOf(source, overrides);
  mujoco::MujocoRunOptions options;
  for (const auto& [name, value] : mujoco_options) {
    const std::string key = py::str(name);
    if (key == "contact_log") {  // the run's diagnostic (MujocoRunOptions::contact_log), not a model feature
      options.contact_log = py::cast<bool>(value);
      continue;
    }
    try {
      mujoco::SetMjcfOption(options.mjcf, key, py::cast<double>(value));
    } catch (const py::cast_error&) {
      throw std::invalid_argument("mujoco option " + key + ": not a number");
    }
  }
  const mujoco::Crosscheck c = [&] {
    py::gil_scoped_release release;
    return mujoco::RunCrosscheck(scenario, options);
  }();
  return JsonAndText(mujoco::CrosscheckToJson(c), mujoco::CrosscheckTable(c, UnitsOf(source)));
}

py::tuple Robustness(const std::string& path, std::optional<long> samples, std::optional<std::uint64_t> seed,
                     int threads, long worst, const std::string& map, long mujoco) {
  commands::RobustnessRequest request;
  request.scenario_path = path;
  request.samples = samples;
  request.seed = seed;
  request.threads = threads;
  request.worst = worst;
  request.map = map;
  request.mujoco = mujoco;
  const commands::RobustnessRun run = RunInterruptible([request] { return commands::RunRobustness(request); });
  return JsonAndText(run.summary,
                     robust::SummaryText(run.summary, commands::OutputUnits(std::nullopt, {path})) + run.mujoco_text);
}

py::tuple Sensitivities(const py::object& source, const py::dict& overrides, const std::vector<std::string>& wrt,
                        bool check) {
  const Scenario scenario = ScenarioOf(source, overrides);
  const std::string name = py::isinstance<py::dict>(source) ? "<dict>" : py::str(source).cast<std::string>();
  const std::vector<commands::SensitivityKey> keys = commands::SelectSensitivityKeys(scenario, wrt, {});
  commands::SensitivityRun run;
  {
    py::gil_scoped_release release;
    run = commands::RunSensitivities(scenario, keys, check);
  }
  return JsonAndText(commands::SensitivityRunToJson(run, scenario), commands::SensitivityRunText(run, name));
}

py::tuple Reliability(const std::string& path, const std::string& rule, int max_iterations, long samples,
                      long importance_samples, std::optional<std::uint64_t> seed, int threads) {
  commands::ReliabilityRequest request;
  request.scenario_path = path;
  request.rule = commands::ParseFormRule(rule);
  request.max_iterations = max_iterations;
  request.check_samples = samples;
  request.importance_samples = importance_samples;
  request.seed = seed;
  request.threads = threads;
  const commands::ReliabilityRun run = RunInterruptible([request] { return commands::RunReliability(request); });
  return JsonAndText(run.json, run.text);
}

py::tuple Optimise(const std::string& question, const std::string& path, const commands::OptimiseOptions& options) {
  const problems::ProblemSpec spec = commands::LoadOptimiseProblem(path, commands::ParseQuestion(question), options);
  const commands::OptimiseRun run = RunInterruptible([spec, options] { return commands::RunOptimise(spec, options); });
  return JsonAndText(run.json, run.text);
}

py::tuple Compare(const std::string& path, bool mujoco) {
  const commands::CompareRun run = RunInterruptible([path, mujoco] { return commands::RunCompare(path, !mujoco, std::nullopt, false); });
  return JsonAndText(run.json, run.text);
}

}  // namespace

PYBIND11_MODULE(_stepsynth, m) {
  m.doc() = "stepsynth's commands (commands/), for the stepsynth package: each returns (json_text, printed_text)";
  static py::exception<commands::InputError> input_error(m, "InputError", PyExc_ValueError);
  static py::exception<std::runtime_error> error(m, "Error", PyExc_RuntimeError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const py::builtin_exception&) {
      throw;  // pybind11's own (a wrong argument type): its own translation
    } catch (const commands::InputError& e) {
      PyErr_SetString(input_error.ptr(), e.what());
    } catch (const std::invalid_argument& e) {
      PyErr_SetString(input_error.ptr(), e.what());
    } catch (const std::runtime_error& e) {
      PyErr_SetString(error.ptr(), e.what());
    }
  });

  m.attr("VERSION") = std::string(kVersion);
  py::list columns;
  for (std::string_view c : kTrajectoryColumns) columns.append(std::string(c));
  m.attr("TRAJECTORY_COLUMNS") = columns;

  m.def("simulate", &Simulate, py::arg("source"), py::arg("overrides"), py::arg("mujoco"), py::arg("full"));
  m.def("crosscheck", &Crosscheck, py::arg("source"), py::arg("overrides"), py::arg("mujoco_options"));
  m.def("robustness", &Robustness, py::arg("path"), py::arg("samples"), py::arg("seed"), py::arg("threads"),
        py::arg("worst"), py::arg("map"), py::arg("mujoco"));
  m.def(
      "optimise",
      [](const std::string& question, const std::string& path, std::optional<std::string> strategy,
         std::optional<std::string> backend, std::optional<std::string> algorithm, std::optional<long> max_evaluations,
         std::optional<long> starts, std::optional<long> threads, std::optional<long long> seed,
         std::optional<double> max_time, std::optional<std::string> sweep, bool quiet, bool mujoco) {
        commands::OptimiseOptions o;
        o.strategy = std::move(strategy);
        o.backend = std::move(backend);
        o.algorithm = std::move(algorithm);
        o.max_evaluations = max_evaluations;
        o.starts = starts;
        o.threads = threads;
        o.seed = seed;
        o.max_time = max_time;
        o.sweep = std::move(sweep);
        o.quiet = quiet;
        o.no_mujoco = !mujoco;
        return Optimise(question, path, o);
      },
      py::arg("question"), py::arg("path"), py::arg("strategy"), py::arg("backend"), py::arg("algorithm"),
      py::arg("max_evaluations"), py::arg("starts"), py::arg("threads"), py::arg("seed"), py::arg("max_time"),
      py::arg("sweep"), py::arg("quiet"), py::arg("mujoco"));
  m.def("compare", &Compare, py::arg("path"), py::arg("mujoco"));
  m.def("sensitivities", &Sensitivities, py::arg("source"), py::arg("overrides"), py::arg("wrt"), py::arg("check"));
  m.def("reliability", &Reliability, py::arg("path"), py::arg("rule"), py::arg("max_iterations"), py::arg("samples"),
        py::arg("importance_samples"), py::arg("seed"), py::arg("threads"));
}
