// The step as seen by a wheel: signed distances from a wheel circle to the
// terrain, used by the landing and blocking guards and by the clearance margins.
#pragma once

namespace stepsynth {

/// Riser at world x = riser_x_m, top at height_m, ground z = 0 before it.
struct StepGeometry {
  double riser_x_m = 0.0;
  double height_m = 0.0;
  double wheel_radius_m = 0.0;

  bool HasStep() const { return height_m > 0.0; }

  /// Distance from a wheel's circle (centre x, z) to the step block
  /// {x >= riser, z <= height}: to its top face when the centre is beyond the
  /// riser line, to the riser or the corner when before it. Negative inside.
  double GapToStep(double x, double z) const;
  /// d/dt of GapToStep along a centre velocity (vx, vz).
  double GapToStepRate(double x, double z, double vx, double vz) const;

  /// Clearance of a wheel to the corner and riser while its centre is before
  /// the riser line (x <= riser): distance to the corner (centre above the
  /// top) or to the riser (centre below it), minus the radius. Continuous in
  /// (x, z); negative when the circle overlaps the step. MODEL.md's
  /// front_clearance/rear_clearance is the least of this over a run.
  double Clearance(double x, double z) const;
  double ClearanceRate(double x, double z, double vx, double vz) const;
};

}  // namespace stepsynth
