/**
 * @file stamp_synchroniser_test.cpp
 * @brief StampSynchroniser: one complete cycle per perception stamp, within the slop, whatever
 * the arrival order; late, repeated and overtaken messages.
 */
#include "physics_mapper/ros/stamp_synchroniser.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <string>
#include <vector>

namespace physics_mapper
{
namespace
{
const std::vector<std::string> kTopics = {"/a", "/b", "/c"};

ros::Time at(double sec)
{
  return ros::Time(1000.0 + sec);
}

TEST(StampSynchroniserTest, OneCycleWhenTheLastTopicOfAStampDelivers)
{
  StampSynchroniser sync(kTopics, 0.01);
  EXPECT_FALSE(sync.add("/a", at(0.0)));
  EXPECT_FALSE(sync.add("/b", at(0.0)));
  EXPECT_EQ(sync.waitingFor(), std::vector<std::string>{"/c"});
  EXPECT_TRUE(sync.add("/c", at(0.0)));
  EXPECT_EQ(sync.cycles(), 1u);
  EXPECT_EQ(sync.lastCycle(), at(0.0));
  EXPECT_EQ(sync.waitingFor(), kTopics);
}

TEST(StampSynchroniserTest, ExactlyOneCyclePerStampInAnyArrivalOrder)
{
  std::mt19937 rng(7);
  StampSynchroniser sync(kTopics, 0.005);
  int completed = 0;
  for (int cycle = 0; cycle < 50; ++cycle)
  {
    std::vector<std::string> order = kTopics;
    std::shuffle(order.begin(), order.end(), rng);
    for (std::size_t k = 0; k < order.size(); ++k)
    {
      // Stamps of one cycle within 3 ms of each other (the slop is 5 ms), cycles 0.5 s apart.
      const bool complete = sync.add(order[k], at(0.5 * cycle + 0.001 * k));
      EXPECT_EQ(complete, k + 1 == order.size()) << cycle << " " << k;
      completed += complete ? 1 : 0;
    }
  }
  EXPECT_EQ(completed, 50);
  EXPECT_EQ(sync.givenUp(), 0u);
}

TEST(StampSynchroniserTest, RepeatedAndLateMessagesDoNotCount)
{
  StampSynchroniser sync(kTopics, 0.0);
  sync.add("/a", at(1.0));
  sync.add("/b", at(1.0));
  ASSERT_TRUE(sync.add("/c", at(1.0)));
  // The same stamps again (a republisher) and an older one: no second search of the cycle.
  EXPECT_FALSE(sync.add("/a", at(1.0)));
  EXPECT_FALSE(sync.add("/b", at(1.0)));
  EXPECT_FALSE(sync.add("/c", at(0.5)));
  EXPECT_EQ(sync.cycles(), 1u);
  EXPECT_EQ(sync.waitingFor(), kTopics);
}

TEST(StampSynchroniserTest, StampsFartherApartThanTheSlopAreNotACycle)
{
  StampSynchroniser sync(kTopics, 0.01);
  sync.add("/a", at(0.0));
  sync.add("/b", at(0.0));
  EXPECT_FALSE(sync.add("/c", at(0.02)));  // /c skipped the cycle at 0: its next one
  EXPECT_EQ(sync.givenUp(), 2u);
  EXPECT_EQ(sync.waitingFor(), (std::vector<std::string>{"/a", "/b"}));
  sync.add("/a", at(0.02));
  EXPECT_TRUE(sync.add("/b", at(0.025)));  // within the slop of /c's 0.02
  EXPECT_EQ(sync.lastCycle(), at(0.025));
}

TEST(StampSynchroniserTest, AnOvertakenCycleIsGivenUpAndTheNextOneCompletes)
{
  StampSynchroniser sync(kTopics, 0.0);
  sync.add("/a", at(0.0));
  sync.add("/a", at(0.5));  // /a is already at the next cycle
  sync.add("/b", at(0.0));
  EXPECT_FALSE(sync.add("/c", at(0.0)));
  EXPECT_FALSE(sync.add("/b", at(0.5)));
  EXPECT_TRUE(sync.add("/c", at(0.5)));
  EXPECT_EQ(sync.cycles(), 1u);
  EXPECT_EQ(sync.lastCycle(), at(0.5));
}

TEST(StampSynchroniserTest, UnknownTopicsAreIgnoredAndResetForgetsTheStamps)
{
  StampSynchroniser sync({"/a"}, 0.0);
  EXPECT_FALSE(sync.add("/z", at(0.0)));
  EXPECT_TRUE(sync.add("/a", at(5.0)));
  EXPECT_FALSE(sync.add("/a", at(1.0)));  // older than the last cycle
  sync.reset();                           // e.g. rosbag play --loop restarted
  EXPECT_TRUE(sync.add("/a", at(1.0)));
  EXPECT_EQ(sync.cycles(), 2u);
}

}  // namespace
}  // namespace physics_mapper
