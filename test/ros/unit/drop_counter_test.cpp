// Messages lost before the node read them, from header.seq gaps (no roscore needed).
#include "physics_mapper/ros/drop_counter.h"

#include <gtest/gtest.h>

namespace physics_mapper
{
namespace
{
TEST(DropCounter, CountsGapsPerSource)
{
  DropCounter drops;
  EXPECT_EQ(drops.onMessage("/estimator /perception/a", 1), 0U);
  EXPECT_EQ(drops.onMessage("/estimator /perception/a", 2), 0U);
  EXPECT_EQ(drops.onMessage("/estimator /perception/a", 6), 3U);   // 3, 4, 5 lost
  EXPECT_EQ(drops.onMessage("/estimator /perception/b", 40), 0U);  // another source: its own count
  EXPECT_EQ(drops.onMessage("/estimator /perception/b", 42), 1U);
  EXPECT_EQ(drops.dropped(), 4U);
}

TEST(DropCounter, SeqThatDoesNotIncreaseCountsNothing)
{
  DropCounter drops;
  for (int k = 0; k < 5; ++k)
  {
    EXPECT_EQ(drops.onMessage("/cpp_sender /t", 0), 0U);  // a C++ sender leaving seq at 0
  }
  drops.onMessage("/bag /t", 300);
  EXPECT_EQ(drops.onMessage("/bag /t", 1), 0U);  // looped bag / restarted publisher
  EXPECT_EQ(drops.onMessage("/bag /t", 2), 0U);
  EXPECT_EQ(drops.onMessage("/bag /t", 2 + DropCounter::kMaxGap + 1), 0U);  // a new sequence
  EXPECT_EQ(drops.dropped(), 0U);
}

}  // namespace
}  // namespace physics_mapper
