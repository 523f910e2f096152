#include "core/model/step_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace stepsynth {

double StepGeometry::GapToStep(double x, double z) const {
  const double dx = riser_x_m - x;  // > 0: centre before the riser
  const double dz = z - height_m;   // > 0: centre above the top
  if (dx <= 0.0) return dz - wheel_radius_m;          // over the top face
  if (dz <= 0.0) return dx - wheel_radius_m;          // facing the riser
  return std::hypot(dx, dz) - wheel_radius_m;         // facing the corner
}

double StepGeometry::GapToStepRate(double x, double z, double vx, double vz) const {
  const double dx = riser_x_m - x;
  const double dz = z - height_m;
  if (dx <= 0.0) return vz;
  if (dz <= 0.0) return -vx;
  const double d = std::hypot(dx, dz);
  return (-dx * vx + dz * vz) / d;
}

double StepGeometry::Clearance(double x, double z) const {
  const double dx = riser_x_m - x;
  const double dz = z - height_m;
  if (dz >= 0.0) return std::hypot(dx, dz) - wheel_radius_m;
  // Below the top: the horizontal distance to the riser plus the (negative)
  // height deficit, so that a wheel that would cross the riser line lower
  // scores lower. Equal to the corner distance at dz = 0.
  return dx + dz - wheel_radius_m;
}

double StepGeometry::ClearanceRate(double x, double z, double vx, double vz) const {
  const double dx = riser_x_m - x;
  const double dz = z - height_m;
  if (dz >= 0.0) {
    const double d = std::hypot(dx, dz);
    return d > 0.0 ? (-dx * vx + dz * vz) / d : vz;
  }
  return -vx + vz;
}

double StepGeometry::TouchMargin(double x, double z, double vx, double vz) const {
  const double dx = riser_x_m - x;  // > 0: centre before the riser
  const double dz = z - height_m;   // > 0: centre above the top
  const double speed = std::hypot(vx, vz);
  // Corner minus centre is (dx, -dz); its distance below the line of motion
  // (unit direction v / |v|) is the cross product (dx, -dz) x v / |v|, taken
  // positive when the corner lies to the right of a rightward motion.
  double below_line = -std::numeric_limits<double>::infinity();
  if (speed > 1e-9) below_line = (dx * vz + dz * vx) / speed;
  return std::max(below_line, dz) - wheel_radius_m;
}

StepContactFrame StepGeometry::CornerFrame(double x, double z) const {
  const double ex = x - riser_x_m, ez = z - height_m;
  const double d = std::hypot(ex, ez);
  StepContactFrame f;
  f.distance_m = d;
  if (d > 0.0) f.normal_x = ex / d, f.normal_z = ez / d;
  f.tangent_x = f.normal_z, f.tangent_z = -f.normal_x;
  f.corner_angle_rad = std::atan2(-ex, ez);
  f.curvature_per_m = d > 0.0 ? 1.0 / d : 0.0;
  return f;
}

StepContactFrame StepGeometry::FaceFrame(double x, double z) const {
  StepContactFrame f;
  f.normal_x = -1.0, f.normal_z = 0.0;
  f.tangent_x = 0.0, f.tangent_z = 1.0;
  f.distance_m = riser_x_m - x;
  f.corner_angle_rad = std::atan2(riser_x_m - x, z - height_m);
  f.curvature_per_m = 0.0;
  return f;
}

}  // namespace stepsynth
