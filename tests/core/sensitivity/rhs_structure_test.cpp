// What the rigid run's right-hand side reads of the state, by mode
// (core/sensitivity/rhs_structure.hpp), held against RigidRun::Rhs itself:
// the step-Jacobian route skips the columns of f_y it claims are exactly 0.
#include "core/sensitivity/rhs_structure.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/sensitivity/run_recording.hpp"
#include "core/scenario/scenario_toml.hpp"
#include "core/sim/rigid_run.hpp"

namespace stepsynth {
namespace {

/// A name for a phase's contact set (the surfaces of rear and front, the slider's state).
std::string PhaseName(const Mode& m) {
  return std::to_string(static_cast<int>(m.phase.rear)) + "/" + std::to_string(static_cast<int>(m.phase.front)) +
         "/" + std::to_string(static_cast<int>(m.phase.slider)) + "/" +
         std::to_string(static_cast<int>(m.phase.slip)) + "/" + std::to_string(static_cast<int>(m.phase.skid)) +
         "/" + std::to_string(static_cast<int>(m.pivot));
}

/// Every rigid example (its file name, its scenario without samples) and its
/// run recorded as the sensitivities record it.
struct RecordedExample {
  std::string name;
  Scenario scenario;
  RunRecording recording;
};
std::vector<RecordedExample> RecordedExamples() {
  std::vector<RecordedExample> out;
  for (const auto& entry : std::filesystem::directory_iterator(STEPSYNTH_SOURCE_DIR "/examples")) {
    if (entry.path().extension() != ".toml") continue;
    Scenario sc = LoadScenarioToml(entry.path());
    if (sc.simulation.model != ModelFamily::kRigid) continue;
    sc.simulation.sample_rate_hz = 0;
    RecordedExample ex{entry.path().filename().string(), sc, {}};
    RigidRun recorded(sc);
    RecordRun(recorded, ex.recording);
    out.push_back(std::move(ex));
  }
  return out;
}

TEST(RhsStructure, WhereTheModeSaysTheRhsReadsNoPositionMovingXOrZChangesNoBitOfItAndZdOnlyItsRow) {
  // At every recorded step point of every rigid example's run (through
  // every phase type the examples have: flat contacts, the wheelie, the
  // pop-up, the straddle, the wheel on the corner, the face and the foot,
  // the stop impacts), with the run in the node's mode: where
  // RhsReadsPosition is false, f(y + h e) == f(y) for e = e_x, e_z, with the
  // steps the replay takes (1e-7 relative) and a large one (1 cm, 1 m).
  // Where it is true the difference is nonzero somewhere (the check can fail).
  long flat_points = 0, step_points = 0, step_points_moved = 0, z_free_points = 0, recorded_f = 0;
  long tsit5_steps = 0, tsit5_f = 0;
  std::set<std::string> flat_modes, step_modes;
  for (const auto& entry : std::filesystem::directory_iterator(STEPSYNTH_SOURCE_DIR "/examples")) {
    if (entry.path().extension() != ".toml") continue;
    Scenario sc = LoadScenarioToml(entry.path());
    if (sc.simulation.model != ModelFamily::kRigid) continue;
    sc.simulation.sample_rate_hz = 0;
    RigidRun recorded(sc);
    RunRecording rec;
    RecordRun(recorded, rec);
    RigidRun run(sc);
    long example_steps = 0, example_f = 0;
    for (const RecordedNode& n : rec.nodes) {
      example_steps += static_cast<long>(n.steps.size());
      for (const auto& f : n.step_f) example_f += f.has_value();
    }
    std::printf("%-40s %s: %ld of %ld step ends with the recording's rhs\n", entry.path().filename().c_str(),
                ToString(sc.simulation.integrator), example_f, example_steps);
    if (sc.simulation.integrator == IntegratorKind::kTsit5) tsit5_steps += example_steps, tsit5_f += example_f;
    for (const RecordedNode& n : rec.nodes) {
      run.RestoreState(n.post);
      const bool reads = RhsReadsPosition(n.post.mode);
      for (std::size_t j = 0; j < n.steps.size(); ++j) {
        const double t = n.steps[j];
        const StateVector& y = n.step_y[j];
        StateVector f{};
        if (run.Rhs(t, y.data(), f.data()) != 0) continue;
        // The recording's own rhs at the step end, where it kept one, is this one.
        ASSERT_EQ(n.step_f.size(), n.steps.size());
        if (n.step_f[j]) {
          ++recorded_f;
          ASSERT_EQ(*n.step_f[j], f) << entry.path().filename() << " t = " << t << " mode " << PhaseName(n.post.mode);
        }
        bool moved = false;
        for (int c : {kIx, kIz})
          for (double h : {1e-7 * std::max(1.0, std::abs(y[c])), 1e-2, 1.0}) {
            StateVector yp = y, fp{};
            yp[c] += h;
            const int failed = run.Rhs(t, yp.data(), fp.data());
            if (!reads) {
              ASSERT_EQ(failed, 0) << entry.path().filename() << " t = " << t;
              for (int i = 0; i < kStateSize; ++i)
                ASSERT_EQ(fp[i], f[i]) << entry.path().filename() << " t = " << t << " mode "
                                       << PhaseName(n.post.mode) << ": f[" << i << "] moves with y[" << c << "]";
            } else if (failed != 0 || fp != f) {
              moved = true;
            }
          }
        if (!reads) {
          // The vertical velocity: its kinematic row alone, z' = Zd or 0 (PivotOnFlat).
          for (double h : {1e-7 * std::max(1.0, std::abs(y[kIzDot])), 1e-2, 1.0}) {
            StateVector yp = y, fp{};
            yp[kIzDot] += h;
            ASSERT_EQ(run.Rhs(t, yp.data(), fp.data()), 0);
            for (int i = 0; i < kStateSize; ++i) {
              const double expected = i != kIz ? f[i] : PivotOnFlat(n.post.mode) ? 0.0 : yp[kIzDot];
              ASSERT_EQ(fp[i], expected) << entry.path().filename() << " t = " << t << " mode "
                                         << PhaseName(n.post.mode) << ": f[" << i << "] with y[kIzDot] moved";
            }
            if (!PivotOnFlat(n.post.mode)) ++z_free_points;
          }
        }
        // Run again at y: the difference above is against a fresh solve, not a cached one.
        StateVector f2{};
        ASSERT_EQ(run.Rhs(t, y.data(), f2.data()), 0);
        ASSERT_EQ(f2, f);
        if (reads) ++step_points, step_points_moved += moved, step_modes.insert(PhaseName(n.post.mode));
        else ++flat_points, flat_modes.insert(PhaseName(n.post.mode));
      }
    }
  }
  std::printf("%ld step points in %zu modes without position reads (%ld moves of Zd with z free), %ld in %zu modes with (%ld of them moved)\n",
              flat_points, flat_modes.size(), z_free_points, step_points, step_modes.size(), step_points_moved);
  EXPECT_GT(flat_points, 1000);
  std::printf("%ld step ends with the recording's own rhs (RecordedNode::step_f)\n", recorded_f);
  // TSIT5's last stage is at the step's end (first same as last): measured
  // 91 % of its step ends (the others end at a root or a stop); CVODE's
  // last evaluation is rarely at its step's end.
  EXPECT_GT(tsit5_f, 0.8 * tsit5_steps);
  EXPECT_GT(z_free_points, 0);  // a pivot off the ground (airborne, or the pivot lifted), where z' = Zd
  EXPECT_GE(flat_modes.size(), 6u);  // both down, wheelie, pop-up, straddle, top, the stops...
  EXPECT_GE(step_modes.size(), 3u);  // a wheel on the corner, the face, the foot
  // A wheel on the step reads its place: moving x or z moves f at most of those points.
  EXPECT_GT(step_points_moved, step_points / 2);
}

TEST(RhsStructure, WhereTheRunReadsTimeOnlyThroughTheDriveTheTyreFrictionChangesNoBitOfTheRhs) {
  // SameRhsConstantsWithoutSlip: at every recorded step point of every rigid
  // example's run in a mode where RhsReadsTimeOnlyThroughAccel, runs with
  // robot.tire_friction moved (by the replay's 1e-7 relative, and doubled)
  // give the nominal's f bit for bit; the keys that move any other constant
  // are told apart.
  long checked = 0;
  int examples = 0;
  for (const auto& entry : std::filesystem::directory_iterator(STEPSYNTH_SOURCE_DIR "/examples")) {
    if (entry.path().extension() != ".toml") continue;
    Scenario sc = LoadScenarioToml(entry.path());
    if (sc.simulation.model != ModelFamily::kRigid) continue;
    sc.simulation.sample_rate_hz = 0;
    ++examples;
    Scenario small = sc, doubled = sc, other = sc;
    small.robot.tire_friction *= 1 + 1e-7;
    doubled.robot.tire_friction *= 2;
    other.slider.damping_nspm += 1e-3;
    RigidRun recorded(sc), nominal(sc), moved_small(small), moved_doubled(doubled), moved_other(other);
    ASSERT_TRUE(SameRhsConstantsWithoutSlip(nominal.model(), moved_small.model()));
    ASSERT_TRUE(SameRhsConstantsWithoutSlip(nominal.model(), moved_doubled.model()));
    ASSERT_FALSE(SameRhsConstantsWithoutSlip(nominal.model(), moved_other.model()));
    ASSERT_FALSE(SameConstantsBesidesStep(nominal.model(), moved_small.model()));
    RunRecording rec;
    RecordRun(recorded, rec);
    for (const RecordedNode& n : rec.nodes) {
      for (RigidRun* r : {&nominal, &moved_small, &moved_doubled}) r->RestoreState(n.post);
      if (!nominal.RhsReadsTimeOnlyThroughAccel()) continue;
      for (std::size_t j = 0; j < n.steps.size(); ++j) {
        const double t = n.steps[j];
        const StateVector& y = n.step_y[j];
        StateVector f{}, fs{}, fd{};
        if (nominal.Rhs(t, y.data(), f.data()) != 0) continue;
        ASSERT_EQ(moved_small.Rhs(t, y.data(), fs.data()), 0);
        ASSERT_EQ(moved_doubled.Rhs(t, y.data(), fd.data()), 0);
        ASSERT_EQ(fs, f) << entry.path().filename() << " t = " << t << " mode " << PhaseName(n.post.mode);
        ASSERT_EQ(fd, f) << entry.path().filename() << " t = " << t << " mode " << PhaseName(n.post.mode);
        ++checked;
      }
    }
  }
  std::printf("%ld step points of %d examples\n", checked, examples);
  EXPECT_GT(checked, 1000);
}

TEST(RhsStructure, WhereTheModeSaysTheRhsReadsNoBodyGeometryMovingItChangesNoBitOfTheRhs) {
  // RhsReadsBodyGeometry: at every recorded step point of every rigid
  // example's run where it is false, runs with robot.cog_x, robot.cog_y,
  // robot.wheelbase, slider.rest or slider.height moved (by the replay's
  // 1e-7 relative and by 1 cm) give the nominal's f bit for bit; where it is
  // true some point's f moves with them (the check can fail).
  using Field = double* (*)(Scenario&);
  const Field fields[] = {[](Scenario& s) { return &s.robot.cog_x_m; }, [](Scenario& s) { return &s.robot.cog_y_m; },
                          [](Scenario& s) { return &s.robot.wheelbase_m; }, [](Scenario& s) { return &s.slider.rest_m; },
                          [](Scenario& s) { return &s.slider.height_m; }};
  long unread_points = 0, read_points = 0, read_moved = 0;
  std::set<std::string> unread_modes;
  for (const RecordedExample& ex : RecordedExamples()) {
    Scenario sc = ex.scenario;  // a copy: the fields are read through Scenario&
    std::vector<Scenario> moved_scenarios;
    for (const Field field : fields)
      for (double step : {1e-7 * std::max(1e-2, std::abs(*field(sc))), 1e-2}) {
        Scenario m = sc;
        *field(m) += step;
        moved_scenarios.push_back(m);
      }
    RigidRun nominal(sc);
    std::vector<std::unique_ptr<RigidRun>> moved;
    for (const Scenario& m : moved_scenarios) moved.push_back(std::make_unique<RigidRun>(m));
    for (const RecordedNode& n : ex.recording.nodes) {
      nominal.RestoreState(n.post);
      for (auto& r : moved) r->RestoreState(n.post);
      const bool reads = RhsReadsBodyGeometry(nominal.model(), n.post.mode);
      for (std::size_t j = 0; j < n.steps.size(); ++j) {
        const double t = n.steps[j];
        const StateVector& y = n.step_y[j];
        StateVector f{};
        if (nominal.Rhs(t, y.data(), f.data()) != 0) continue;
        bool any_moved = false;
        for (std::size_t r = 0; r < moved.size(); ++r) {
          StateVector fm{};
          const int failed = moved[r]->Rhs(t, y.data(), fm.data());
          if (!reads) {
            ASSERT_EQ(failed, 0) << ex.name << " t = " << t;
            ASSERT_EQ(fm, f) << ex.name << " t = " << t << " mode " << PhaseName(n.post.mode)
                             << ": geometry field " << r / 2 << " moves f";
          } else if (failed != 0 || fm != f) {
            any_moved = true;
          }
        }
        if (reads) ++read_points, read_moved += any_moved;
        else ++unread_points, unread_modes.insert(PhaseName(n.post.mode));
      }
    }
  }
  std::printf("%ld step points in %zu modes without body-geometry reads, %ld with (%ld of them moved)\n",
              unread_points, unread_modes.size(), read_points, read_moved);
  EXPECT_GT(unread_points, 1000);
  EXPECT_GE(unread_modes.size(), 3u);  // both on the ground, both on the top, the straddle
  EXPECT_GT(read_moved, 0.9 * read_points);
}

TEST(RhsStructure, WhereTheModePinsThePitchOrTheSliderItsRowsOfTheRhsAreZeroAtEveryMovedState) {
  // RhsPinsPitch / RhsPinsSlider: at every recorded step point of every rigid
  // example's run where the mode says so, f[theta] = f[theta'] = 0 (resp.
  // f[delta] = f[delta'] = 0) exactly, at the point and with any coordinate
  // moved by the replay's step and by a large one: the rows of A and B are 0
  // there, so S's rows of the pair keep their values (the step Jacobians'
  // skip_pinned_columns). Where neither says so, some point has them nonzero.
  long pitch_points = 0, slider_points = 0, free_pitch_moving = 0, free_slider_moving = 0;
  for (const RecordedExample& ex : RecordedExamples()) {
    RigidRun run(ex.scenario);
    for (const RecordedNode& n : ex.recording.nodes) {
      run.RestoreState(n.post);
      const bool pitch = RhsPinsPitch(n.post.mode), slider = RhsPinsSlider(n.post.mode);
      for (std::size_t j = 0; j < n.steps.size(); ++j) {
        const double t = n.steps[j];
        const StateVector& y = n.step_y[j];
        StateVector f{};
        if (run.Rhs(t, y.data(), f.data()) != 0) continue;
        if (!pitch && (f[kItheta] != 0.0 || f[kIthetaDot] != 0.0)) ++free_pitch_moving;
        if (!slider && (f[kIdelta] != 0.0 || f[kIdeltaDot] != 0.0)) ++free_slider_moving;
        if (!pitch && !slider) continue;
        for (int c = -1; c < 8; ++c)
          for (double h : {1e-7 * std::max(1.0, c < 0 ? 0.0 : std::abs(y[c])), 1e-2}) {
            StateVector yp = y, fp{};
            if (c >= 0) yp[c] += h;
            if (run.Rhs(t, yp.data(), fp.data()) != 0) continue;
            const std::string where = ex.name + " t = " + std::to_string(t) + " mode " +
                                      PhaseName(n.post.mode) + " y[" + std::to_string(c) + "] moved";
            if (pitch) {
              EXPECT_TRUE(fp[kItheta] == 0.0 && fp[kIthetaDot] == 0.0) << where;
            }
            if (slider) {
              EXPECT_TRUE(fp[kIdelta] == 0.0 && fp[kIdeltaDot] == 0.0) << where;
            }
          }
        pitch_points += pitch, slider_points += slider;
      }
    }
  }
  std::printf("%ld step points with the pitch pinned, %ld with the slider; free: %ld and %ld with the rows moving\n",
              pitch_points, slider_points, free_pitch_moving, free_slider_moving);
  EXPECT_GT(pitch_points, 500);
  EXPECT_GT(slider_points, 50);
  EXPECT_GT(free_pitch_moving, 500);
  EXPECT_GT(free_slider_moving, 500);
}

}  // namespace
}  // namespace stepsynth
