// Stamps of the broadcast object frames, forgotten after a stated time (no roscore needed).
#include "physics_mapper/ros/sent_transforms.h"

#include <gtest/gtest.h>

namespace physics_mapper
{
namespace
{
geometry_msgs::Pose at(double x)
{
  geometry_msgs::Pose pose;
  pose.position.x = x;
  pose.orientation.w = 1.0;
  return pose;
}

TEST(SentTransforms, RepeatedStampGoesOutOneStepLater)
{
  SentTransforms sent;
  ros::Time stamp;
  ASSERT_TRUE(sent.next("a", ros::Time(100.0), at(0.0), ros::Time(100.0), &stamp));
  EXPECT_EQ(stamp, ros::Time(100.0));
  EXPECT_FALSE(sent.next("a", ros::Time(100.0), at(0.0), ros::Time(100.1), &stamp));  // same pose
  ASSERT_TRUE(sent.next("a", ros::Time(100.0), at(0.5), ros::Time(100.2), &stamp));
  EXPECT_EQ(stamp, ros::Time(100.0) + ros::Duration(0, SentTransforms::kRepeatedStampStepNsec));
  ASSERT_TRUE(sent.next("a", ros::Time(101.0), at(0.5), ros::Time(101.0), &stamp));
  EXPECT_EQ(stamp, ros::Time(101.0));
}

TEST(SentTransforms, ForgetsFramesAbsentForLongerThanTheStatedTime)
{
  // Every new object id used to stay for ever (about 1.7 KB each with tf2's buffer).
  SentTransforms sent;
  ros::Time stamp;
  for (int k = 0; k < 1000; ++k)
  {
    sent.next("fresh_" + std::to_string(k), ros::Time(100.0 + k * 0.01), at(0.0), ros::Time(100.0 + k * 0.01), &stamp);
  }
  sent.next("kept", ros::Time(150.0), at(0.0), ros::Time(150.0), &stamp);
  EXPECT_EQ(sent.size(), 1001U);
  EXPECT_EQ(sent.forget(ros::Time(160.0), 60.0), 0U);    // 60 s not yet passed for any
  EXPECT_EQ(sent.forget(ros::Time(165.0), 60.0), 500U);  // seen before 105 s
  EXPECT_EQ(sent.forget(ros::Time(175.0), 60.0), 500U);
  EXPECT_EQ(sent.size(), 1U);
  EXPECT_EQ(sent.forget(ros::Time(30.0), 60.0), 0U);  // a clock near zero forgets nothing
  // A forgotten frame starts afresh.
  ASSERT_TRUE(sent.next("fresh_0", ros::Time(100.0), at(0.0), ros::Time(176.0), &stamp));
  EXPECT_EQ(stamp, ros::Time(100.0));
}

}  // namespace
}  // namespace physics_mapper
