// The tables of docs/validation.md (thesis_validation.hpp). Every run goes
// through Simulate(); the drop test evaluates the models' equations at rest.
#include "apps/thesis_validation/thesis_validation.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "core/sim/hybrid_simulator.hpp"
#include "core/sim/result_io.hpp"
#include "core/model/rigid_model.hpp"
#include "core/scenario/scenario_toml.hpp"
#include "core/thesis/thesis_equations.hpp"

namespace stepsynth {
namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;

/// The figures of one run that the report sets beside the thesis's.
struct Figures {
  Result r;
  double land_t = NAN;     ///< the front landing (thesis: pop-up start; rigid: first front landing)
  double peak = NAN, peak_t = NAN;    ///< max theta before it
  double pause = NAN, pause_t = NAN;  ///< first local minimum of theta after it
};

Figures Analyse(Result r) {
  Figures f;
  for (const Event& e : r.events) {
    const bool front_landing = e.side == Side::kFront &&
                               (e.kind == EventKind::kLandingTop || e.kind == EventKind::kLandingGround);
    if (e.kind == EventKind::kPopUpStart || front_landing) {
      f.land_t = e.t_s;
      break;
    }
  }
  const auto& tr = r.trajectory;
  f.peak = -INFINITY;
  for (const Sample& s : tr) {
    if (!std::isnan(f.land_t) && s.t_s > f.land_t) break;
    if (s.theta_rad > f.peak) f.peak = s.theta_rad, f.peak_t = s.t_s;
  }
  if (!std::isnan(f.land_t)) {
    for (size_t i = 1; i + 1 < tr.size(); ++i) {
      if (tr[i].t_s <= f.land_t) continue;
      if (tr[i].theta_rad <= tr[i - 1].theta_rad && tr[i].theta_rad < tr[i + 1].theta_rad) {
        f.pause = tr[i].theta_rad, f.pause_t = tr[i].t_s;
        break;
      }
    }
  }
  f.r = std::move(r);
  return f;
}

std::string Deg(double rad) { return std::isnan(rad) ? "none" : fmt::format("{:.2f}", rad * kDeg); }
std::string Sec(double t) { return std::isnan(t) ? "-" : fmt::format("{:.3f}", t); }

std::string EventList(const Result& r) {
  std::string out;
  for (const Event& e : r.events) {
    if (!out.empty()) out += ", ";
    out += fmt::format("{} {:.3f}", ToString(e), e.t_s);
  }
  return out.empty() ? "-" : out;
}

Scenario WithModel(Scenario s, ModelFamily m, IntegratorKind i, double dt = 1e-3) {
  s.simulation.model = m;
  s.simulation.integrator = i;
  s.simulation.dt_s = dt;
  s.simulation.sample_rate_hz = 1000.0;
  return s;
}

void WriteCsv(const std::string& dir, const std::string& name, const Result& r) {
  if (dir.empty()) return;
  std::filesystem::create_directories(dir);
  std::ofstream out(std::filesystem::path(dir) / (name + ".csv"));
  out << "t,theta_deg,delta_mm\n";
  for (const Sample& s : r.trajectory) {
    out << fmt::format("{:.4f},{:.6f},{:.6f}\n", s.t_s, s.theta_rad * kDeg, s.delta_m * 1e3);
  }
}

/// max |theta_a - theta_b| over the samples both runs have (same rate), deg.
double MaxThetaGap(const Result& a, const Result& b, double* t_at) {
  const size_t n = std::min(a.trajectory.size(), b.trajectory.size());
  double gap = 0;
  *t_at = 0;
  for (size_t i = 0; i < n; ++i) {
    const double d = std::fabs(a.trajectory[i].theta_rad - b.trajectory[i].theta_rad);
    if (d > gap) gap = d, *t_at = a.trajectory[i].t_s;
  }
  return gap * kDeg;
}

struct ThesisRobot {
  std::string name;
  Scenario s;
};
using EulerAndCvode = std::vector<std::pair<Result, Result>>;

std::vector<ThesisRobot> ThesisRobots(const std::string& examples_dir) {
  std::vector<ThesisRobot> robots;
  for (const char* n : {"thesis_final", "thesis_prelim"}) {
    robots.push_back({n, LoadScenarioToml(std::filesystem::path(examples_dir) / (std::string(n) + ".toml"))});
  }
  return robots;
}

/// Tables V1 and V2; keeps each robot's thesis-model Euler and CVODE runs for V3.
std::string RobotsUnderBothModels(const std::vector<ThesisRobot>& robots, const std::string& csv_dir,
                                  EulerAndCvode& euler_cvode) {
  std::string md;
  // 1. The robots under both models.
  md += "### Table V1: the thesis robots under both models\n\n";
  md += "| robot | model (integrator) | outcome | max theta before front landing [deg] | at [s] | "
        "front landing [s] | pause after landing [deg] | at [s] | pop-up completes? |\n";
  md += "|---|---|---|---|---|---|---|---|---|\n";
  std::vector<std::string> event_rows;
  for (const ThesisRobot& rb : robots) {
    struct Run {
      const char* label;
      const char* file;
      Scenario s;
    };
    const Run runs[] = {
        {"thesis (Euler 1 ms: the Appendix B program)", "thesis_euler",
         WithModel(rb.s, ModelFamily::kThesis, IntegratorKind::kEuler)},
        {"thesis (CVODE: converged)", "thesis_cvode", WithModel(rb.s, ModelFamily::kThesis, IntegratorKind::kCvode)},
        {"rigid (CVODE)", "rigid_cvode", WithModel(rb.s, ModelFamily::kRigid, IntegratorKind::kCvode)},
    };
    std::vector<Result> kept;
    for (const Run& run : runs) {
      Figures f = Analyse(Simulate(run.s));
      md += fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} | {} |\n", rb.name, run.label,
                        ToString(f.r.outcome), Deg(f.peak), Sec(f.peak_t), Sec(f.land_t),
                        Deg(f.pause), Sec(f.pause_t), f.r.Climbed() ? "yes" : "no");
      event_rows.push_back(fmt::format("| {} | {} | {} |", rb.name, run.label, EventList(f.r)));
      WriteCsv(csv_dir, rb.name + "_" + run.file, f.r);
      kept.push_back(f.r);
    }
    euler_cvode.push_back({kept[0], kept[1]});
  }
  md += "\n### Table V2: events of those runs (kind, time in s)\n\n| robot | model | events |\n|---|---|---|\n";
  for (const std::string& row : event_rows) md += row + "\n";

  return md;
}

std::string EulerAgainstCvode(const std::vector<ThesisRobot>& robots, const EulerAndCvode& euler_cvode) {
  std::string md;
  // 2. Euler at 1 ms (and finer) against CVODE, thesis model.
  md += "\n### Table V3: the thesis model's 1 ms Euler (the program) against CVODE (rtol 1e-8)\n\n";
  md += "| robot | Euler dt [ms] | max abs(theta_Euler - theta_CVODE) [deg] | at [s] | peak theta Euler - CVODE [deg] | "
        "pop-up start Euler - CVODE [ms] |\n|---|---|---|---|---|---|\n";
  for (size_t k = 0; k < robots.size(); ++k) {
    const Result& cv = euler_cvode[k].second;
    for (double dt : {1e-3, 1e-4}) {
      const Result eu = dt == 1e-3 ? euler_cvode[k].first
                                   : Simulate(WithModel(robots[k].s, ModelFamily::kThesis, IntegratorKind::kEuler, dt));
      double t_at = 0;
      const double gap = MaxThetaGap(eu, cv, &t_at);
      auto pop = [](const Result& r) -> double {
        for (const Event& e : r.events) if (e.kind == EventKind::kPopUpStart) return e.t_s;
        return NAN;
      };
      md += fmt::format("| {} | {:g} | {:.3f} | {:.3f} | {:+.3f} | {:+.1f} |\n", robots[k].name, dt * 1e3, gap, t_at,
                        (eu.peaks.theta_max_rad - cv.peaks.theta_max_rad) * kDeg, (pop(eu) - pop(cv)) * 1e3);
    }
  }

  return md;
}

std::string DropTest(const std::vector<ThesisRobot>& robots) {
  std::string md;
  // 3. Thesis Table 3.1: massless base, 2 kg slider, dropped from rest about the pinned rear axle.
  md += "\n### Table V4: thesis Table 3.1 (drop test) under both models, I = torque / alpha [kg m^2]\n\n";
  md += "| b_x [m] | L_B [m] | thesis: Working Model | thesis: m L_B^2 | thesis: m b_x^2 | thesis model, "
        "program's 1st step | thesis model, converged | rigid, free slider | rigid, locked slider |\n"
        "|---|---|---|---|---|---|---|---|---|\n";
  struct Drop {
    double b_x, l_b, wm;
  };
  for (const Drop c : {Drop{0.1, 2.00, 0.0199}, Drop{0.38, 2.04, 0.288}, Drop{0.999, 2.24, 1.99}}) {
    Scenario sc = robots[0].s;
    sc.robot.mass_kg = 1e-12;
    sc.robot.inertia_kgm2 = 0.0;
    sc.slider.mass_kg = 2.0;
    sc.slider.rest_m = c.b_x;
    sc.slider.height_m = std::sqrt(c.l_b * c.l_b - c.b_x * c.b_x);
    sc.slider.rail_friction = 0.0;
    sc.slider.inertia_kgm2 = 0.0;
    sc.slider.stiffness_npm = 0.0;
    sc.slider.damping_nspm = 0.0;
    sc.slider.rail_min_m = -10, sc.slider.rail_max_m = 10;
    sc.robot.wheel_radius_m = 1e-9;
    const double torque = 2.0 * thesis::kG * c.b_x;
    // Thesis equations (2.7 at rest, no tire contact): the program's first
    // step lags alpha (alpha_prev = 0), the converged equations do not.
    sc.thesis.inertia = ThesisInertia::kGiven;
    sc.thesis.inertia_rear_kgm2 = sc.thesis.inertia_front_kgm2 = 1e-300;
    const thesis::Params p = thesis::Params::From(sc);
    auto thesis_torque = [&](double alpha) {
      const double n = thesis::NormalForceLiftoff(p, 0, 0, alpha, 0, c.b_x, p.b_y0, 0);
      return thesis::Eq27TorqueLiftoff(p, 0, 0, 0, 0, c.b_x, p.b_y0, n, 0, 0, 0, alpha);
    };
    const double J = p.J1(c.b_x);
    const double alpha_first = thesis_torque(0.0) / J;
    const double alpha_conv = thesis_torque(0.0) / (J - (thesis_torque(1.0) - thesis_torque(0.0)));
    // Rigid model, pinned axle (as tests/core/model/rigid_model_test.cpp).
    double rigid[2];
    for (bool locked : {false, true}) {
      Scenario rs = sc;
      rs.slider.locked = locked;
      rs.robot.drive = DriveLayout::kRear;
      const RigidModel model(rs);
      Phase phase;
      phase.rear = Surface::kGround;
      phase.front = Surface::kNone;
      phase.slider = locked ? SliderState::kLocked : SliderState::kFree;
      const double y[kStateSize] = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
      const Dynamics d = SolveDynamics(model, phase, Pivot::kRear, 0.0, y);
      rigid[locked] = torque / -d.qdd(2);
    }
    md += fmt::format("| {} | {:.2f} | {} | {:.3f} | {:.4f} | {:.3f} | {:.3f} | {:.4f} | {:.3f} |\n", c.b_x, c.l_b,
                      c.wm, 2.0 * c.l_b * c.l_b, 2.0 * c.b_x * c.b_x, torque / -alpha_first,
                      torque / -alpha_conv, rigid[0], rigid[1]);
  }

  return md;
}

std::string ModellingDifferences(const std::vector<ThesisRobot>& robots) {
  std::string md;
  // 4. The thesis's modelling differences, one at a time.
  md += "\n### Table V5: the thesis model with one modelling difference taken out at a time\n\n";
  md += "| robot | variant ([thesis] keys) | integrator | outcome | max theta before front landing [deg] | at [s] | "
        "front landing [s] | pause [deg] | front over the step at landing? |\n|---|---|---|---|---|---|---|---|---|\n";
  struct Variant {
    const char* label;
    void (*apply)(ThesisOptions&);
  };
  const Variant variants[] = {
      {"as published", [](ThesisOptions&) {}},
      {"slider_in_inertia = false (no m L_b^2 in J)", [](ThesisOptions& o) { o.slider_in_inertia = false; }},
      {"extra_inertia_term = false (no -m alpha L_a^2 / -M alpha L_c^2)", [](ThesisOptions& o) { o.extra_inertia_term = false; }},
      {"both: inertia counted once", [](ThesisOptions& o) { o.slider_in_inertia = o.extra_inertia_term = false; }},
      {"coriolis = true", [](ThesisOptions& o) { o.coriolis = true; }},
      {"tire_compliance = false (rigid tires)", [](ThesisOptions& o) { o.tire_compliance = false; }},
      {"step_geometry = true", [](ThesisOptions& o) { o.step_geometry = true; }},
      {"all four corrections", [](ThesisOptions& o) {
         o.slider_in_inertia = o.extra_inertia_term = false;
         o.coriolis = true;
         o.tire_compliance = false;
         o.step_geometry = true;
       }},
  };
  for (const ThesisRobot& rb : robots) {
    for (const Variant& v : variants) {
      for (IntegratorKind integ : {IntegratorKind::kEuler, IntegratorKind::kCvode}) {
        Scenario s = WithModel(rb.s, ModelFamily::kThesis, integ);
        v.apply(s.thesis);
        Figures f = Analyse(Simulate(s));
        const bool over = f.r.message.find("(over the step)") != std::string::npos;
        const bool popped = f.r.message.find("pop-up started") != std::string::npos;
        md += fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} | {} |\n", rb.name, v.label,
                          integ == IntegratorKind::kEuler ? "Euler 1 ms" : "CVODE", ToString(f.r.outcome),
                          Deg(f.peak), Sec(f.peak_t), Sec(f.land_t), Deg(f.pause),
                          popped ? (over ? "yes" : "no") : "-");
      }
    }
  }
  return md;
}

}  // namespace

std::string ThesisValidationTables(const std::string& examples_dir, const std::string& csv_dir) {
  const std::vector<ThesisRobot> robots = ThesisRobots(examples_dir);
  EulerAndCvode euler_cvode;
  std::string md = RobotsUnderBothModels(robots, csv_dir, euler_cvode);
  md += EulerAgainstCvode(robots, euler_cvode);
  md += DropTest(robots);
  md += ModellingDifferences(robots);
  return md;
}

}  // namespace stepsynth
