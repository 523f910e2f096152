// Which sampled climbs a robust figure counts. The rigid model climbs some
// samples that MuJoCo refuses, and they are one kind: the front wheel landing
// deep on the step's corner during the pop-up (MuJoCo's wheel then slides off
// the corner and the robot pitches nose-down, flipped_forward). The rear
// wheel's touches (over the corner, up the face, out of the wedge at the
// foot) both engines climb. Measured on 1000 sampled runs of three 0.5 g
// designs in both engines (docs/robustness.md, "Which sampled climbs count"),
// so the design questions count a climb whose front wheel clears the corner
// or grazes it by at most 2 mm.
#pragma once

#include <limits>
#include <string>

#include <nlohmann/json.hpp>

#include "core/sim/result.hpp"
#include "io/unit_system.hpp"

namespace stepsynth::robust {

struct ClimbCounting {
  /// A climb counts only with climb_margin (both wheels' clearance) >= this, m
  /// (requirements.robust_climb_margin; -inf: no such condition).
  double min_climb_margin_m = -std::numeric_limits<double>::infinity();
  /// A climb counts only with front_clearance >= this, m: the front wheel's
  /// touch margin on the corner (requirements.robust_front_clearance; -inf:
  /// no such condition).
  double min_front_clearance_m = -std::numeric_limits<double>::infinity();

  /// True if a run that climbed (or not) with these margins counts as climbed.
  /// A condition that is off (-inf) does not look at its margin, which may
  /// then be unknown (NaN: the thesis model's clearances).
  bool Counts(bool climbed, const Margins& m) const {
    return climbed && Meets(m.climb_margin_m, min_climb_margin_m) && Meets(m.front_clearance_m, min_front_clearance_m);
  }
  /// "every climb", "front clearance >= -2.00 mm", "climb margin >= +1.00 mm and
  /// front clearance >= ..." (for reports, lengths in `units`).
  std::string Describe(UnitSystem units = UnitSystem::kSi) const;

 private:
  static bool Meets(double margin, double bound) {
    return bound == -std::numeric_limits<double>::infinity() || margin >= bound;
  }
};

/// {"rule": Describe(), "min_climb_margin": m or null (off),
///  "min_front_clearance": m or null}: the JSON of answers and robustness summaries.
nlohmann::json ClimbCountingToJson(const ClimbCounting& counting);
/// Its inverse (a null or missing bound: off).
ClimbCounting ClimbCountingFromJson(const nlohmann::json& j);

/// The design questions' default: front_clearance >= -2 mm, nothing on the rear.
inline constexpr double kDefaultSampleFrontClearance = -0.002;
inline ClimbCounting DefaultClimbCounting() {
  ClimbCounting c;
  c.min_front_clearance_m = kDefaultSampleFrontClearance;
  return c;
}

}  // namespace stepsynth::robust
