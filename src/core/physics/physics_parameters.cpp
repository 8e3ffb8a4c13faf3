#include "physics_mapper/core/physics/physics_parameters.h"

#include <cmath>
#include <sstream>

namespace physics_mapper
{
namespace core
{
constexpr double PhysicsParameters::kContactSurfaceLayer;

namespace
{
std::string outside(const std::string& name, double value, const std::string& range)
{
  std::ostringstream out;
  out << name << " is " << value << ", must be " << range;
  return out.str();
}

bool inRange(double v, double lo, double hi)
{
  return std::isfinite(v) && v >= lo && v <= hi;
}
}  // namespace

std::string PhysicsParameters::validate() const
{
  if (!inRange(penetration_threshold_m, 1e-5, 1.0))
    return outside("penetration_threshold_m", penetration_threshold_m, "in [1e-05, 1] m");
  if (!inRange(jitter_threshold, 1e-5, 10.0))
    return outside("jitter_threshold", jitter_threshold, "in [1e-05, 10] m");
  if (!inRange(settle_time_sec, 1e-4, 60.0))
    return outside("settle_time_sec", settle_time_sec, "in [0.0001, 60] s");
  if (!inRange(time_step_sec, 1e-5, 0.05) || time_step_sec > settle_time_sec)
    return outside("time_step_sec", time_step_sec, "in [1e-05, 0.05] s and <= settle_time_sec");
  if (settle_time_sec / time_step_sec > 1e6)
    return outside("settle_time_sec / time_step_sec", settle_time_sec / time_step_sec, "at most 1e6 steps");
  if (!inRange(rest_time_sec, 0.0, 60.0))
    return outside("rest_time_sec", rest_time_sec, "in [0, 60] s");
  // No bound against settle_time_sec: a settle shorter than the minimum rest time simply never
  // ends early, which is still the full settle.
  if (!inRange(min_rest_time_sec, 0.0, 60.0))
    return outside("min_rest_time_sec", min_rest_time_sec, "in [0, 60] s");
  if (!inRange(rest_window_sec, 1e-5, 60.0))
    return outside("rest_window_sec", rest_window_sec, "in [1e-05, 60] s");
  if (!inRange(rest_tolerance_m, 0.0, jitter_threshold))
    return outside("rest_tolerance_m", rest_tolerance_m, "in [0, jitter_threshold]");
  if (!inRange(gravity, 0.0, 1000.0))
    return outside("gravity", gravity, "in [0, 1000] m/s^2");
  return std::string();
}

double PhysicsParameters::interactionMargin() const
{
  return jitter_threshold + kContactSurfaceLayer;
}

}  // namespace core
}  // namespace physics_mapper
