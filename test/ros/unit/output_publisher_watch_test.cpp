// Another publisher on one of the node's outputs is found once per topic (no roscore needed).
#include "physics_mapper/ros/output_publisher_watch.h"

#include <gtest/gtest.h>

namespace physics_mapper
{
namespace
{
const std::vector<std::string> kOutputs = {"/physics_mapper/result", "/physics_mapper/map_markers"};

TEST(OutputPublisherWatch, OnlyThisNodeIsNotReported)
{
  OutputPublisherWatch watch(kOutputs, "/physics_mapper");
  const OutputPublisherWatch::Publishers alone = {{"/physics_mapper/result", {"/physics_mapper"}},
                                                  {"/physics_mapper/map_markers", {"/physics_mapper"}},
                                                  {"/tf", {"/physics_mapper", "/robot_state_publisher"}}};
  EXPECT_TRUE(watch.newForeignPublishers(alone).empty()) << "/tf is not one of the outputs watched";
}

TEST(OutputPublisherWatch, AnotherPublisherIsReportedOncePerTopic)
{
  OutputPublisherWatch watch(kOutputs, "/physics_mapper");
  const OutputPublisherWatch::Publishers replay = {{"/perception/cube_left", {"/rosbag_play"}},
                                                   {"/physics_mapper/result", {"/physics_mapper", "/rosbag_play"}}};
  const OutputPublisherWatch::Publishers found = watch.newForeignPublishers(replay);
  ASSERT_EQ(found.size(), 1U);
  EXPECT_EQ(found[0].first, "/physics_mapper/result");
  EXPECT_EQ(found[0].second, std::vector<std::string>{"/rosbag_play"});
  EXPECT_TRUE(watch.newForeignPublishers(replay).empty()) << "reported once";

  const OutputPublisherWatch::Publishers later = {{"/physics_mapper/result", {"/physics_mapper", "/rosbag_play"}},
                                                  {"/physics_mapper/map_markers", {"/rosbag_play"}}};
  const OutputPublisherWatch::Publishers more = watch.newForeignPublishers(later);
  ASSERT_EQ(more.size(), 1U);
  EXPECT_EQ(more[0].first, "/physics_mapper/map_markers");
}

TEST(OutputPublisherWatch, WarningNamesTopicAndPublishers)
{
  const std::string text = OutputPublisherWatch::warning("/physics_mapper/result", {"/play_1", "/other"});
  EXPECT_NE(text.find("/physics_mapper/result"), std::string::npos) << text;
  EXPECT_NE(text.find("/play_1 /other"), std::string::npos) << text;
  EXPECT_NE(text.find("replay.launch"), std::string::npos) << text;
}

}  // namespace
}  // namespace physics_mapper
