// The depth input parameters of the node (depth_topic, camera_info_topic, max_depth_age_sec,
// min_depth_fit): their checks name the parameter and the allowed values.
#include <gtest/gtest.h>

#include <string>

#include "physics_mapper/ros/parameters.h"

namespace physics_mapper
{
namespace
{
bool contains(const std::string& text, const std::string& part)
{
  return text.find(part) != std::string::npos;
}

TEST(DepthParameters, OffByDefault)
{
  const NodeParameters p;
  EXPECT_TRUE(p.depth_topic.empty());
  EXPECT_TRUE(p.camera_info_topic.empty());
  EXPECT_EQ(p.search.min_depth_fit, 0.0);
  EXPECT_EQ(p.validate(), "");
}

TEST(DepthParameters, BothTopicsOrNeither)
{
  NodeParameters p;
  p.depth_topic = "/camera/depth/image_rect_raw";
  const std::string error = p.validate("/physics_mapper/");
  EXPECT_TRUE(contains(error, "/physics_mapper/camera_info_topic is empty but depth_topic is set")) << error;
  p.camera_info_topic = "/camera/depth/camera_info";
  EXPECT_EQ(p.validate(), "");
  p.depth_topic.clear();
  EXPECT_TRUE(contains(p.validate(), "~depth_topic is empty but camera_info_topic is set")) << p.validate();
}

TEST(DepthParameters, TopicsMustBeValidNames)
{
  NodeParameters p;
  p.depth_topic = "camera depth";
  p.camera_info_topic = "/camera/depth/camera_info";
  const std::string error = p.validate();
  EXPECT_TRUE(contains(error, "~depth_topic is 'camera depth': not a valid graph resource name")) << error;
}

TEST(DepthParameters, Ranges)
{
  NodeParameters p;
  p.max_depth_age_sec = -0.1;
  EXPECT_TRUE(contains(p.validate(), "~max_depth_age_sec is -0.1: must be in [0, 60]")) << p.validate();
  p.max_depth_age_sec = 0.0;
  EXPECT_EQ(p.validate(), "");
  p.search.min_depth_fit = 1.5;
  EXPECT_TRUE(contains(p.validate(), "~min_depth_fit is 1.5, must be in [0, 1]")) << p.validate();
}

}  // namespace
}  // namespace physics_mapper
