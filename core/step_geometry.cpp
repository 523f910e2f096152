#include "core/step_geometry.hpp"

#include <cmath>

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

}  // namespace stepsynth
