/**
 * @file step_share.h
 * @brief A measurement of ODE itself for the benchmark: where a plain ODE settle's step goes.
 * Internal to the physics library, the only target that links ODE.
 */
#pragma once

namespace physics_mapper
{
namespace core
{
/**
 * Where a settle's time goes: ODE's broad and narrow phase (dSpaceCollide and the contact
 * joints) against dWorldQuickStep, whose constraint shuffling draws from ODE's one process-wide
 * generator. A lock around what draws would have to cover the whole QuickStep call, so this
 * share bounds what threads sharing one process could run in parallel (docs/performance.md).
 * A `count`-box pyramid (3: the report's) resting on the ground, 2 ms steps.
 */
struct StepShare
{
  double collide_us = 0.0;
  double quickstep_us = 0.0;
};

StepShare stepShare(int rows, int steps);

}  // namespace core
}  // namespace physics_mapper
