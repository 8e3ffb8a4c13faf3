#include "physics_mapper/core/physics/internal/free_fall.h"

#include <cmath>

namespace physics_mapper
{
namespace core
{
FreeFall::FreeFall(const Scene& scene, const PhysicsParameters& physics)
    : physics_(physics), ground_(scene.static_world.ground_plane), ground_height_(scene.static_world.ground_height)
{
  for (const StaticObject& s : scene.static_world.objects)
  {
    ObjectModel parts;
    parts.primitives = s.primitives;
    statics_.push_back(BoundingBox::of(parts, s.pose));
  }
  // Semi-implicit Euler from rest: v_k = k g dt, x_k = g dt^2 k (k + 1) / 2.
  const double dt = physics.time_step_sec;
  const int steps = static_cast<int>(std::ceil(physics.settle_time_sec / dt - 1e-9));
  const double g = physics.gravity;
  if (g <= 0.0)
    return;
  for (int k = 1; k <= steps; ++k)
  {
    const double x = g * dt * dt * k * (k + 1.0) / 2.0;
    if (drop_ == 0.0 && x > physics.jitter_threshold)
      drop_ = x;
    // The rule applies only when the settle runs 10% past the threshold: clear of rounding in
    // ODE's own integration.
    if (x > 1.1 * physics.jitter_threshold)
    {
      reachable_ = true;
      return;
    }
  }
}

bool FreeFall::falls(const BoundingBox& box, double* drop) const
{
  if (!reachable_)
    return false;
  const double m = physics_.interactionMargin();
  if (ground_ && box.min.z() - m <= ground_height_)
    return false;
  const BoundingBox grown = box.inflated(m);
  for (const BoundingBox& s : statics_)
    if (grown.overlaps(s))
      return false;
  *drop = drop_;
  return true;
}

}  // namespace core
}  // namespace physics_mapper
