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

  /// Clearance of a wheel to the step corner while its centre is before the
  /// riser line (x <= riser): with the centre above the top, the distance to
  /// the corner minus the radius (MODEL.md); below the top, the distance to
  /// the riser plus the height deficit, minus the radius. Continuous in
  /// (x, z), equal to the true gap wherever success and failure meet (at the
  /// corner), and more negative the lower a wheel would cross the riser line.
  /// front_clearance/rear_clearance is the least of this over a run.
  double Clearance(double x, double z) const;
  double ClearanceRate(double x, double z, double vx, double vz) const;
};

}  // namespace stepsynth
