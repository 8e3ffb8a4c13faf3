#include "physics_mapper/ros/rate_limiter.h"

namespace physics_mapper
{
RateLimiter::Action RateLimiter::onInput(const ros::Time& now, ros::Duration* delay)
{
  if (pending_)
  {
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
  pending_ = false;
  started_ = true;
  last_start_ = now;
  return true;
}

}  // namespace physics_mapper
