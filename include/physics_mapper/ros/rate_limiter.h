/**
 * @file rate_limiter.h
 * @brief Latest-wins rate limiting of the searches triggered by topic input.
 */
#pragma once

#include <ros/duration.h>
#include <ros/time.h>

#include <cstdint>

namespace physics_mapper
{
/**
 * @brief At most `max_rate_hz` searches per second on topic input, the latest input winning.
 *
 * An input arriving a full period after the last search starts one at once; an earlier one
 * waits until the period has passed (the caller arms a timer). An input arriving while another
 * waits supersedes it: the waiting one never gets a search of its own and is counted as
 * skipped (its data is not lost: the scene assembler keeps the latest array per object).
 *
 * The clock may jump back (rosbag play --loop with --clock, a restarted simulation): an input
 * stamped before the last search's start resets the limiter and searches at once, so that no
 * delay is ever longer than one period. A waiting search whose timer is late (a simulated clock
 * that jumps or stalls) is run by the next input once its period has passed.
 */
class RateLimiter
{
 public:
  /** @brief What the caller does with an input. */
  enum class Action
  {
    kSearchNow,  ///< search now (the search is recorded as started)
    kDefer,      ///< arm a one-shot timer for `delay`, then call onTimer()
    kSupersede   ///< a search is already waiting; nothing to do (counted as skipped)
  };

  /** @param max_rate_hz > 0 */
  explicit RateLimiter(double max_rate_hz = 2.0) : period_(1.0 / max_rate_hz) {}

  /** @brief Changes the rate (> 0); takes effect at the next input. */
  void setRate(double max_rate_hz)
  {
    period_ = ros::Duration(1.0 / max_rate_hz);
  }

  /**
   * @brief An input arrived at `now`.
   * @param delay receives the wait for kDefer
   */
  Action onInput(const ros::Time& now, ros::Duration* delay);

  /** @brief The deferred timer fired at `now`: true when the waiting search must run now (it
   *  is recorded as started). */
  bool onTimer(const ros::Time& now);

  /** @brief A search is waiting for its timer. */
  bool pending() const
  {
    return pending_;
  }

  /** @brief Clock jumps back seen (each reset the limiter). */
  std::uint64_t clockResets() const
  {
    return clock_resets_;
  }

  /** @brief Inputs superseded before their search ran. */
  std::uint64_t skipped() const
  {
    return skipped_;
  }

 private:
  ros::Duration period_;
  ros::Time last_start_;
  bool started_ = false;
  bool pending_ = false;
  std::uint64_t skipped_ = 0;
  std::uint64_t clock_resets_ = 0;
};

}  // namespace physics_mapper
