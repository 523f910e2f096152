// The step as seen by a wheel: signed distances from a wheel circle to the
// terrain, used by the landing and blocking guards and by the clearance margins.
#pragma once

namespace stepsynth {

/// A wheel's contact with the step's corner point or riser face (docs/model.md, 9).
struct StepContactFrame {
  double normal_x = 0.0, normal_z = 1.0;   ///< unit normal, contact point -> wheel centre
  double tangent_x = 1.0, tangent_z = 0.0; ///< (n_z, -n_x): forward over the corner, up the face
  double distance_m = 0.0;                 ///< centre to the corner point, or to the face plane
  double corner_angle_rad = 0.0;           ///< psi: centre's angle from the vertical above the corner
                                           ///< (0 rolled over, pi/2 level with the corner)
  double curvature_per_m = 0.0;            ///< 1/distance for the corner (its normal turns), 0 for the face
};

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

  /// The clearance recorded when a wheel centred at (x, z), moving at
  /// (vx, vz), touches the corner or the riser face: how far it missed
  /// passing over the corner, as a signed distance (m, <= 0 at a touch).
  ///   max(s, z - height) - radius,
  /// where s is the distance of the corner below the centre's line of motion
  /// (positive when the wheel heads over the corner, negative when it heads
  /// down in front of it). A graze that passes over has s = radius, a wheel
  /// about to land on the top has z - height = radius: both give 0, so the
  /// margin is continuous with Clearance (>= 0) of a wheel that never touched
  /// and with a landing on the top; lower and harder hits score lower, and
  /// the corner and face landings meet continuously (docs/model.md, 9.6).
  /// Without a usable velocity, the height term alone.
  double TouchMargin(double x, double z, double vx, double vz) const;

  /// Frame of a wheel centred at (x, z) touching the corner point.
  StepContactFrame CornerFrame(double x, double z) const;
  /// Frame of a wheel centred at (x, z) against the riser face (normal -x).
  StepContactFrame FaceFrame(double x, double z) const;
};

}  // namespace stepsynth
