// Latest-wins rate limiting of topic-triggered searches (no roscore needed).
#include "physics_mapper/ros/rate_limiter.h"

#include <gtest/gtest.h>

namespace physics_mapper
{
namespace
{
using Action = RateLimiter::Action;

TEST(RateLimiter, FirstInputSearchesAtOnce)
{
  RateLimiter limiter(2.0);
  EXPECT_EQ(limiter.onInput(ros::Time(10.0), nullptr), Action::kSearchNow);
  EXPECT_FALSE(limiter.pending());
  EXPECT_EQ(limiter.skipped(), 0U);
}

TEST(RateLimiter, EarlyInputWaitsForTheRestOfThePeriod)
{
  RateLimiter limiter(2.0);  // 0.5 s period
  limiter.onInput(ros::Time(10.0), nullptr);
  ros::Duration delay;
  EXPECT_EQ(limiter.onInput(ros::Time(10.2), &delay), Action::kDefer);
  EXPECT_NEAR(delay.toSec(), 0.3, 1e-9);
  EXPECT_TRUE(limiter.pending());
  EXPECT_TRUE(limiter.onTimer(ros::Time(10.5)));
  EXPECT_FALSE(limiter.pending());
  EXPECT_FALSE(limiter.onTimer(ros::Time(10.6)));  // nothing waits any more
}

TEST(RateLimiter, LatestWinsAndSupersededInputsAreCounted)
{
  RateLimiter limiter(2.0);
  limiter.onInput(ros::Time(10.0), nullptr);
  EXPECT_EQ(limiter.onInput(ros::Time(10.1), nullptr), Action::kDefer);
  EXPECT_EQ(limiter.onInput(ros::Time(10.2), nullptr), Action::kSupersede);
  EXPECT_EQ(limiter.onInput(ros::Time(10.3), nullptr), Action::kSupersede);
  EXPECT_EQ(limiter.skipped(), 2U);
  EXPECT_TRUE(limiter.onTimer(ros::Time(10.5)));  // one search for the three inputs
  // The deferred search restarted the period.
  EXPECT_EQ(limiter.onInput(ros::Time(10.8), nullptr), Action::kDefer);
  EXPECT_TRUE(limiter.onTimer(ros::Time(11.0)));
  EXPECT_EQ(limiter.onInput(ros::Time(11.6), nullptr), Action::kSearchNow);
  EXPECT_EQ(limiter.skipped(), 2U);
}

TEST(RateLimiter, RateChangesApplyToTheNextInput)
{
  RateLimiter limiter(2.0);
  limiter.onInput(ros::Time(10.0), nullptr);
  limiter.setRate(10.0);  // 0.1 s period
  EXPECT_EQ(limiter.onInput(ros::Time(10.15), nullptr), Action::kSearchNow);
}

TEST(RateLimiter, ClockJumpBackSearchesAtOnce)
{
  // Looped replay with --clock: the last start lies in the future after the jump. The old
  // limiter deferred by the whole jump (here 14.6 s), and a clock jumping back again before
  // then kept the search waiting for ever.
  RateLimiter limiter(2.0);
  EXPECT_EQ(limiter.onInput(ros::Time(1014.6), nullptr), Action::kSearchNow);
  ros::Duration delay;
  EXPECT_EQ(limiter.onInput(ros::Time(1000.0), &delay), Action::kSearchNow);
  EXPECT_EQ(limiter.clockResets(), 1U);
  EXPECT_EQ(limiter.onInput(ros::Time(1000.1), &delay), Action::kDefer);
  EXPECT_NEAR(delay.toSec(), 0.4, 1e-9);
}

TEST(RateLimiter, ClockJumpBackWhileWaitingRunsTheWaitingSearch)
{
  RateLimiter limiter(2.0);
  limiter.onInput(ros::Time(1014.0), nullptr);
  EXPECT_EQ(limiter.onInput(ros::Time(1014.2), nullptr), Action::kDefer);
  // The timer, due at 1014.5 on the simulated clock, never fires: the clock jumps back first.
  EXPECT_EQ(limiter.onInput(ros::Time(1000.0), nullptr), Action::kSearchNow);
  EXPECT_FALSE(limiter.pending());
  EXPECT_FALSE(limiter.onTimer(ros::Time(1000.1)));  // the stale timer does nothing
}

TEST(RateLimiter, ALateTimerIsReplacedByTheNextInput)
{
  RateLimiter limiter(2.0);
  limiter.onInput(ros::Time(10.0), nullptr);
  EXPECT_EQ(limiter.onInput(ros::Time(10.1), nullptr), Action::kDefer);
  EXPECT_EQ(limiter.onInput(ros::Time(10.3), nullptr), Action::kSupersede);
  // 10.5 passed and the timer has not fired (a stalled simulated clock): the input searches.
  EXPECT_EQ(limiter.onInput(ros::Time(10.7), nullptr), Action::kSearchNow);
  EXPECT_FALSE(limiter.pending());
  EXPECT_EQ(limiter.skipped(), 1U);
}

}  // namespace
}  // namespace physics_mapper
