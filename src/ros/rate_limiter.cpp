#include "physics_mapper/ros/rate_limiter.h"

namespace physics_mapper
{
RateLimiter::Action RateLimiter::onInput(const ros::Time& now, ros::Duration* delay)
{
  if (started_ && now < last_start_)
  {
    // The clock went back (rosbag play --loop, a restarted simulation): the last start lies in
    // the future, and waiting for it would defer by the jump (a whole loop, or for ever when
    // the clock keeps jumping back before then). Start afresh; a waiting search runs now.
    ++clock_resets_;
    started_ = false;
    pending_ = false;
  }
  if (pending_)
  {
    if (now - last_start_ >= period_)
    {
      // The deferred timer is late (it runs on the same clock, and a simulated clock may
      // stall or jump): this input runs the waiting search itself.
      pending_ = false;
      last_start_ = now;
      return Action::kSearchNow;
    }
    ++skipped_;
    return Action::kSupersede;
  }
  if (!started_ || now - last_start_ >= period_)
  {
    started_ = true;
    last_start_ = now;
    return Action::kSearchNow;
  }
  pending_ = true;
  if (delay != nullptr)
  {
    *delay = period_ - (now - last_start_);
  }
  return Action::kDefer;
}

bool RateLimiter::onTimer(const ros::Time& now)
{
  if (!pending_)
  {
    return false;
  }
  if (now < last_start_)
  {
    ++clock_resets_;
  }
  pending_ = false;
  started_ = true;
  last_start_ = now;
  return true;
}

}  // namespace physics_mapper
