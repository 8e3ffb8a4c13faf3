#include "physics_mapper/core/physics/physics_parameters.h"

#include <sstream>

namespace physics_mapper
{
namespace core
{
constexpr double PhysicsParameters::kContactSurfaceLayer;

namespace
{
using Fields = ParameterList<PhysicsParameters>;
using P = PhysicsParameters;

std::string stepCount(const PhysicsParameters& p)
{
  const double steps = p.settle_time_sec / p.time_step_sec;
  if (steps <= 1e6)
    return std::string();
  std::ostringstream out;
  out << "settle_time_sec / time_step_sec is " << steps << ", must be at most 1e6 steps";
  return out.str();
}

Fields makeFields()
{
  Fields f;
  f.add(numberParameter("penetration_threshold_m", &P::penetration_threshold_m)
            .unit("m")
            .range(ParameterRange::closed(1e-5, 1.0))
            .describe("Volume separation (Sec. III-B.1): a pair overlapping deeper than this collides"));
  f.add(numberParameter("jitter_threshold", &P::jitter_threshold)
            .unit("m")
            .range(ParameterRange::closed(1e-5, 10.0))
            .describe("Stability (Sec. III-B.2): an object whose jitter J_i exceeds this is unstable"));
  f.add(numberParameter("settle_time_sec", &P::settle_time_sec)
            .unit("s")
            .range(ParameterRange::closed(1e-4, 60.0))
            .describe("Simulated time the configuration is advanced under gravity"));
  f.add(numberParameter("time_step_sec", &P::time_step_sec)
            .unit("s")
            .range(ParameterRange::closed(1e-5, 0.05))
            .also("<= settle_time_sec", [](const P& p) { return p.time_step_sec <= p.settle_time_sec; })
            .describe("Fixed integration step"));
  f.check(stepCount);
  f.add(numberParameter("rest_time_sec", &P::rest_time_sec)
            .unit("s")
            .range(ParameterRange::closed(0.0, 60.0))
            .describe("Longest simulated time finding where a rejected configuration's objects come to rest"));
  // No bound against settle_time_sec: a settle shorter than the minimum rest time simply never
  // ends early, which is still the full settle.
  f.add(numberParameter("min_rest_time_sec", &P::min_rest_time_sec)
            .unit("s")
            .range(ParameterRange::closed(0.0, 60.0))
            .describe("Early verdicts: a settle is accepted at rest no sooner than this"));
  f.add(numberParameter("rest_window_sec", &P::rest_window_sec)
            .unit("s")
            .range(ParameterRange::closed(1e-5, 60.0))
            .describe("Early verdicts: the window over which objects must have stayed put"));
  f.add(numberParameter("rest_tolerance_m", &P::rest_tolerance_m)
            .unit("m")
            .range(ParameterRange::closed(0.0, 10.0))
            .also("<= jitter_threshold", [](const P& p) { return p.rest_tolerance_m <= p.jitter_threshold; })
            .describe("Early verdicts: how far an object at rest may move over the window"));
  f.add(numberParameter("gravity", &P::gravity)
            .unit("m/s^2")
            .range(ParameterRange::closed(0.0, 1000.0))
            .describe("Gravity magnitude along -z of the world frame"));
  f.add(integerParameter("seed", &P::seed)
            .range(ParameterRange::closed(0.0, 4294967295.0))
            .describe("Seed of ODE's random generator, set before every settle"));
  return f;
}
}  // namespace

std::string PhysicsParameters::validate() const
{
  return fields().validate(*this);
}

const ParameterList<PhysicsParameters>& PhysicsParameters::fields()
{
  static const Fields list = makeFields();
  return list;
}

double PhysicsParameters::interactionMargin() const
{
  return jitter_threshold + kContactSurfaceLayer;
}

}  // namespace core
}  // namespace physics_mapper
